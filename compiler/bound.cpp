#include "compiler/bound.hpp"

#include "compiler/bound_interpreter.hpp"
#include "compiler/rounding_error.hpp"

#include <algorithm>
#include <cmath>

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
    return bound_interpreter::Interpreter(plan, model, format, facts).run();
}

BoundFacts bound_facts_for(const ir::Graph& graph) {
    BoundFacts facts;
    double worst = 0;
    for (ir::NodeId id : ir::live_nodes(graph)) {
        if (graph[id].op != ir::Op::Constant) continue;
        for (double value : graph[id].value) {
            if (value < 0 || value > 1) continue; // a scale, never stored as a code
            const double scaled = value * 255.0;
            worst = std::max(worst, std::fabs(std::floor(scaled + 0.5) - scaled));
        }
    }
    facts.constant_error_lsb = std::min(worst + 1e-9, constant_error_lsb);
    return facts;
}

ErrorBound bound_plan(const plan::Plan& plan, const BoundFacts& facts) {
    return bound_plan(plan, plan.rounding, plan.framebuffer, facts);
}

} // namespace passplan::compiler
