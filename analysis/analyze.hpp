#pragma once
// The whole analysis of one expression, as `passplan analyze` reports it: the plan chosen
// among the candidates a target allows (by passes and static bound), the inputs completed
// with defaults, the error measured on them (whole, per pass, as an image), the worst case a
// search of every input reaches, and the interval [found, bound] they give.

#include "analysis/pass_replay.hpp"
#include "analysis/worst_case_search.hpp"
#include "compiler/ir.hpp"
#include "compiler/plan_candidates.hpp"
#include "compiler/target.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/metrics.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace passplan::analysis {

struct AnalyzeRequest {
    std::string source;                  // the program's text
    std::string where;                   // its name in diagnostics ("<expr>", a file)
    std::string named;                   // how messages name the expression (its text or file)
    compiler::Target target;             // framebuffer and rounding as they should be
    std::vector<PixelFormat> formats;    // framebuffer formats to consider, the target's first
    compiler::Optimize optimize = compiler::Optimize::Time;
    std::optional<double> max_error_lsb; // a plan whose bound is within it, or an InputError
    std::vector<std::string> bindings;   // NAME=SPEC; inputs not named get default_binding()
    runtime::ImageSize size{256, 256};
    WorstCaseOptions search;
    std::ostream* log = nullptr; // the compiler's log (--verbose)
    // When set (`analyze --backend gl`), the measured error is the device's: it runs the chosen
    // plan on the bound inputs and returns what it stored (an InputError when it cannot).
    std::function<runtime::Framebuffer(const plan::Plan&, const runtime::Bindings&, runtime::ImageSize)> device_run;
};

// The worst error seen: the search's, or the bound inputs' where they did worse (a sampled
// search can miss what a given image holds).
struct Found {
    double max_lsb = 0;
    bool from_bound_inputs = false;
    int channel = 0;                                 // 0..3: r, g, b, a
    std::optional<std::array<int, 2>> pixel;         // where, on the bound inputs
    std::map<std::string, runtime::Rgba8> worst_input; // every input's value there
};

struct AnalysisResult {
    std::vector<compiler::PlanCandidate> candidates;
    std::size_t chosen = 0;
    ir::Graph graph;
    std::vector<runtime::BindingArgument> bindings; // as given, then the defaults
    runtime::Bindings inputs;
    PassReplay replay;                 // the chosen plan on the inputs, measured per pass
    runtime::ErrorMetrics error;       // against the exact value, with the rounding/saturation split
    runtime::ImageF error_image;       // |error| per channel, in LSB
    WorstCase worst;                   // the search
    Found found;
    // With AnalyzeRequest::device_run: the stored values in which the device and the
    // emulator's replay differ (the error above is the device's).
    std::optional<std::size_t> device_differing_values;

    const compiler::PlanCandidate& chosen_candidate() const { return candidates[chosen]; }
    const plan::Plan& plan() const { return candidates[chosen].plan; }
};

// The binding inputs get that the user did not bind, in the order of the plan's textures,
// then `color`: gradient:x, gradient:y, noise:1, noise:2, ... With A and B the first two, a
// 256×256 run enumerates every pair of their codes.
std::string default_binding(std::size_t index);

// The NAME=SPEC bindings `given`, then a default_binding for every input of `plan`, and every
// texture of `also`, not among them.
std::vector<runtime::BindingArgument> complete_bindings(const std::vector<std::string>& given, const plan::Plan& plan,
                                                        const std::vector<std::string>& also = {});

// Bad input (the program, the target, a binding, no plan within max_error) is an InputError.
AnalysisResult analyze_plan(const AnalyzeRequest& request);

} // namespace passplan::analysis
