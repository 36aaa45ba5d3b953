#pragma once
// The texture environment as Mesa's Gallium drivers compute it (the `llvmpipe` and
// `softpipe` models): Mesa turns the units of a pass into one float32 fragment shader, so
// the whole chain is carried in float and the fragment colour is rounded once, after the
// last unit, where it reaches the per-fragment operations. docs/precision.md ("Mesa's float
// chain") gives the formulas and the measurements behind them.
//
// The stages work on SpanState::previous_float; `round_float_fragment` turns it into the
// 8-bit codes the rest of the pipeline reads.

#include "runtime/combine.hpp"
#include "runtime/span.hpp"

#include <cstdint>

namespace passplan::runtime {

// Whether a model computes a pass's units as one float chain.
constexpr bool uses_float_chain(RoundingModel model) {
    return model == RoundingModel::Llvmpipe || model == RoundingModel::Softpipe;
}

// A texel code as the sampler converts it (lp_build_unsigned_norm_to_float): k · fl(1/255).
inline float texel_code_to_float(std::uint32_t code) { return float(code) * float(1.0 / 255.0); }

// A constant or vertex colour code as Mesa stores it (k / 255.0F, correctly rounded).
inline float colour_code_to_float(std::uint32_t code) { return float(code) / 255.0f; }

// previous_float = the primary colour, as unit 0's PREVIOUS. Context: none.
void primary_to_previous_float(SpanState& span, const void* context);

// The stage of one unit in float32 (context: UnitProgram): Mesa's formulas, saturated where
// its shader saturates, scaled, the result in previous_float; `model` picks the driver's
// evaluation (softpipe interprets a lerp where llvmpipe expands it).
StageFunction float_unit_stage(RoundingModel model);

// previous = the codes of previous_float, clamped and converted as llvmpipe converts to
// unorm8 (round to nearest even). Context: none.
void round_float_fragment(SpanState& span, const void* context);

// The alpha test on the unrounded alpha, in float, as llvmpipe tests it for framebuffers
// that are not 8 bits per channel. Context: AlphaTestContext.
void alpha_test_float(SpanState& span, const void* context);

} // namespace passplan::runtime
