#pragma once
// One execution of a plan with its error: the path that `passplan run` and the API's
// execute share. It times the execution alone and, when asked, measures the framebuffer
// against the exact value of the program, split into rounding and saturation error.

#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "runtime/executor.hpp"
#include "runtime/image.hpp"
#include "runtime/metrics.hpp"
#include "support/memory_limit.hpp"

#include <optional>

namespace passplan::runtime {

struct MeasuredRun {
    Framebuffer framebuffer;
    ExecuteCounters counters;
    double execute_ms = 0;              // wall time of the execution alone
    std::optional<ErrorMetrics> error;  // when measured
};

// Executes `plan` on a fresh width × height framebuffer of the plan's format; `graph` is the
// program the plan computes, the exact reference; `with_error`: measure the error. A plan
// without an expression has an empty graph, and nothing to measure against.
// The error of a framebuffer that `plan` drew (here or on a device) against the exact value
// of `graph` and the clamped reference, measured a band of rows at a time; nothing when the
// graph is empty (a plan without an expression).
std::optional<ErrorMetrics> measure_against_references(const plan::Plan& plan, const ir::Graph& graph,
                                                       const Bindings& bindings, const Framebuffer& framebuffer);

// What run_measured holds at once for a width × height run of `plan`, with the inputs it
// reads (one texture each, bound before the run) and, `with_error`, the two references.
MemoryEstimate estimate_measured_run(const plan::Plan& plan, int width, int height, bool with_error);

// How many rows of a width-pixel image the references are computed and measured at once:
// 65,536 pixels' worth, at least one row.
int reference_band_rows(int width);

// The temporary textures a plan copies to.
std::size_t temporary_count(const plan::Plan& plan);

// Bytes per pixel of the two references of a plan: the exact one, and the clamped one with
// its framebuffer, temporaries and one texture read at a time, all four doubles per pixel.
std::uint64_t reference_bytes_per_pixel(const plan::Plan& plan);

// Bytes per pixel of a framebuffer (colour, depth, stencil), as make_framebuffer allocates it;
// of the one a plan draws into.
std::uint64_t framebuffer_bytes_per_pixel(PixelFormat format, int depth_bits, int stencil_bits);
std::uint64_t framebuffer_bytes_per_pixel(const plan::Plan& plan);

MeasuredRun run_measured(const plan::Plan& plan, const ir::Graph& graph, const Bindings& bindings, int width, int height,
                         const ExecuteOptions& options, bool with_error);

} // namespace passplan::runtime
