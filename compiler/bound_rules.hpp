#pragma once
// bound_rules: how one unit's result is bounded from its operands' bounds — the transfer
// functions of the static bound, shared by texture stages and blending.
//
// A unit computes clamp01(scale·F(args)) and then rounds. For each version of the result
// (bound_domain.hpp): the exact value is scale·F(exact args) with no clamp; the clamped
// reference clamp01(scale·F(clamped args)); the pipeline's code is within the unit's own
// rounding error q of clamp01(scale·F(pipeline args)). Since clamp01 is 1-Lipschitz,
//   rounding    ≤ q + scale·(how far F moves between pipeline and clamped arguments),
//   clamped_gap ≤ scale·(how far F moves between clamped and exact arguments),
//   exact_gap   ≤ clamped_gap + how far scale·F(exact) may lie outside [0,1].
// For sums of operands that can only clamp the same way (all at the top, or one term
// clamping at the bottom minus others clamping at the top), clamping each operand first
// gives the same clamped result as clamping once, so the clamped gaps of the operands are
// used instead of their exact gaps: A + B + C keeps no saturation error even when A + B
// clamps.

#include "compiler/bound_domain.hpp"

#include <array>
#include <span>

namespace passplan::compiler::bound_domain {

// One term of a sum: an operand and its sign.
struct SignedOperand {
    const Value* value = nullptr;
    bool negative = false;
};

// Whether clamping each term of Σ ±term before the sum changes nothing once the sum is
// clamped too (scale ≥ 1): no negative terms and every term's exact value ≥ 0, or one
// positive term whose exact value is ≤ 1 and negative terms whose exact values are ≥ 0.
bool clamps_commute(std::span<const SignedOperand> terms);

// Whether clamping the factors of x·y before the product changes nothing once the product
// is clamped: one factor's exact value lies in [0,1] and the other's is ≤ 1 (it may only
// clamp at 0, where the product is ≤ 0 and clamps to 0 as well). Then the product's clamped
// gap follows from the factors' clamped gaps (product_error of their clamped_pairs).
bool product_clamps_commute(const Value& x, const Value& y);

// The (clamped, clamp01(exact)) pair with clamped_gap.
inline Pair clamped_pair(const Value& value) { return {value.clamped, clamp01(value.exact), value.clamped_gap}; }

// The result of a unit from its parts: `exact`, `clamped` and `pipeline` are scale·F over
// each version's argument intervals (before any clamp); `rounding` and `clamped_gap` the
// propagated forms (already times the scale); q the unit's own rounding error in value
// units, charged to `rounding_source`; the saturation distance is charged to
// `saturation_source`.
Value unit_result(Interval exact, Interval clamped, Interval pipeline, ErrorForm rounding, ErrorForm clamped_gap, double q,
                  std::size_t rounding_source, std::size_t saturation_source);

// Functions of the operands' three versions.
struct Ranges3 {
    Interval pipeline, clamped, exact;
};
Ranges3 ranges_of_sum(std::span<const SignedOperand> terms, double constant = 0.0);
Ranges3 ranges_of_product(const Value& a, const Value& b);
Ranges3 ranges_of_interpolate(const Value& a0, const Value& a1, const Value& a2);
Interval interpolate_range(Interval a0, Interval a1, Interval a2);

// A sum's errors: the operands' errors added.
ErrorForm sum_rounding(std::span<const SignedOperand> terms);
ErrorForm sum_exact_gap(std::span<const SignedOperand> terms);
ErrorForm sum_clamped_gap(std::span<const SignedOperand> terms);

// min and max are 1-Lipschitz and commute with clamping.
Value minimum(const Value& a, const Value& b);
Value maximum(const Value& a, const Value& b);

// A decision (an alpha test) that may differ between the versions: each may hold `a` or `b`.
Value either_independently(const Value& a, const Value& b, std::size_t decision_source);

// Tightens every error to what the intervals allow (no two values in [0,1] are more than
// 1 apart), scaling the form so the attribution stays proportional.
void cap_errors(Value& value);

} // namespace passplan::compiler::bound_domain
