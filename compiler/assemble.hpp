#pragma once
// Assembly: turn the RGB and alpha schedules into one plan of GL state.
//
// The two schedules are merged first: an RGB pass and an alpha pass share one real pass
// when their stages fit the same units (same texture per unit without the crossbar) and one
// blend setting serves both (or the target blends RGB and alpha apart). The merge keeps each
// schedule's order and maximises the shared passes (a longest common subsequence over the
// compatibility relation). Passes left alone write only their channels (glColorMask).
// Copies merge the same way. Temporaries get names t0, t1, … reused once no later step reads
// them. Every pass records the exact value the framebuffer holds after it.

#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "compiler/plan_meaning.hpp"
#include "compiler/schedule.hpp"
#include "compiler/target.hpp"

namespace passplan::compiler {

struct Assembled {
    plan::Plan plan;
    PlanMeaning meaning;
};

// `alpha` is null when the framebuffer stores no alpha.
Assembled assemble(const ir::Graph& graph, const Target& target, const Schedule& rgb, const Schedule* alpha);

} // namespace passplan::compiler
