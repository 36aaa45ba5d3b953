#include "raster/raster.hpp"

#include "runtime/fragment_ops.hpp"
#include "runtime/prng.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

namespace passplan::raster {
namespace {

struct Fragment {
    int x = 0, y = 0;
    std::uint32_t depth = 0;
    double z = 0;
    std::array<double, 4> color{};
    std::array<double, max_coordinate_sets> s{}, t{};

    friend bool operator==(const Fragment&, const Fragment&) = default;
};

RasterVertex at(double x, double y, double z = 0.5, double w = 1.0) {
    RasterVertex v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.w = w;
    return v;
}

RasterOptions options_for(RasterRegion region, int coordinate_sets = 1) {
    RasterOptions options;
    options.region = region;
    options.coordinate_sets = coordinate_sets;
    return options;
}

// Rasterizes and checks the span contract on the way: 1..64 lanes, rows top to bottom, spans
// of a row left to right without overlap, the returned count equal to the lanes emitted.
std::vector<Fragment> collect(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, const RasterOptions& options) {
    std::vector<Fragment> fragments;
    int last_row = std::numeric_limits<int>::min(), next_x = std::numeric_limits<int>::min();
    const std::uint64_t count = rasterize_triangle(a, b, c, options, [&](const FragmentSpan& span) {
        EXPECT_GE(span.count, 1);
        EXPECT_LE(span.count, runtime::span_capacity);
        EXPECT_GE(span.row, last_row);
        if (span.row == last_row) {
            EXPECT_GE(span.x, next_x);
        }
        last_row = span.row;
        next_x = span.x + span.count;
        for (int lane = 0; lane < span.count; ++lane) {
            Fragment f;
            f.x = span.x + lane;
            f.y = span.row;
            f.depth = span.depth[lane];
            f.z = span.z[lane];
            for (int channel = 0; channel < 4; ++channel) f.color[std::size_t(channel)] = span.color[channel][lane];
            for (int set = 0; set < max_coordinate_sets; ++set) {
                f.s[std::size_t(set)] = span.s[set][lane];
                f.t[std::size_t(set)] = span.t[set][lane];
            }
            fragments.push_back(f);
        }
    });
    EXPECT_EQ(count, fragments.size());
    return fragments;
}

// How many times each pixel was covered, over a set of triangles.
using CoverageCount = std::map<std::pair<int, int>, int>;

void add_coverage(CoverageCount& coverage, const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
                  const RasterRegion& region) {
    for (const Fragment& f : collect(a, b, c, options_for(region))) ++coverage[{f.x, f.y}];
}

// The pixels whose centres lie in the half-open rectangle [x0, x1) × [y0, y1) of snapped
// coordinates: what the top-left rule gives an axis-aligned rectangle (left and top edges in,
// right and bottom edges out).
CoverageCount rectangle_coverage(double x0, double y0, double x1, double y1, const RasterRegion& region) {
    CoverageCount expected;
    const std::int64_t left = snap_to_subpixel(x0), right = snap_to_subpixel(x1);
    const std::int64_t top = snap_to_subpixel(y0), bottom = snap_to_subpixel(y1);
    for (int j = region.y0; j < region.y1; ++j)
        for (int i = region.x0; i < region.x1; ++i) {
            const std::int64_t cx = 256 * std::int64_t(i) + 128, cy = 256 * std::int64_t(j) + 128;
            if (left <= cx && cx < right && top <= cy && cy < bottom) expected[{i, j}] = 1;
        }
    return expected;
}

// A uniform double in [low, high) from the documented generator.
double uniform(runtime::SplitMix64& random, double low, double high) {
    return low + (high - low) * double(random.next() >> 11) * 0x1p-53;
}

const RasterRegion large_region{-8, -8, 120, 120};

TEST(RasterSnap, RoundsToNearestSubpixelHalfUp) {
    EXPECT_EQ(snap_to_subpixel(0.0), 0);
    EXPECT_EQ(snap_to_subpixel(0.5), 128);
    EXPECT_EQ(snap_to_subpixel(3.0), 768);
    EXPECT_EQ(snap_to_subpixel(1.0 / 512), 1);   // exactly half a step: up
    EXPECT_EQ(snap_to_subpixel(-1.0 / 512), 0);  // half up, towards +∞
    EXPECT_EQ(snap_to_subpixel(-3.0 / 512), -1);
    EXPECT_EQ(snap_to_subpixel(0.0019), 0);      // 0.4864 of a step
    EXPECT_EQ(snap_to_subpixel(0.0020), 1);      // 0.512 of a step
    EXPECT_EQ(snap_to_subpixel(-2.5), -640);
}

TEST(RasterFillRule, RightTriangleFollowsTopLeftRule) {
    // Legs on a top edge (y = 0.5) and a left edge (x = 0.5) through pixel centres; the
    // hypotenuse x + y = 5 passes through centres too and is a right edge.
    for (bool clockwise : {false, true}) {
        const RasterVertex a = at(0.5, 0.5), b = at(4.5, 0.5), c = at(0.5, 4.5);
        const auto fragments = clockwise ? collect(a, c, b, options_for(large_region)) : collect(a, b, c, options_for(large_region));
        std::vector<std::pair<int, int>> covered;
        for (const Fragment& f : fragments) covered.push_back({f.x, f.y});
        const std::vector<std::pair<int, int>> expected = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}, {1, 1}, {2, 1},
                                                           {0, 2}, {1, 2}, {0, 3}};
        EXPECT_EQ(covered, expected);
    }
    // The mirror image: legs on a bottom edge and a right edge, both excluded.
    const auto mirrored = collect(at(4.5, 4.5), at(0.5, 4.5), at(4.5, 0.5), options_for(large_region));
    std::vector<std::pair<int, int>> covered;
    for (const Fragment& f : mirrored) covered.push_back({f.x, f.y});
    const std::vector<std::pair<int, int>> expected = {{3, 1}, {2, 2}, {3, 2}, {1, 3}, {2, 3}, {3, 3}};
    EXPECT_EQ(covered, expected);
}

TEST(RasterFillRule, SquareSplitAlongEitherDiagonalCoversEachPixelOnce) {
    const double corners[][4] = {{0, 0, 8, 8},       {0.5, 0.5, 8.5, 8.5}, {1.25, 2.75, 9.5, 7.125},
                                 {2.5, 0.5, 2.5 + 7, 0.5 + 3}, {-3.3, -1.7, 5.1, 6.9}};
    for (const auto& [x0, y0, x1, y1] : corners) {
        const RasterRegion region{-4, -4, 16, 16};
        const CoverageCount expected = rectangle_coverage(x0, y0, x1, y1, region);
        const RasterVertex p00 = at(x0, y0), p10 = at(x1, y0), p01 = at(x0, y1), p11 = at(x1, y1);
        for (int diagonal = 0; diagonal < 2; ++diagonal)
            for (int winding = 0; winding < 4; ++winding) {
                CoverageCount coverage;
                const bool flip_first = (winding & 1) != 0, flip_second = (winding & 2) != 0;
                if (diagonal == 0) { // p00–p11
                    flip_first ? add_coverage(coverage, p00, p11, p10, region) : add_coverage(coverage, p00, p10, p11, region);
                    flip_second ? add_coverage(coverage, p00, p01, p11, region) : add_coverage(coverage, p00, p11, p01, region);
                } else { // p10–p01
                    flip_first ? add_coverage(coverage, p10, p01, p00, region) : add_coverage(coverage, p10, p00, p01, region);
                    flip_second ? add_coverage(coverage, p10, p11, p01, region) : add_coverage(coverage, p10, p01, p11, region);
                }
                EXPECT_EQ(coverage, expected) << "square " << x0 << "," << y0 << " diagonal " << diagonal << " winding " << winding;
            }
    }
}

TEST(RasterFillRule, FansAroundAVertexCoverTheirRectangleOnce) {
    runtime::SplitMix64 random(7);
    for (int trial = 0; trial < 200; ++trial) {
        // Half-pixel positions on even trials (centres exactly on edges and vertices), free
        // sub-pixel positions on odd ones.
        auto position = [&](double low, double high) {
            const double value = uniform(random, low, high);
            return trial % 2 == 0 ? std::round(value * 2) / 2 : value;
        };
        const double x0 = position(0, 4), y0 = position(0, 4);
        const double x1 = x0 + 3 + position(0, 12), y1 = y0 + 3 + position(0, 12);
        // The perimeter, clockwise from the top-left corner, with extra points on each side.
        std::vector<std::pair<double, double>> perimeter;
        auto side = [&](double ax, double ay, double bx, double by) {
            perimeter.push_back({ax, ay});
            std::vector<double> cuts;
            for (int k = int(random.next() % 3); k > 0; --k) cuts.push_back(uniform(random, 0.05, 0.95));
            std::sort(cuts.begin(), cuts.end());
            for (double f : cuts) {
                double x = ax + f * (bx - ax), y = ay + f * (by - ay);
                if (trial % 2 == 0) { // stay on the side, on the half-pixel grid
                    if (ax == bx) y = std::round(y * 2) / 2; else x = std::round(x * 2) / 2;
                }
                perimeter.push_back({x, y});
            }
        };
        side(x0, y0, x1, y0);
        side(x1, y0, x1, y1);
        side(x1, y1, x0, y1);
        side(x0, y1, x0, y0);
        const double cx = position(x0 + 1, x1 - 1), cy = position(y0 + 1, y1 - 1);
        CoverageCount coverage;
        const RasterRegion region{-2, -2, 24, 24};
        for (std::size_t k = 0; k < perimeter.size(); ++k) {
            const auto& [px, py] = perimeter[k];
            const auto& [qx, qy] = perimeter[(k + 1) % perimeter.size()];
            if (random.next() % 2) add_coverage(coverage, at(cx, cy), at(px, py), at(qx, qy), region);
            else add_coverage(coverage, at(qx, qy), at(px, py), at(cx, cy), region);
        }
        ASSERT_EQ(coverage, rectangle_coverage(x0, y0, x1, y1, region)) << "trial " << trial;
    }
}

TEST(RasterFillRule, RandomSharedVertexMeshesCoverTheirRectangleOnce) {
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
        runtime::SplitMix64 random(seed);
        const bool half_pixel_grid = seed % 3 == 0; // many centres exactly on edges and vertices
        const int cells = 3 + int(random.next() % 6);
        const double spacing = half_pixel_grid ? 4.0 : uniform(random, 1.5, 6.0);
        const double x0 = half_pixel_grid ? 0.5 * double(random.next() % 8) : uniform(random, 0, 4);
        const double y0 = half_pixel_grid ? 0.5 * double(random.next() % 8) : uniform(random, 0, 4);
        // Interior vertices move up to 0.2 of a cell in x and y (triangles keep their
        // orientation: (1 − 0.4)² > 0.4²); boundary vertices move only along the boundary.
        auto jitter = [&] {
            if (half_pixel_grid) return 0.5 * (double(random.next() % 3) - 1.0);
            return uniform(random, -0.2, 0.2) * spacing;
        };
        std::vector<std::vector<std::pair<double, double>>> grid(std::size_t(cells + 1));
        for (int j = 0; j <= cells; ++j)
            for (int i = 0; i <= cells; ++i) {
                double x = x0 + spacing * i, y = y0 + spacing * j;
                const bool x_edge = i == 0 || i == cells, y_edge = j == 0 || j == cells;
                if (!x_edge) x += jitter();
                if (!y_edge) y += jitter();
                grid[std::size_t(j)].push_back({x, y});
            }
        auto vertex = [&](int i, int j) {
            const auto& [x, y] = grid[std::size_t(j)][std::size_t(i)];
            return at(x, y);
        };
        const RasterRegion region{-2, -2, 64, 64};
        CoverageCount coverage;
        for (int j = 0; j < cells; ++j)
            for (int i = 0; i < cells; ++i) {
                RasterVertex p00 = vertex(i, j), p10 = vertex(i + 1, j), p01 = vertex(i, j + 1), p11 = vertex(i + 1, j + 1);
                std::array<std::array<RasterVertex, 3>, 2> triangles =
                    random.next() % 2 ? std::array<std::array<RasterVertex, 3>, 2>{{{p00, p10, p11}, {p00, p11, p01}}}
                                      : std::array<std::array<RasterVertex, 3>, 2>{{{p00, p10, p01}, {p10, p11, p01}}};
                for (auto& [a, b, c] : triangles) {
                    if (random.next() % 2) std::swap(b, c);
                    add_coverage(coverage, a, b, c, region);
                }
            }
        const auto last = grid.back().back();
        ASSERT_EQ(coverage, rectangle_coverage(x0, y0, last.first, last.second, region)) << "seed " << seed;
    }
}

TEST(RasterFillRule, ConvexPolygonTriangulatedTwoWaysCoversTheSamePixelsOnce) {
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
        runtime::SplitMix64 random(seed * 977);
        const int sides = 3 + int(random.next() % 9);
        // Angles spread around the ellipse, so that snapping cannot make the polygon concave.
        const double step = 6.283185307179586 / sides;
        std::vector<double> angles;
        for (int k = 0; k < sides; ++k) angles.push_back(step * (k + uniform(random, -0.3, 0.3)));
        const double cx = uniform(random, 12, 20), cy = uniform(random, 12, 20);
        const double rx = uniform(random, 3, 11), ry = uniform(random, 3, 11);
        std::vector<RasterVertex> polygon;
        for (double angle : angles) polygon.push_back(at(cx + rx * std::cos(angle), cy + ry * std::sin(angle)));
        const RasterRegion region{0, 0, 32, 32};
        double mean_x = 0, mean_y = 0; // inside the convex polygon, unlike (cx, cy) when sides are few
        for (const RasterVertex& v : polygon) {
            mean_x += v.x / sides;
            mean_y += v.y / sides;
        }
        CoverageCount from_corner, from_centre;
        for (int k = 1; k + 1 < sides; ++k) add_coverage(from_corner, polygon[0], polygon[std::size_t(k)], polygon[std::size_t(k + 1)], region);
        for (int k = 0; k < sides; ++k)
            add_coverage(from_centre, at(mean_x, mean_y), polygon[std::size_t(k)], polygon[std::size_t((k + 1) % sides)], region);
        for (const auto& [pixel, count] : from_corner) ASSERT_EQ(count, 1) << "seed " << seed;
        for (const auto& [pixel, count] : from_centre) ASSERT_EQ(count, 1) << "seed " << seed;
        ASSERT_EQ(from_corner, from_centre) << "seed " << seed;
        // The pixel under the mean vertex is well inside and covered.
        ASSERT_EQ(from_centre.count({int(mean_x), int(mean_y)}), 1u) << "seed " << seed;
    }
}

// The fill rule evaluated pixel by pixel, written independently of the row solver.
bool reference_covers(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, int i, int j) {
    const std::int64_t x[3] = {snap_to_subpixel(a.x), snap_to_subpixel(b.x), snap_to_subpixel(c.x)};
    const std::int64_t y[3] = {snap_to_subpixel(a.y), snap_to_subpixel(b.y), snap_to_subpixel(c.y)};
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (area == 0) return false;
    const std::int64_t px = 256 * std::int64_t(i) + 128, py = 256 * std::int64_t(j) + 128;
    for (int k = 0; k < 3; ++k) {
        const int from = k, to = (k + 1) % 3;
        std::int64_t dx = x[to] - x[from], dy = y[to] - y[from];
        if (area < 0) { dx = -dx; dy = -dy; } // walk the edge in the positive orientation
        const std::int64_t ox = area < 0 ? x[to] : x[from], oy = area < 0 ? y[to] : y[from];
        const std::int64_t e = dx * (py - oy) - dy * (px - ox);
        const bool top_or_left = (dy == 0 && dx > 0) || dy < 0;
        if (e < 0 || (e == 0 && !top_or_left)) return false;
    }
    return true;
}

TEST(RasterCoverage, MatchesPerPixelEdgeFunctionsOnRandomTriangles) {
    runtime::SplitMix64 random(2024);
    const RasterRegion region{-3, -2, 40, 33};
    for (int trial = 0; trial < 3000; ++trial) {
        const double scale = trial % 3 == 0 ? 2.0 : 30.0; // small triangles too, most covering few pixels
        auto coordinate = [&] {
            const double value = uniform(random, -4, 4 + scale);
            return trial % 4 == 1 ? std::round(value * 2) / 2 : value;
        };
        const RasterVertex a = at(coordinate(), coordinate()), b = at(coordinate(), coordinate()), c = at(coordinate(), coordinate());
        std::vector<std::pair<int, int>> expected;
        for (int j = region.y0; j < region.y1; ++j)
            for (int i = region.x0; i < region.x1; ++i)
                if (reference_covers(a, b, c, i, j)) expected.push_back({i, j});
        std::vector<std::pair<int, int>> covered;
        for (const Fragment& f : collect(a, b, c, options_for(region))) covered.push_back({f.x, f.y});
        ASSERT_EQ(covered, expected) << "trial " << trial;
    }
}

TEST(RasterCoverage, ZeroAreaAndCentrelessTrianglesProduceNothing) {
    int calls = 0;
    auto count_calls = [&](const FragmentSpan&) { ++calls; };
    const RasterOptions options = options_for(large_region);
    EXPECT_EQ(rasterize_triangle(at(1, 1), at(5, 5), at(9, 9), options, count_calls), 0u);            // collinear
    EXPECT_EQ(rasterize_triangle(at(1, 1), at(1, 1), at(9, 3), options, count_calls), 0u);            // repeated vertex
    EXPECT_EQ(rasterize_triangle(at(1, 1), at(1.0001, 1.0001), at(9, 9.0001), options, count_calls), 0u); // collinear once snapped
    EXPECT_EQ(rasterize_triangle(at(0.6, 0.6), at(0.9, 0.6), at(0.6, 0.9), options, count_calls), 0u); // between centres
    EXPECT_EQ(calls, 0);
    EXPECT_TRUE(triangle_bounds(at(0.6, 0.6), at(0.9, 0.6), at(0.6, 0.9), large_region).empty());
    EXPECT_EQ(triangle_bounds(at(1, 1), at(5, 5), at(9, 9), large_region), RasterRegion{});
}

TEST(RasterAttributes, PerspectiveCorrectMidpointOfAnEdge) {
    // a (w = 1, value 0) and b (w = 4, value 1): halfway along the screen edge ab the value is
    // (½·0/1 + ½·1/4) / (½/1 + ½/4) = 1/5.
    RasterVertex a = at(0.5, 0.5, 0.0, 1.0), b = at(8.5, 0.5, 1.0, 4.0), c = at(0.5, 8.5, 0.0, 2.0);
    a.color = {0, 0, 0, 1};
    b.color = {1, 0, 0, 1};
    c.color = {0, 1, 0, 1};
    a.texcoord[0] = {0, 0};
    b.texcoord[0] = {1, 0};
    c.texcoord[0] = {0, 1};
    const auto fragments = collect(a, b, c, options_for(large_region));
    const auto midpoint = std::find_if(fragments.begin(), fragments.end(), [](const Fragment& f) { return f.x == 4 && f.y == 0; });
    ASSERT_NE(midpoint, fragments.end());
    EXPECT_EQ(midpoint->color[0], 0.2);
    EXPECT_EQ(midpoint->color[1], 0.0);
    EXPECT_EQ(midpoint->color[3], 1.0);
    EXPECT_EQ(midpoint->s[0], 0.2);
    EXPECT_EQ(midpoint->t[0], 0.0);
    EXPECT_EQ(midpoint->z, 0.5); // z is affine in the window: the plain midpoint
}

TEST(RasterAttributes, PerspectiveCorrectEverywhereInClosedForm) {
    // With screen barycentrics λb = (x − ½)/8, λc = (y − ½)/8, λa = 1 − λb − λc, an attribute
    // with values A_k is Σ λk·A_k/w_k / Σ λk/w_k.
    const double w[3] = {1.0, 4.0, 2.0};
    const double value[3] = {0.1, 0.9, 0.5};
    RasterVertex a = at(0.5, 0.5, 0.2, w[0]), b = at(8.5, 0.5, 0.6, w[1]), c = at(0.5, 8.5, 1.0, w[2]);
    a.color[2] = value[0];
    b.color[2] = value[1];
    c.color[2] = value[2];
    a.texcoord[1] = {-2, 3};
    b.texcoord[1] = {6, 3};
    c.texcoord[1] = {-2, -5};
    const auto fragments = collect(a, b, c, options_for(large_region, 2));
    EXPECT_EQ(fragments.size(), 36u); // 8 + 7 + … + 1 (top and left edges in, hypotenuse out)
    for (const Fragment& f : fragments) {
        const double lb = (f.x + 0.5 - 0.5) / 8, lc = (f.y + 0.5 - 0.5) / 8, la = 1 - lb - lc;
        const double q = la / w[0] + lb / w[1] + lc / w[2];
        auto perspective = [&](double va, double vb, double vc) { return (la * va / w[0] + lb * vb / w[1] + lc * vc / w[2]) / q; };
        EXPECT_NEAR(f.color[2], perspective(value[0], value[1], value[2]), 1e-15);
        EXPECT_NEAR(f.s[1], perspective(-2, 6, -2), 1e-14);
        EXPECT_NEAR(f.t[1], perspective(3, 3, -5), 1e-14);
        EXPECT_EQ(f.t[0], 0.0);
        EXPECT_EQ(f.s[2], 0.0); // beyond coordinate_sets: left at 0
        EXPECT_NEAR(f.z, la * 0.2 + lb * 0.6 + lc * 1.0, 1e-15);
        EXPECT_EQ(f.color[0], 1.0); // constant attributes stay exact
        EXPECT_EQ(f.color[3], 1.0);
    }
}

// The partial derivatives of every lane's (s, t), with RasterOptions::derivatives.
struct Derivatives {
    int x = 0, y = 0;
    double s = 0, t = 0, ds_dx = 0, ds_dy = 0, dt_dx = 0, dt_dy = 0;
};

std::vector<Derivatives> derivatives_of(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, int set,
                                        int coordinate_sets) {
    RasterOptions options = options_for(large_region, coordinate_sets);
    options.derivatives = true;
    std::vector<Derivatives> out;
    rasterize_triangle(a, b, c, options, [&](const FragmentSpan& span) {
        for (int lane = 0; lane < span.count; ++lane)
            out.push_back(Derivatives{span.x + lane, span.row, span.s[set][lane], span.t[set][lane], span.ds_dx[set][lane],
                                      span.ds_dy[set][lane], span.dt_dx[set][lane], span.dt_dy[set][lane]});
    });
    return out;
}

TEST(RasterAttributes, TexcoordDerivativesAreExactOnAnAffineRectangle) {
    // A 32×32 square with (s, t) from (0, 0) to (1, 2): 1/32 and 2/32 a pixel, exactly, at
    // every pixel of both triangles; a set that is the same at every vertex changes by 0.
    RasterVertex corners[4] = {at(0, 0), at(32, 0), at(32, 32), at(0, 32)};
    const double uv[4][2] = {{0, 0}, {1, 0}, {1, 2}, {0, 2}};
    for (int k = 0; k < 4; ++k) {
        corners[k].texcoord[0] = {uv[k][0], uv[k][1]};
        corners[k].texcoord[1] = {0.3, -7};
    }
    std::size_t count = 0;
    for (const auto& [p, q, r] : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
        for (const Derivatives& d : derivatives_of(corners[p], corners[q], corners[r], 0, 2)) {
            EXPECT_EQ(d.ds_dx, 1.0 / 32);
            EXPECT_EQ(d.ds_dy, 0.0);
            EXPECT_EQ(d.dt_dx, 0.0);
            EXPECT_EQ(d.dt_dy, 2.0 / 32);
            ++count;
        }
        for (const Derivatives& d : derivatives_of(corners[p], corners[q], corners[r], 1, 2)) {
            EXPECT_EQ(d.ds_dx, 0.0);
            EXPECT_EQ(d.ds_dy, 0.0);
            EXPECT_EQ(d.dt_dx, 0.0);
            EXPECT_EQ(d.dt_dy, 0.0);
        }
    }
    EXPECT_EQ(count, 32u * 32u);
}

TEST(RasterAttributes, TexcoordDerivativesArePerspectiveCorrectInClosedForm) {
    // The triangle of PerspectiveCorrectEverywhereInClosedForm: f = Σ λk·f_k/w_k / q with
    // q = Σ λk/w_k, ∂λb/∂x = 1/8, ∂λc/∂y = 1/8, ∂λa = −∂λb − ∂λc, so
    // ∂f/∂x = (Σ ∂λk/∂x·f_k/w_k − f·Σ ∂λk/∂x/w_k) / q. Also in the other winding.
    const double w[3] = {1.0, 4.0, 2.0};
    RasterVertex a = at(0.5, 0.5, 0.2, w[0]), b = at(8.5, 0.5, 0.6, w[1]), c = at(0.5, 8.5, 1.0, w[2]);
    a.texcoord[0] = {-2, 3};
    b.texcoord[0] = {6, 3};
    c.texcoord[0] = {-2, -5};
    for (bool swapped : {false, true}) {
        const auto lanes = swapped ? derivatives_of(a, c, b, 0, 1) : derivatives_of(a, b, c, 0, 1);
        ASSERT_EQ(lanes.size(), 36u);
        for (const Derivatives& d : lanes) {
            const double lb = d.x / 8.0, lc = d.y / 8.0, la = 1 - lb - lc;
            const double q = la / w[0] + lb / w[1] + lc / w[2];
            const auto value = [&](double fa, double fb, double fc) { return (la * fa / w[0] + lb * fb / w[1] + lc * fc / w[2]) / q; };
            const auto derivative = [&](double fa, double fb, double fc, double dla, double dlb, double dlc) {
                const double f = value(fa, fb, fc);
                const double dq = dla / w[0] + dlb / w[1] + dlc / w[2];
                return (dla * fa / w[0] + dlb * fb / w[1] + dlc * fc / w[2] - f * dq) / q;
            };
            EXPECT_NEAR(d.ds_dx, derivative(-2, 6, -2, -0.125, 0.125, 0), 1e-14);
            EXPECT_NEAR(d.ds_dy, derivative(-2, 6, -2, -0.125, 0, 0.125), 1e-14);
            EXPECT_NEAR(d.dt_dx, derivative(3, 3, -5, -0.125, 0.125, 0), 1e-14);
            EXPECT_NEAR(d.dt_dy, derivative(3, 3, -5, -0.125, 0, 0.125), 1e-14);
        }
    }
}

TEST(RasterAttributes, ColourIsClampedAndTexcoordsAreNot) {
    RasterVertex a = at(0, 0, 0.3), b = at(16, 0, 0.3), c = at(0, 16, 0.3);
    a.color = {-1, 2, 0.5, 0.5};
    b.color = {-1, 2, 0.5, 0.5};
    c.color = {-1, 2, 0.5, 0.5};
    a.texcoord[0] = b.texcoord[0] = c.texcoord[0] = {-3.5, 7.25};
    for (const Fragment& f : collect(a, b, c, options_for(large_region))) {
        EXPECT_EQ(f.color, (std::array<double, 4>{0, 1, 0.5, 0.5}));
        EXPECT_EQ(f.s[0], -3.5);
        EXPECT_EQ(f.t[0], 7.25);
        EXPECT_EQ(f.z, 0.3);
    }
}

TEST(RasterDepth, WorkedExampleOfTheDocumentation) {
    // docs/rasterizer.md: a = (0.5, 0.5, z 0), b = (4.5, 0.5, z 1), c = (0.5, 4.5, z 0).
    RasterVertex a = at(0.5, 0.5, 0.0), b = at(4.5, 0.5, 1.0), c = at(0.5, 4.5, 0.0);
    a.color[0] = 0;
    b.color[0] = 1;
    c.color[0] = 0.5;
    RasterOptions options = options_for(large_region);
    options.depth_bits = 16;
    const auto fragments = collect(a, b, c, options);
    EXPECT_EQ(fragments.size(), 10u);
    auto find = [&](const std::vector<Fragment>& list, int x, int y) {
        return std::find_if(list.begin(), list.end(), [&](const Fragment& f) { return f.x == x && f.y == y; });
    };
    const auto centre = find(fragments, 1, 1);
    ASSERT_NE(centre, fragments.end());
    EXPECT_EQ(centre->z, 0.25);
    EXPECT_EQ(centre->color[0], 0.375);
    EXPECT_EQ(centre->depth, 16384u);
    EXPECT_NE(find(fragments, 3, 0), fragments.end()); // on the top edge
    EXPECT_EQ(find(fragments, 4, 0), fragments.end()); // on vertex b, closed by the right edge
    options.depth_bits = 24;
    EXPECT_EQ(find(collect(a, b, c, options), 1, 1)->depth, 4194304u);
    options.depth_bits = 16;
    options.offset = {2, 1};
    const auto offset = collect(a, b, c, options);
    EXPECT_DOUBLE_EQ(find(offset, 1, 1)->z, 0.75 + 1.0 / 65535);
    EXPECT_EQ(find(offset, 1, 1)->depth, 49152u);
}

TEST(RasterDepth, CodesFor16And24BitBuffers) {
    // A flat triangle at z = ¼: 0.25·65535 = 16383.75 → 16384; 0.25·16777215 = 4194303.75 → 4194304.
    const RasterVertex a = at(0, 0, 0.25), b = at(8, 0, 0.25), c = at(0, 8, 0.25);
    for (auto [bits, code, code_plus_units] : {std::tuple{16, 16384u, 16387u}, std::tuple{24, 4194304u, 4194307u}}) {
        RasterOptions options = options_for(large_region);
        options.depth_bits = bits;
        for (const Fragment& f : collect(a, b, c, options)) ASSERT_EQ(f.depth, code);
        options.offset.units = 3; // r = 1/(2^bits − 1): three codes further
        for (const Fragment& f : collect(a, b, c, options)) {
            ASSERT_EQ(f.depth, code_plus_units);
            ASSERT_EQ(f.z, 0.25 + 3.0 / double((1u << bits) - 1));
        }
    }
    RasterOptions no_depth = options_for(large_region);
    no_depth.depth_bits = 0;
    no_depth.offset.units = 5; // no depth buffer: r = 0
    for (const Fragment& f : collect(a, b, c, no_depth)) {
        EXPECT_EQ(f.depth, 0u);
        EXPECT_EQ(f.z, 0.25);
    }
}

TEST(RasterDepth, SlopedTriangleCodesAndSlopeOffset) {
    // z = x/256 across the triangle: ∂z/∂x = 1/256, ∂z/∂y = 0. Pixel (10, 3) has z = 10.5/256.
    // With factor 2: o = 2/256, z' = 12.5/256 = 0.048828125;
    // 16 bits: 0.048828125·65535 = 3199.95… → 3200; 24 bits: ·16777215 = 819199.95… → 819200.
    const RasterVertex a = at(0, 0, 0.0), b = at(256, 0, 1.0), c = at(0, 64, 0.0);
    for (auto [bits, code_without, code_with] : {std::tuple{16, 2688u, 3200u}, std::tuple{24, 688128u, 819200u}}) {
        // without offset: 10.5/256 = 0.041015625 → 16 bits 2687.96… → 2688; 24 bits 688127.96… → 688128
        RasterOptions options = options_for(RasterRegion{10, 3, 11, 4});
        options.depth_bits = bits;
        auto only = [&](const RasterOptions& o) {
            const auto fragments = collect(a, b, c, o);
            EXPECT_EQ(fragments.size(), 1u);
            return fragments.at(0);
        };
        const Fragment plain = only(options);
        EXPECT_DOUBLE_EQ(plain.z, 10.5 / 256);
        EXPECT_EQ(plain.depth, code_without);
        EXPECT_EQ(plain.depth, runtime::depth_code(10.5 / 256, bits));
        options.offset.factor = 2;
        const Fragment offset = only(options);
        EXPECT_DOUBLE_EQ(offset.z, 12.5 / 256);
        EXPECT_EQ(offset.depth, code_with);
    }
}

TEST(RasterDepth, OffsetSlopeIsTheLargerOfTheTwoPartialDerivatives) {
    // z = x/256 + 3y/512: ∂z/∂x = 1/256, ∂z/∂y = 3/512, m = 3/512 (the gradient's length would
    // be larger: the spec allows the max instead).
    auto z_at = [](double x, double y) { return x / 256 + 3 * y / 512; };
    const RasterVertex a = at(0, 0, z_at(0, 0)), b = at(64, 0, z_at(64, 0)), c = at(0, 64, z_at(0, 64));
    RasterOptions options = options_for(large_region);
    const auto plain = collect(a, b, c, options);
    options.offset.factor = 4;
    options.offset.units = -2;
    const auto offset = collect(a, b, c, options);
    ASSERT_EQ(plain.size(), offset.size());
    const double expected = 4 * 3.0 / 512 - 2.0 / double((1u << 24) - 1);
    for (std::size_t k = 0; k < plain.size(); ++k) {
        ASSERT_NEAR(offset[k].z - plain[k].z, expected, 1e-15);
        ASSERT_EQ(offset[k].depth, runtime::depth_code(offset[k].z, 24));
    }
    // Either winding gives the same slope.
    options.offset.units = 0;
    const auto forward = collect(a, b, c, options), backward = collect(a, c, b, options);
    ASSERT_EQ(forward.size(), backward.size());
    for (std::size_t k = 0; k < forward.size(); ++k) ASSERT_NEAR(forward[k].z, backward[k].z, 1e-15);
}

TEST(RasterDepth, OffsetDepthIsClampedToTheUnitRange) {
    const RasterVertex a = at(0, 0, 0.9), b = at(8, 0, 0.9), c = at(0, 8, 0.9);
    RasterOptions options = options_for(large_region);
    options.depth_bits = 16;
    options.offset.units = 65535.0 * 0.2; // +0.2
    for (const Fragment& f : collect(a, b, c, options)) {
        ASSERT_EQ(f.z, 1.0);
        ASSERT_EQ(f.depth, 65535u);
    }
    options.offset.units = -65535.0; // −1
    for (const Fragment& f : collect(a, b, c, options)) {
        ASSERT_EQ(f.z, 0.0);
        ASSERT_EQ(f.depth, 0u);
    }
}

TEST(RasterSpans, RowsSplitAtSpanCapacity) {
    // A wide flat triangle: top edge y = 2 (centres at y = 2.5 are in), left edge x = 5, and
    // the hypotenuse x = 6405 − 6400·(y − 2)/6 (a right edge).
    std::vector<std::tuple<int, int, int>> spans;
    auto record = [&](const FragmentSpan& span) { spans.push_back({span.row, span.x, span.count}); };
    const RasterOptions options = options_for(RasterRegion{0, 0, 2400, 10});
    EXPECT_GT(rasterize_triangle(at(5, 2), at(6405, 2), at(5, 8), options, record), 0u);
    // Row 2: x < 5871.67, so columns 5..2399 of the region (2395 pixels); row 7 (y = 7.5):
    // x < 538.33, columns 5..537 (533 pixels). Each is cut into spans of span_capacity, the
    // last one shorter.
    constexpr int capacity = runtime::span_capacity;
    static_assert(capacity < 533 && 2395 % capacity != 0 && 533 % capacity != 0);
    std::vector<std::tuple<int, int, int>> row2, row7;
    for (int x = 5; x < 2400; x += capacity) row2.push_back({2, x, std::min(capacity, 2400 - x)});
    for (int x = 5; x < 538; x += capacity) row7.push_back({7, x, std::min(capacity, 538 - x)});
    ASSERT_GE(spans.size(), row2.size() + row7.size());
    EXPECT_EQ(std::vector(spans.begin(), spans.begin() + std::ptrdiff_t(row2.size())), row2);
    EXPECT_EQ(std::vector(spans.end() - std::ptrdiff_t(row7.size()), spans.end()), row7);
}

TEST(RasterRegion, TilesGiveExactlyTheFullRasterizationBitForBit) {
    runtime::SplitMix64 random(99);
    const RasterRegion full{0, 0, 97, 61};
    for (int trial = 0; trial < 150; ++trial) {
        RasterVertex v[3];
        for (RasterVertex& vertex : v) {
            vertex = at(uniform(random, -20, 117), uniform(random, -20, 81), uniform(random, 0, 1), uniform(random, 0.25, 8));
            for (double& channel : vertex.color) channel = uniform(random, -0.2, 1.2);
            for (auto& set : vertex.texcoord) set = {uniform(random, -2, 3), uniform(random, -2, 3)};
        }
        RasterOptions options = options_for(full, max_coordinate_sets);
        options.depth_bits = trial % 2 ? 16 : 24;
        options.offset = {uniform(random, -2, 2), uniform(random, -4, 4)};
        const auto whole = collect(v[0], v[1], v[2], options);
        for (auto [tile_width, tile_height] : {std::pair{16, 16}, std::pair{7, 5}, std::pair{64, 1}}) {
            std::map<std::pair<int, int>, Fragment> tiled;
            for (int y = full.y0; y < full.y1; y += tile_height)
                for (int x = full.x0; x < full.x1; x += tile_width) {
                    RasterOptions tile = options;
                    tile.region = {x, y, std::min(x + tile_width, full.x1), std::min(y + tile_height, full.y1)};
                    for (const Fragment& f : collect(v[0], v[1], v[2], tile)) {
                        ASSERT_GE(f.x, tile.region.x0);
                        ASSERT_LT(f.x, tile.region.x1);
                        ASSERT_GE(f.y, tile.region.y0);
                        ASSERT_LT(f.y, tile.region.y1);
                        ASSERT_TRUE(tiled.emplace(std::pair{f.x, f.y}, f).second);
                    }
                }
            ASSERT_EQ(tiled.size(), whole.size()) << "trial " << trial;
            for (const Fragment& f : whole) ASSERT_EQ(tiled.at({f.x, f.y}), f) << "trial " << trial;
        }
    }
}

TEST(RasterRegion, BoundsAreTheBoxOfTheCoveredPixels) {
    runtime::SplitMix64 random(5);
    for (int trial = 0; trial < 1000; ++trial) {
        const RasterVertex a = at(uniform(random, -10, 50), uniform(random, -10, 50));
        const RasterVertex b = at(uniform(random, -10, 50), uniform(random, -10, 50));
        const RasterVertex c = trial % 5 == 0 ? at(a.x + uniform(random, 0, 1), a.y + uniform(random, 0, 1))
                                              : at(uniform(random, -10, 50), uniform(random, -10, 50));
        const int x0 = int(random.next() % 20), y0 = int(random.next() % 20);
        const RasterRegion region{x0, y0, x0 + 1 + int(random.next() % 30), y0 + 1 + int(random.next() % 30)};
        RasterRegion expected{};
        bool any = false;
        for (const Fragment& f : collect(a, b, c, options_for(region))) {
            if (!any) expected = {f.x, f.y, f.x + 1, f.y + 1};
            any = true;
            expected.x0 = std::min(expected.x0, f.x);
            expected.x1 = std::max(expected.x1, f.x + 1);
            expected.y0 = std::min(expected.y0, f.y);
            expected.y1 = std::max(expected.y1, f.y + 1);
        }
        ASSERT_EQ(triangle_bounds(a, b, c, region), expected) << "trial " << trial;
    }
}

TEST(RasterErrors, BadVerticesAndOptionsAreInputErrors) {
    auto message = [](auto&& call) {
        try {
            call();
        } catch (const InputError& error) {
            return error.diagnostic().message;
        }
        return std::string("no error");
    };
    const RasterOptions options = options_for(large_region);
    auto nothing = [](const FragmentSpan&) {};
    RasterVertex nan_colour = at(1, 1);
    nan_colour.color[2] = std::nan("");
    EXPECT_EQ(message([&] { rasterize_triangle(nan_colour, at(5, 1), at(1, 5), options, nothing); }),
              "rasterizer: a vertex value is not finite");
    EXPECT_EQ(message([&] { rasterize_triangle(at(1, 1), at(5, 1, 0.5, 0.0), at(1, 5), options, nothing); }),
              "rasterizer: vertex w must be > 0");
    EXPECT_EQ(message([&] { rasterize_triangle(at(1, 1), at(5, 1), at(1, 2e6), options, nothing); }),
              "rasterizer: a vertex lies beyond ±1048576 pixels");
    EXPECT_EQ(message([&] { triangle_bounds(at(1, 1), at(5, 1, 0.5, -1.0), at(1, 5), large_region); }),
              "rasterizer: vertex w must be > 0");
    RasterOptions bad = options;
    bad.coordinate_sets = 5;
    EXPECT_EQ(message([&] { rasterize_triangle(at(1, 1), at(5, 1), at(1, 5), bad, nothing); }),
              "rasterizer: coordinate_sets must be 0..4, got 5");
    bad = options;
    bad.depth_bits = 33;
    EXPECT_EQ(message([&] { rasterize_triangle(at(1, 1), at(5, 1), at(1, 5), bad, nothing); }),
              "rasterizer: depth_bits must be 0..32, got 33");
    bad = options;
    bad.offset.factor = INFINITY;
    EXPECT_EQ(message([&] { rasterize_triangle(at(1, 1), at(5, 1), at(1, 5), bad, nothing); }),
              "rasterizer: polygon offset is not finite");
    // The limit itself is accepted.
    EXPECT_EQ(message([&] { rasterize_triangle(at(-1048576, 1), at(1048576, 1), at(1, 1048576), options, nothing); }), "no error");
}

} // namespace
} // namespace passplan::raster
