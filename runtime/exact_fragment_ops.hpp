#pragma once
// The per-fragment operations in real arithmetic: blending (ES 1.1 §4.1.7) and the alpha
// test (§4.1.4) on values in [0,1], with no rounding. The plan reference
// (runtime/reference.hpp) and the exact render of scenes (scene/exact_render.hpp) use them.

#include "compiler/gl_enums.hpp"
#include "compiler/ir.hpp"
#include "compiler/plan.hpp"

namespace passplan::runtime {

// The blend factor for `channel` (3 = alpha) of a source and destination colour.
double blend_factor(BlendFactor factor, int channel, const ir::Vec4& source, const ir::Vec4& destination,
                    const plan::Rgba8& constant);

// One channel's blend equation on its two weighted terms, clamped to [0,1]; MIN and MAX take
// the unweighted source and destination.
double blend_channel(BlendEquation equation, double source_term, double destination_term, double source,
                     double destination);

// The blended colour of `source` over `destination` under `blend` (its factors and equations).
ir::Vec4 blend_exact(const plan::BlendState& blend, const ir::Vec4& source, const ir::Vec4& destination);

bool alpha_test_passes(CompareFunction function, double alpha, double reference);

} // namespace passplan::runtime
