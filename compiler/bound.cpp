#include "compiler/bound.hpp"

#include "compiler/bound_interpreter.hpp"
#include "compiler/ranges.hpp"
#include "compiler/rounding_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace passplan::compiler {

std::string_view name_of(ErrorSourceKind kind) {
    switch (kind) {
    case ErrorSourceKind::Stage: return "stage";
    case ErrorSourceKind::Blend: return "blend";
    case ErrorSourceKind::Store: return "store";
    case ErrorSourceKind::Read: return "read";
    case ErrorSourceKind::Clear: return "clear";
    case ErrorSourceKind::Constant: return "constant";
    case ErrorSourceKind::Saturation: return "saturation";
    case ErrorSourceKind::Decision: return "decision";
    case ErrorSourceKind::LogicOp: return "logic op";
    case ErrorSourceKind::Fog: return "fog";
    }
    return "?";
}

ErrorBound bound_plan(const plan::Plan& plan, RoundingModel model, PixelFormat format, const BoundFacts& facts) {
    if (plan.texture_formats.empty()) return bound_interpreter::Interpreter(plan, model, format, facts).run();
    BoundFacts bound_as_planned = facts; // the plan binds these inputs so, whatever the images are
    for (const auto& [name, base_format] : plan.texture_formats) bound_as_planned.texture_formats[name] = base_format;
    return bound_interpreter::Interpreter(plan, model, format, bound_as_planned).run();
}

namespace {

// Each step's exact value range: the graph's ranges with every temporary within its value's
// range (a temporary may be read by the values of later temporaries, so in copy order).
void add_step_values(const ir::Graph& graph, const PlanMeaning& meaning, BoundFacts& facts) {
    if (meaning.steps.empty()) return;
    RangeFacts inputs;
    std::vector<ChannelRanges> computed = ranges(graph, inputs);
    for (const auto& [temporary, value] : meaning.temporaries) {
        inputs.set_channels(graph[temporary].name, computed[value]);
        computed = ranges(graph, inputs);
    }
    for (std::size_t step = 0; step < meaning.steps.size(); ++step) {
        const StepMeaning& values = meaning.steps[step];
        if (!values.rgb && !values.alpha) continue;
        std::array<std::pair<double, double>, 4> known;
        known.fill({-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
        for (int channel = 0; channel < 4; ++channel) {
            const std::optional<ir::NodeId>& node = channel < 3 ? values.rgb : values.alpha;
            if (!node) continue;
            const Interval range = computed[*node][std::size_t(channel)];
            known[std::size_t(channel)] = {range.lo, range.hi};
        }
        facts.step_values[step] = known;
    }
}

} // namespace

BoundFacts bound_facts_for(const ir::Graph& graph, const PlanMeaning& meaning) {
    BoundFacts facts;
    // 0 and 1 are codes 0 and 255 exactly; any other constant is off by what its code
    // rounds away, plus a margin for the decimal it was written in.
    double worst = 0;
    for (ir::NodeId id : ir::live_nodes(graph)) {
        if (graph[id].op != ir::Op::Constant) continue;
        for (double value : graph[id].value) {
            if (value <= 0 || value >= 1) continue; // exact, or a scale never stored as a code
            const double scaled = value * 255.0;
            worst = std::max(worst, std::fabs(std::floor(scaled + 0.5) - scaled) + 1e-9);
        }
    }
    facts.constant_error_lsb = std::min(worst, constant_error_lsb);
    add_step_values(graph, meaning, facts);
    return facts;
}

ErrorBound bound_plan(const plan::Plan& plan, const BoundFacts& facts) {
    return bound_plan(plan, plan.rounding, plan.framebuffer, facts);
}

} // namespace passplan::compiler
