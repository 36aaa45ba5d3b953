#include "compiler/bound_rules.hpp"

namespace passplan::compiler::bound_domain {

bool clamps_commute(std::span<const SignedOperand> terms) {
    int positive = 0;
    bool negatives = false, positives_at_least_zero = true, positives_at_most_one = true, negatives_at_least_zero = true;
    for (const SignedOperand& term : terms) {
        if (term.negative) {
            negatives = true;
            negatives_at_least_zero = negatives_at_least_zero && term.value->exact.lo >= 0;
        } else {
            ++positive;
            positives_at_least_zero = positives_at_least_zero && term.value->exact.lo >= 0;
            positives_at_most_one = positives_at_most_one && term.value->exact.hi <= 1;
        }
    }
    // clamp(clamp(x)) = clamp(x): a unit that passes one value on clamps nothing new.
    if (!negatives && positive == 1) return true;
    if (!negatives) return positives_at_least_zero;
    return positive <= 1 && positives_at_most_one && negatives_at_least_zero;
}

bool product_clamps_commute(const Value& x, const Value& y) {
    auto inside = [](const Value& v) { return v.exact.lo >= 0 && v.exact.hi <= 1; };
    return (inside(x) && y.exact.hi <= 1) || (inside(y) && x.exact.hi <= 1);
}

namespace {

ErrorForm capped(ErrorForm form, double limit) {
    const double total = form.total();
    if (total > limit && total > 0) form = form * (limit / total);
    return form;
}

} // namespace

void cap_errors(Value& value) {
    value.rounding = capped(std::move(value.rounding), largest_distance(value.pipeline, value.clamped));
    value.clamped_gap = capped(std::move(value.clamped_gap), largest_distance(value.clamped, clamp01(value.exact)));
    value.exact_gap = capped(std::move(value.exact_gap), largest_distance(value.clamped, value.exact));
}

Value unit_result(Interval exact, Interval clamped, Interval pipeline, ErrorForm rounding, ErrorForm clamped_gap, double q,
                  std::size_t rounding_source, std::size_t saturation_source) {
    Value out;
    out.exact = exact;
    out.clamped = clamp01(clamped);
    out.rounding = std::move(rounding);
    out.rounding.add_source(rounding_source, q);
    const Interval from_arguments = clamp01(widened(clamp01(pipeline), q));
    const Interval from_error = clamp01(widened(out.clamped, out.rounding.total()));
    out.pipeline = intersect(from_arguments, from_error);
    out.clamped_gap = std::move(clamped_gap);
    out.exact_gap = out.clamped_gap;
    out.exact_gap.add_source(saturation_source, saturation_distance(exact));
    cap_errors(out);
    return out;
}

Ranges3 ranges_of_sum(std::span<const SignedOperand> terms, double constant) {
    Ranges3 sum{point(constant), point(constant), point(constant)};
    for (const SignedOperand& term : terms) {
        if (term.negative) {
            sum.pipeline = sum.pipeline - term.value->pipeline;
            sum.clamped = sum.clamped - term.value->clamped;
            sum.exact = sum.exact - term.value->exact;
        } else {
            sum.pipeline = sum.pipeline + term.value->pipeline;
            sum.clamped = sum.clamped + term.value->clamped;
            sum.exact = sum.exact + term.value->exact;
        }
    }
    return sum;
}

Ranges3 ranges_of_product(const Value& a, const Value& b) {
    return {a.pipeline * b.pipeline, a.clamped * b.clamped, a.exact * b.exact};
}

Interval interpolate_range(Interval a0, Interval a1, Interval a2) {
    // Multilinear: the extremes lie at the corners of the box.
    Interval result{1e300, -1e300};
    for (double x0 : {a0.lo, a0.hi})
        for (double x1 : {a1.lo, a1.hi})
            for (double x2 : {a2.lo, a2.hi}) {
                const double value = x0 * x2 + x1 * (1 - x2);
                result = {std::min(result.lo, value), std::max(result.hi, value)};
            }
    return result;
}

Ranges3 ranges_of_interpolate(const Value& a0, const Value& a1, const Value& a2) {
    return {interpolate_range(a0.pipeline, a1.pipeline, a2.pipeline),
            interpolate_range(a0.clamped, a1.clamped, a2.clamped), interpolate_range(a0.exact, a1.exact, a2.exact)};
}

ErrorForm sum_rounding(std::span<const SignedOperand> terms) {
    ErrorForm form;
    for (const SignedOperand& term : terms) form = form + term.value->rounding;
    return form;
}
ErrorForm sum_exact_gap(std::span<const SignedOperand> terms) {
    ErrorForm form;
    for (const SignedOperand& term : terms) form = form + term.value->exact_gap;
    return form;
}
ErrorForm sum_clamped_gap(std::span<const SignedOperand> terms) {
    ErrorForm form;
    for (const SignedOperand& term : terms) form = form + term.value->clamped_gap;
    return form;
}

namespace {

Value lipschitz_pair(const Value& a, const Value& b, Interval pipeline, Interval clamped, Interval exact) {
    Value out;
    out.pipeline = pipeline;
    out.clamped = clamped;
    out.exact = exact;
    out.rounding = larger(a.rounding, b.rounding);
    out.clamped_gap = larger(a.clamped_gap, b.clamped_gap);
    out.exact_gap = larger(a.exact_gap, b.exact_gap);
    return out;
}

} // namespace

Value minimum(const Value& a, const Value& b) {
    return lipschitz_pair(a, b, minimum(a.pipeline, b.pipeline), minimum(a.clamped, b.clamped), minimum(a.exact, b.exact));
}

Value maximum(const Value& a, const Value& b) {
    return lipschitz_pair(a, b, maximum(a.pipeline, b.pipeline), maximum(a.clamped, b.clamped), maximum(a.exact, b.exact));
}

Value either_independently(const Value& a, const Value& b, std::size_t decision_source) {
    Value out = either(a, b);
    // One version may have taken a, another b.
    const double rounding_cross = std::max(largest_distance(a.pipeline, b.clamped), largest_distance(b.pipeline, a.clamped));
    const double clamped_cross =
        std::max(largest_distance(a.clamped, clamp01(b.exact)), largest_distance(b.clamped, clamp01(a.exact)));
    const double exact_cross = std::max(largest_distance(a.clamped, b.exact), largest_distance(b.clamped, a.exact));
    out.rounding = larger(out.rounding, single(decision_source, rounding_cross));
    out.clamped_gap = larger(out.clamped_gap, single(decision_source, clamped_cross));
    out.exact_gap = larger(out.exact_gap, single(decision_source, exact_cross));
    return out;
}

} // namespace passplan::compiler::bound_domain
