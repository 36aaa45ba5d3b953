#pragma once
// The order of a plan's independent pieces, so that no pass samples a temporary right after
// the copy that made it where another piece can run in between. On a GPU a pass that samples
// what was just rendered waits for that rendering to finish (a sync point, docs/execution.md);
// work in between hides the wait. A piece runs from a pass that overwrites every pixel (no
// blending, tests or masks) up to the next one; it is independent of the framebuffer before
// it, so pieces may run in any order that keeps each temporary's writes and reads in order.
// Nothing else changes: the same passes and copies, the same bytes, bound and temporaries.

#include "compiler/plan.hpp"
#include "compiler/plan_meaning.hpp"

namespace passplan::compiler {

// How many copies a pass that samples their temporary follows at once.
int copies_read_at_once(const plan::Plan& plan);

// Reorders the pieces of `plan` (and `meaning`, step for step) so that fewer copies are read
// at once, where the pieces allow it. Plans with tests, scissors, logic ops, colour masks or
// clears keep their order.
void order_for_sync(plan::Plan& plan, PlanMeaning& meaning);

} // namespace passplan::compiler
