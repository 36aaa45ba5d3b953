// The static bound of fog (ES 1.1 §3.8): C' = f·C + (1 − f)·Cf on the fragment after its last
// unit, rounded once. The meaning fogs the clamped colour (fragment colours lie in [0,1]), so
// the exact version enters clamped and the clamped gap is what propagates; the fog colour is
// a constant (its code may stand for a real colour), f is the same in every version except
// under the float models, whose shader computes it in float32.

#include "compiler/bound_interpreter.hpp"

#include "compiler/rounding_error.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::compiler::bound_interpreter {

using namespace bound_domain;

namespace {

constexpr double float_unit = 0x1p-24; // float32's unit roundoff

// Mesa's exp2 (llvmpipe's polynomial, softpipe's powf) and the float roundings of its argument
// (c, the density, its product with 1/ln 2 or 1/√(ln 2), the product with c and, for EXP2, the
// square): at most 5·10⁻⁷ relative for the polynomial (tests/runtime/fog_test.cpp checks it),
// and |2^x′ − 2^x| ≤ ln 2·|x′ − x|·2^−|x|(1−ε) ≤ ln 2·9.01·2^−24·0.531 for the argument.
constexpr double exp_factor_error = 1e-6;

} // namespace

Interval fog_factor_range(const plan::FogState& fog, Interval coordinate) {
    // Every mode is monotone in c, EXP2 on each side of 0 (it is even in c).
    const double at_lo = plan::fog_factor(fog, coordinate.lo), at_hi = plan::fog_factor(fog, coordinate.hi);
    Interval range{std::min(at_lo, at_hi), std::max(at_lo, at_hi)};
    if (fog.mode == FogMode::Exp2 && coordinate.contains(0)) range.hi = 1.0;
    // Room for the double arithmetic of f itself.
    return clamp01(widened(range, 1e-12));
}

double fog_factor_error(RoundingModel model, const plan::FogState& fog, Interval coordinate) {
    if (model != RoundingModel::Llvmpipe && model != RoundingModel::Softpipe) return 0.0;
    if (fog.mode != FogMode::Linear) return exp_factor_error;
    // f = fl(fl(c′·scale′) + offset′) with c′ = fl(c) and Mesa's float parameters, against
    // (end − c)/(end − start): the parameters' own error, then one rounding per operation.
    const float start = float(fog.start), end = float(fog.end);
    const float scale_f = end == start ? 1.0f : -1.0f / (end - start);
    const float offset_f = end * -scale_f;
    const double scale = -1.0 / (fog.end - fog.start), offset = fog.end / (fog.end - fog.start);
    const double c = std::max(std::fabs(coordinate.lo), std::fabs(coordinate.hi));
    const double product = c * std::fabs(double(scale_f));
    double error = c * std::fabs(double(scale_f) - scale) + std::fabs(double(offset_f) - offset) + // parameters
                   float_unit * product +                                                      // c′
                   float_unit * product * (1 + float_unit) +                                   // the product
                   float_unit * (product * (1 + 2 * float_unit) + std::fabs(double(offset_f))); // the sum
    error = error * (1 + 1e-9) + 1e-15;
    return std::min(error, 1.0); // f is saturated: never further than 1
}

Pixel Interpreter::fog_fragment(const plan::FogState& fog, const Pixel& fragment) {
    const Interval coordinate{facts_.fog_coordinate.first, facts_.fog_coordinate.second};
    const Interval f = fog_factor_range(fog, coordinate);
    const double factor_error = fog_factor_error(model_, fog, coordinate);
    const double q = fog_error_lsb(model_) / 255.0;
    const std::size_t id = source(-1, ErrorSourceKind::Fog, "fog blend rounds", q * 255.0);
    const Pixel colour = constant_pixel(fog.color, -1, "fog colour");
    Pixel out = fragment;
    for (std::size_t k = 0; k < 3; ++k) {
        const Value& x = fragment[k];
        const Value& cf = colour[k];
        Value fogged;
        fogged.exact = clamp01(lerp(cf.exact, clamp01(x.exact), f));
        fogged.clamped = lerp(cf.clamped, x.clamped, f);
        const Interval f_pipeline = clamp01(widened(f, factor_error));
        fogged.pipeline = clamp01(widened(lerp(cf.pipeline, x.pipeline, f_pipeline), q));
        // |p′ − w′| ≤ q + f_p·|p − w| + |f_p − f|·|w − Cf|.
        fogged.rounding = single(id, q) + x.rounding * f_pipeline.hi;
        if (factor_error > 0) fogged.rounding.add_source(id, factor_error * largest_distance(x.clamped, cf.clamped));
        // |w′ − e′| ≤ f·|w − clamp01(v)| + (1 − f)·|Cf − Cf_real|.
        fogged.clamped_gap = x.clamped_gap * f.hi + cf.clamped_gap * (1 - f.lo);
        fogged.exact_gap = fogged.clamped_gap;
        out[k] = fogged;
    }
    ++step_rounding_steps_;
    return out;
}

} // namespace passplan::compiler::bound_interpreter
