#pragma once
// A plan as a listing a graphics programmer reads at a glance: one block per step, each texture
// unit as `FUNCTION(arguments)` in GL's own names, then only the per-fragment state that
// differs from GL's initial state, the exact value the step leaves behind, and a closing
// summary line ("2 passes, 0 copies, 4 stages").
//
// Argument notation: `PREVIOUS` is SRC_COLOR, `1-PREVIOUS` ONE_MINUS_SRC_COLOR, `PREVIOUS.a`
// SRC_ALPHA (alpha replicated into rgb), `1-PREVIOUS.a` ONE_MINUS_SRC_ALPHA; `TEXTURE1` is the
// crossbar source of unit 1. An `rgba` line stands for an rgb and an alpha combiner that do the
// same thing; otherwise `rgb` and `alpha` are listed apart. `×2` / `×4` is RGB_SCALE or
// ALPHA_SCALE. A unit in a classic mode shows `texenv MODE`.

#include "compiler/plan.hpp"

#include <string>

namespace passplan::plan {

std::string emit_text(const Plan& plan);

} // namespace passplan::plan
