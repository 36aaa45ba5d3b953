#pragma once
// Closed intervals of reals and their arithmetic, for the two analyses that bound values:
// the value ranges of IR nodes (compiler/ranges.hpp) and the static error bound of plans
// (compiler/bound_domain.hpp). Endpoints are computed in double precision.

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace passplan::compiler {

// The closed interval [lo, hi].
struct Interval {
    double lo = 0;
    double hi = 0;

    bool contains(double value) const { return lo <= value && value <= hi; }
    double magnitude() const { return std::max(std::fabs(lo), std::fabs(hi)); }
    friend bool operator==(const Interval&, const Interval&) = default;
};

inline constexpr Interval unit_interval{0, 1};

inline Interval point(double value) { return {value, value}; }
inline Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Interval operator-(Interval a, Interval b) { return {a.lo - b.hi, a.hi - b.lo}; }
inline Interval operator*(Interval a, Interval b) {
    const double corners[] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {*std::min_element(corners, corners + 4), *std::max_element(corners, corners + 4)};
}
inline Interval scaled(Interval a, double factor) { return {a.lo * factor, a.hi * factor}; } // factor ≥ 0
inline Interval complement(Interval a) { return {1 - a.hi, 1 - a.lo}; }
inline Interval clamp01(Interval a) { return {std::clamp(a.lo, 0.0, 1.0), std::clamp(a.hi, 0.0, 1.0)}; }
inline Interval widened(Interval a, double by) { return {a.lo - by, a.hi + by}; }
inline Interval intersect(Interval a, Interval b) {
    const Interval both{std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
    return both.lo <= both.hi ? both : a; // empty only through rounding noise: keep a
}
// {min(x, y)} and {max(x, y)} for x in a, y in b.
inline Interval minimum(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Interval maximum(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }

// {x² : x in a}.
inline Interval square(Interval a) {
    double lo = a.lo * a.lo, hi = a.hi * a.hi;
    if (a.contains(0)) return {0, std::max(lo, hi)};
    return {std::min(lo, hi), std::max(lo, hi)};
}

// {a·(1 − t) + b·t : a, b, t in their intervals}.
inline Interval lerp(Interval a, Interval b, Interval t) {
    // a·(1 − t) + b·t is linear in each of a, b and t, so its extremes are at corners.
    auto at = [](double a, double b, double t) { return a * (1 - t) + b * t; };
    const std::initializer_list<double> corners{at(a.lo, b.lo, t.lo), at(a.lo, b.hi, t.lo), at(a.hi, b.lo, t.lo),
                                                at(a.hi, b.hi, t.lo), at(a.lo, b.lo, t.hi), at(a.lo, b.hi, t.hi),
                                                at(a.hi, b.lo, t.hi), at(a.hi, b.hi, t.hi)};
    auto [lowest, highest] = std::minmax_element(corners.begin(), corners.end());
    return {*lowest, *highest};
}

// How far a value in `a` can lie outside [0,1]: a bound on |clamp01(x) − x|.
inline double saturation_distance(Interval a) { return std::max({0.0, -a.lo, a.hi - 1.0}); }
// sup |x − y| for x in a, y in b.
inline double largest_distance(Interval a, Interval b) {
    return std::max(std::fabs(a.hi - b.lo), std::fabs(b.hi - a.lo));
}

// Whether some value in `interval` lies outside [0,1], where a unit would clamp it.
inline bool may_saturate(Interval interval) { return interval.lo < 0 || interval.hi > 1; }

} // namespace passplan::compiler
