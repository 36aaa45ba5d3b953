#pragma once
// Executes a plan and measures the framebuffer after every pass against the clamped
// reference of the plan up to that pass: the rounding error accumulated by then. `run` and
// `analyze` report it per pass.

#include "compiler/plan.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"

#include <cstddef>
#include <vector>

namespace passplan::analysis {

struct PassMeasurement {
    std::size_t step = 0;       // index into plan.steps
    int pass = 0;               // 1 for the plan's first pass
    runtime::ErrorMetrics error; // the framebuffer against the plan so far, in real arithmetic
};

struct PassReplay {
    runtime::Framebuffer framebuffer; // after the whole plan
    runtime::ExecuteCounters counters;
    std::vector<PassMeasurement> passes; // one per pass, in order
};

// The pass number of each step (1 for the first pass, 0 for copies and clears).
std::vector<int> pass_numbers(const plan::Plan& plan);

// Executes `plan` on a fresh framebuffer of `size` with `options` (its after_step is
// replaced) and measures after every pass.
PassReplay replay_passes(const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                         runtime::ExecuteOptions options);

} // namespace passplan::analysis
