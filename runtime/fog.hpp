#pragma once
// Fog (ES 1.1 §3.8): the fragment colour after the last texture unit is blended towards the
// fog colour, C' = f·C + (1 − f)·Cf for r, g and b, alpha unchanged, with f the fog mode's
// factor of the fragment's fog coordinate c, clamped to [0,1]. docs/precision.md ("Fog") has
// each model's arithmetic.
//
// The fog coordinate travels in SpanState::fog_coordinate: a full-screen pass loads it from
// the `fog_coordinate` binding (red code k: c = k/255), geometry brings its own (the scene's
// eye distance).
//
//   - exact, truncate, swrast: f in double, f·C + (1 − f)·Cf in double on the 8-bit codes,
//     rounded once to a code (exact: ⌊v + ½⌋; truncate and swrast: ⌊v⌋);
//   - llvmpipe, softpipe: Mesa's fixed-function shader in float32 on the unrounded colour of
//     the float chain, rounded with it afterwards: its fog parameters, its exp2 and its lerp.

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"
#include "runtime/span.hpp"

namespace passplan::runtime {

// f in real arithmetic, as the plan defines it (compiler/plan.hpp).
using plan::fog_factor;

// One channel of the exact blend before it is rounded: f·C + (1 − f)·Cf on codes (or on
// values in [0,1]), evaluated in that order in double.
constexpr double fog_blend(double f, double colour, double fog_colour) { return f * colour + (1 - f) * fog_colour; }

// The fog state as Mesa hands it to its shaders (STATE_FOG_PARAMS_OPTIMIZED): start, end and
// density are floats; linear_scale = −1/(end − start), linear_offset = end/(end − start) (so
// that f is one multiply-add), exp_scale = density/ln 2, exp2_scale = density/√(ln 2).
struct MesaFogParameters {
    float linear_scale = 0, linear_offset = 0, exp_scale = 0, exp2_scale = 0;
};
MesaFogParameters mesa_fog_parameters(const plan::FogState& fog);

// 2^x as llvmpipe's shaders compute it (lp_build_exp2): the integer part as an exponent, the
// fraction by a degree-5 polynomial in float.
float llvmpipe_exp2(float x);

// f for fog coordinate c as Mesa's fixed-function fragment shader computes it in float32
// under `model` (llvmpipe: lp_build_exp2; softpipe: powf), saturated.
float mesa_fog_factor(const plan::FogState& fog, const MesaFogParameters& parameters, RoundingModel model, float c);

struct FogContext {
    plan::FogState fog;
    RoundingModel model = RoundingModel::Exact;
    MesaFogParameters parameters;        // float models
    const Texture* coordinate = nullptr; // full-screen: the fog_coordinate binding (null: constant)
    double constant_coordinate = 0;      // a 1×1 binding's c
};

// The fog context of a pass: `coordinate` is the binding of a full-screen pass (1×1: one c
// for every pixel), null for geometry, which fills SpanState::fog_coordinate itself.
FogContext make_fog_context(const plan::FogState& fog, RoundingModel model, const Texture* coordinate);

// SpanState::fog_coordinate of a full-screen span from the binding. Context: FogContext.
void load_fog_coordinate(SpanState& span, const void* context);

// Fogs `previous` (8-bit codes) for exact, truncate and swrast. Context: FogContext.
void apply_fog(SpanState& span, const void* context);

// Fogs `previous_float` for llvmpipe and softpipe, before the fragment is rounded. Context:
// FogContext.
void apply_fog_float(SpanState& span, const void* context);

} // namespace passplan::runtime
