#pragma once
// What a compiled plan means, step by step, as nodes of the graph it was compiled from: the
// exact real value the framebuffer holds after each pass, and the value each temporary
// stands for. The static bound reads it as facts (compiler/bound.hpp): an intermediate
// whose exact value stays in [0, 1] cannot lose anything to a clamp, however wide interval
// arithmetic over the plan alone finds it (A·(1 − C) + B·C is lerp(A, B, C), within [0, 1]).

#include "compiler/ir.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace passplan::compiler {

// The value of each channel group a step writes; none for a group it leaves alone, a copy
// or a clear.
struct StepMeaning {
    std::optional<ir::NodeId> rgb, alpha;
};

struct PlanMeaning {
    std::vector<StepMeaning> steps;                              // one per plan step
    std::vector<std::pair<ir::NodeId, ir::NodeId>> temporaries; // (temporary's texture node, its value), in copy order
};

} // namespace passplan::compiler
