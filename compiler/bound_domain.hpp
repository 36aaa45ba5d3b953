#pragma once
// bound_domain: the abstract values the static bound (compiler/bound.hpp) computes with.
//
// Every channel of every value a plan produces exists in three versions:
//   p — what the pipeline holds (an 8-bit code, or a code of the framebuffer's format);
//   w — the clamped reference: the plan in real arithmetic, every unit clamping to [0,1]
//       where the hardware does, nothing rounded (runtime::reference_clamped);
//   v — the exact value: real arithmetic, real constants, no clamp at all (the meaning the
//       exact reference clamps once, at the output).
// A Value keeps an interval for each version and three error bounds:
//   rounding      ≥ |p − w|              (what rounding steps did),
//   clamped_gap   ≥ |w − clamp01(v)|     (saturation upstream, rounded constants),
//   exact_gap     ≥ |w − v|              (the same plus this value's own saturation).
// At the output |p − clamp01(v)| ≤ rounding + clamped_gap. An operand feeds the next unit
// with exact_gap, since the exact value does not clamp in between.
//
// Errors are ErrorForms: a coefficient per error source (first-order contributions, in value
// units, so the bound can say which unit costs what, as Fluctuat and Daisy do) plus one
// higher-order remainder (products of errors). All of it is sound over every input in range.

#include "compiler/interval.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace passplan::compiler::bound_domain {

// Σ coefficients[source] + higher_order, every term ≥ 0.
struct ErrorForm {
    std::vector<double> coefficients;
    double higher_order = 0;

    double total() const {
        double sum = higher_order;
        for (double coefficient : coefficients) sum += coefficient;
        return sum;
    }
    bool is_zero() const { return total() == 0.0; }
    double coefficient(std::size_t source) const {
        return source < coefficients.size() ? coefficients[source] : 0.0;
    }
    void add_source(std::size_t source, double amount) {
        if (amount <= 0) return;
        if (coefficients.size() <= source) coefficients.resize(source + 1, 0.0);
        coefficients[source] += amount;
    }
};

inline ErrorForm operator+(ErrorForm a, const ErrorForm& b) {
    if (a.coefficients.size() < b.coefficients.size()) a.coefficients.resize(b.coefficients.size(), 0.0);
    for (std::size_t i = 0; i < b.coefficients.size(); ++i) a.coefficients[i] += b.coefficients[i];
    a.higher_order += b.higher_order;
    return a;
}
inline ErrorForm operator*(ErrorForm a, double factor) { // factor ≥ 0
    for (double& coefficient : a.coefficients) coefficient *= factor;
    a.higher_order *= factor;
    return a;
}
// A bound on max(x, y) for x ≤ a, y ≤ b: the larger coefficient of each source.
inline ErrorForm larger(ErrorForm a, const ErrorForm& b) {
    if (a.coefficients.size() < b.coefficients.size()) a.coefficients.resize(b.coefficients.size(), 0.0);
    for (std::size_t i = 0; i < b.coefficients.size(); ++i) a.coefficients[i] = std::max(a.coefficients[i], b.coefficients[i]);
    a.higher_order = std::max(a.higher_order, b.higher_order);
    return a;
}
inline ErrorForm single(std::size_t source, double amount) {
    ErrorForm form;
    form.add_source(source, amount);
    return form;
}

// One channel of a value, in its three versions (see the top of this file).
struct Value {
    Interval pipeline{0, 0};
    Interval clamped{0, 0};
    Interval exact{0, 0};
    ErrorForm rounding;
    ErrorForm clamped_gap;
    ErrorForm exact_gap;
};

// An exact value anywhere in `range` (an input texel, a cleared colour, 0 or 1).
inline Value exact_value(Interval range) {
    Value value;
    value.pipeline = value.clamped = value.exact = range;
    return value;
}

// 1 − x: every version flips, every error stays.
inline Value complement(Value value) {
    value.pipeline = complement(value.pipeline);
    value.clamped = complement(value.clamped);
    value.exact = complement(value.exact);
    return value;
}

// The same decision in every version: either one or the other (masks, scissor).
inline Value either(const Value& a, const Value& b) {
    Value merged;
    merged.pipeline = hull(a.pipeline, b.pipeline);
    merged.clamped = hull(a.clamped, b.clamped);
    merged.exact = hull(a.exact, b.exact);
    merged.rounding = larger(a.rounding, b.rounding);
    merged.clamped_gap = larger(a.clamped_gap, b.clamped_gap);
    merged.exact_gap = larger(a.exact_gap, b.exact_gap);
    return merged;
}

// One version of an operand seen from another: `approx` against `reference`, within `error`.
// The pairs are (pipeline, clamped) with rounding and (clamped, exact) with exact_gap.
struct Pair {
    Interval approx;
    Interval reference;
    ErrorForm error;
};

inline Pair rounding_pair(const Value& value) { return {value.pipeline, value.clamped, value.rounding}; }
inline Pair gap_pair(const Value& value) { return {value.clamped, value.exact, value.exact_gap}; }

inline Pair shifted(Pair pair, double by) {
    pair.approx = pair.approx + point(by);
    pair.reference = pair.reference + point(by);
    return pair;
}
inline Pair complement(Pair pair) {
    pair.approx = complement(pair.approx);
    pair.reference = complement(pair.reference);
    return pair;
}

// |ab − AB| ≤ |A|·e_b + |B|·e_a + the smallest of e_a·e_b, e_a·(|b| − |B|), e_b·(|a| − |A|):
// first-order terms with the reference's magnitudes, the rest higher order.
inline ErrorForm product_error(const Pair& a, const Pair& b) {
    ErrorForm form = a.error * b.reference.magnitude() + b.error * a.reference.magnitude();
    const double ea = a.error.total(), eb = b.error.total();
    const double extra = std::min({ea * eb, ea * std::max(0.0, b.approx.magnitude() - b.reference.magnitude()),
                                   eb * std::max(0.0, a.approx.magnitude() - a.reference.magnitude())});
    form.higher_order += extra;
    return form;
}

// a0·a2 + a1·(1 − a2) moves by a2·Δ0 + (1 − a2)·Δ1 + Δ2·(a0 − a1), written either with the
// approximate a2 and the reference a0 − a1, or the other way round; the smaller remainder
// is kept.
inline ErrorForm interpolate_error(const Pair& a0, const Pair& a1, const Pair& a2) {
    const double m2 = a2.reference.magnitude();
    const double m2c = complement(a2.reference).magnitude();
    const double m01 = (a0.reference - a1.reference).magnitude();
    ErrorForm form = a0.error * m2 + a1.error * m2c + a2.error * m01;
    const double first_way = a0.error.total() * std::max(0.0, a2.approx.magnitude() - m2) +
                             a1.error.total() * std::max(0.0, complement(a2.approx).magnitude() - m2c);
    const double second_way = a2.error.total() * std::max(0.0, (a0.approx - a1.approx).magnitude() - m01);
    form.higher_order += std::min(first_way, second_way);
    return form;
}

} // namespace passplan::compiler::bound_domain
