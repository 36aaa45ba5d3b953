#include "raster/clip.hpp"

#include "runtime/prng.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace passplan::raster {
namespace {

ClipVertex clip(double x, double y, double z, double w) {
    ClipVertex v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.w = w;
    return v;
}

double uniform(runtime::SplitMix64& random, double low, double high) {
    return low + (high - low) * double(random.next() >> 11) * 0x1p-53;
}

double window_area(const std::array<RasterVertex, 3>& t) {
    return (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x);
}

TEST(ClipInside, WholeTriangleIsMappedExactly) {
    ClipVertex a = clip(0, 0, 0, 1), b = clip(1, 0.5, -0.5, 2), c = clip(-2, -2, 2, 2);
    a.color = {0.1, 0.2, 0.3, 0.4};
    b.texcoord[3] = {5, -6};
    std::vector<std::array<RasterVertex, 3>> out;
    clip_to_window(a, b, c, 64, 32, out);
    ASSERT_EQ(out.size(), 1u);
    const auto& [wa, wb, wc] = out[0];
    // x_w = (x/w + 1)·32, image y = (1 − y/w)·16, z_w = (z/w + 1)/2
    EXPECT_EQ(wa.x, 32.0);
    EXPECT_EQ(wa.y, 16.0);
    EXPECT_EQ(wa.z, 0.5);
    EXPECT_EQ(wa.w, 1.0);
    EXPECT_EQ(wb.x, 48.0);
    EXPECT_EQ(wb.y, 12.0);
    EXPECT_EQ(wb.z, 0.375);
    EXPECT_EQ(wb.w, 2.0);
    EXPECT_EQ(wc.x, 0.0); // on the boundary x = −w: still inside
    EXPECT_EQ(wc.y, 32.0);
    EXPECT_EQ(wc.z, 1.0);
    EXPECT_EQ(wa.color, (std::array<double, 4>{0.1, 0.2, 0.3, 0.4}));
    EXPECT_EQ(wb.texcoord[3], (std::array<double, 2>{5, -6}));
    EXPECT_EQ(wc.color, (std::array<double, 4>{1, 1, 1, 1}));
}

TEST(ClipOutside, TrianglesOutsideTheVolumeProduceNothing) {
    std::vector<std::array<RasterVertex, 3>> out;
    clip_to_window(clip(2, 0, 0, 1), clip(3, 1, 0, 1), clip(2, -1, 0, 1), 8, 8, out);      // beyond x = w
    clip_to_window(clip(0, 0, -2, 1), clip(0.5, 0, -3, 1), clip(0, 0.5, -5, 1), 8, 8, out); // in front of the near plane
    clip_to_window(clip(0, 0, 0, -1), clip(0.5, 0, 0, -2), clip(0, 0.5, 0, -1), 8, 8, out); // all behind the eye
    clip_to_window(clip(2, 0, 0, 1), clip(0, 2, 0, 1), clip(2, 2, 0, 1), 8, 8, out);        // beyond a corner, no plane alone
    EXPECT_TRUE(out.empty());
}

TEST(ClipNearPlane, CutsTheCrossingEdgesAtTheirPlanePoint) {
    // b is in front of the near plane z = −w (w + z = −2); a and c are inside (w + z = 1).
    // Edge a→b is cut at t = 1/3 from a, edge c→b at t = 1/3 from c.
    ClipVertex a = clip(0, 0, 0, 1), b = clip(0, 0.5, -3, 1), c = clip(0.5, 0, 0, 1);
    a.color = {1, 0, 0, 1};
    b.color = {0, 0, 1, 1};
    c.color = {0, 1, 0, 0};
    a.texcoord[0] = {0, 0};
    b.texcoord[0] = {3, 6};
    c.texcoord[0] = {-3, 0};
    std::vector<std::array<RasterVertex, 3>> out;
    clip_to_window(a, b, c, 6, 6, out);
    ASSERT_EQ(out.size(), 2u); // the quadrilateral a, ab, cb, c as a fan from a
    const RasterVertex& ab = out[0][1];
    const RasterVertex& cb = out[0][2];
    EXPECT_EQ(out[1][0].x, out[0][0].x);
    EXPECT_EQ(out[1][1].x, cb.x);
    EXPECT_EQ(out[1][2].x, 4.5); // c: (0.5 + 1)·3
    // ab = (0, 1/6, −1, 1): window (3, (1 − 1/6)·3 = 2.5, 0)
    EXPECT_EQ(ab.x, 3.0);
    EXPECT_DOUBLE_EQ(ab.y, 2.5);
    EXPECT_EQ(ab.z, 0.0); // exactly on the near plane
    EXPECT_EQ(ab.w, 1.0);
    EXPECT_DOUBLE_EQ(ab.color[0], 2.0 / 3);
    EXPECT_DOUBLE_EQ(ab.color[2], 1.0 / 3);
    EXPECT_EQ(ab.color[3], 1.0);
    EXPECT_DOUBLE_EQ(ab.texcoord[0][0], 1.0);
    EXPECT_DOUBLE_EQ(ab.texcoord[0][1], 2.0);
    // cb = c + (b − c)/3 = (1/3, 1/6, −1, 1): window (4, 2.5, 0)
    EXPECT_DOUBLE_EQ(cb.x, 4.0);
    EXPECT_DOUBLE_EQ(cb.y, 2.5);
    EXPECT_EQ(cb.z, 0.0);
    EXPECT_DOUBLE_EQ(cb.color[1], 2.0 / 3);
    EXPECT_DOUBLE_EQ(cb.color[2], 1.0 / 3);
    EXPECT_DOUBLE_EQ(cb.color[3], 1.0 / 3);
    EXPECT_DOUBLE_EQ(cb.texcoord[0][0], -1.0);
    EXPECT_DOUBLE_EQ(cb.texcoord[0][1], 2.0);
}

TEST(ClipSidePlane, AttributesOnTheCutEdgeAndExactBoundary) {
    // b is beyond x = w (w − x = −2): both of its edges are cut at t = 1/3 from the inside.
    ClipVertex a = clip(0, 0, 0, 1), b = clip(3, 0, 0.6, 1), c = clip(0, 1, 0, 1);
    a.texcoord[1] = {0, 0};
    b.texcoord[1] = {1, 2};
    c.texcoord[1] = {1, 1};
    b.color = {0.4, 0.4, 0.4, 0.4};
    std::vector<std::array<RasterVertex, 3>> out;
    clip_to_window(a, b, c, 4, 4, out);
    ASSERT_EQ(out.size(), 2u);
    const RasterVertex& ab = out[0][1];
    const RasterVertex& cb = out[0][2];
    EXPECT_EQ(ab.x, 4.0); // x = w exactly: the right edge of the framebuffer
    EXPECT_EQ(cb.x, 4.0);
    EXPECT_DOUBLE_EQ(ab.z, (0.2 + 1) / 2);
    EXPECT_DOUBLE_EQ(ab.texcoord[1][0], 1.0 / 3);
    EXPECT_DOUBLE_EQ(ab.texcoord[1][1], 2.0 / 3);
    EXPECT_DOUBLE_EQ(ab.color[0], 0.8); // 1 + (0.4 − 1)/3
    EXPECT_DOUBLE_EQ(cb.y, (1 - 2.0 / 3) * 2); // y = 1 + (0 − 1)/3
    EXPECT_DOUBLE_EQ(cb.texcoord[1][0], 1.0);
    EXPECT_DOUBLE_EQ(cb.texcoord[1][1], 4.0 / 3);
}

TEST(ClipBehindEye, VerticesWithNonPositiveWAreClippedAway) {
    // c is behind the eye (w < 0); the origin of clip space (w = 0) is clipped too.
    const ClipVertex a = clip(-0.5, -0.5, 0, 1), b = clip(0.5, -0.5, 0, 1);
    for (const ClipVertex& c : {clip(0, 0.4, -3, -1), clip(0, 0, 0, 0), clip(0.3, 2, -0.5, -0.01)}) {
        std::vector<std::array<RasterVertex, 3>> out;
        clip_to_window(a, b, c, 16, 16, out);
        ASSERT_FALSE(out.empty());
        for (const auto& triangle : out)
            for (const RasterVertex& v : triangle) {
                EXPECT_GE(v.w, min_clip_w);
                EXPECT_GE(v.x, -1e-9);
                EXPECT_LE(v.x, 16 + 1e-9);
                EXPECT_GE(v.y, -1e-9);
                EXPECT_LE(v.y, 16 + 1e-9);
                EXPECT_GE(v.z, -1e-12);
                EXPECT_LE(v.z, 1 + 1e-12);
            }
        // The rasterizer accepts every output vertex.
        RasterOptions options;
        options.region = {0, 0, 16, 16};
        for (const auto& [p, q, r] : out) EXPECT_NO_THROW(rasterize_triangle(p, q, r, options, [](const FragmentSpan&) {}));
    }
}

// A perspective projection (90° field of view, near 1, far 10) of an eye-space point.
ClipVertex project(double x, double y, double z) {
    return clip(x, y, (-11.0 / 9) * z - 20.0 / 9, -z);
}

TEST(ClipSharedEdge, BothTrianglesCutTheEdgeAtTheSamePoint) {
    // A planar convex quad whose diagonal p0–p2 runs from inside the frustum to behind the near
    // plane (or behind the eye), split along that diagonal. The near-plane cut point of the
    // shared edge must be bit-identical in both halves, and the rasterized halves must not
    // overlap.
    runtime::SplitMix64 random(3);
    for (int trial = 0; trial < 500; ++trial) {
        const double p0[3] = {uniform(random, -0.4, 0.4), uniform(random, -0.4, 0.4), -3};
        const double p2[3] = {uniform(random, -0.4, 0.4), uniform(random, -0.4, 0.4), uniform(random, -0.9, 2)};
        const double normal[3] = {uniform(random, -1, 1), uniform(random, -1, 1), uniform(random, -1, 1)};
        auto on_side = [&](double along, double distance) {
            double q[3];
            for (int k = 0; k < 3; ++k) q[k] = p0[k] + along * (p2[k] - p0[k]) + distance * normal[k];
            return project(q[0], q[1], q[2]);
        };
        const ClipVertex a = project(p0[0], p0[1], p0[2]), c = project(p2[0], p2[1], p2[2]);
        const ClipVertex b = on_side(uniform(random, 0.1, 0.9), uniform(random, 0.2, 1.5));
        const ClipVertex d = on_side(uniform(random, 0.1, 0.9), -uniform(random, 0.2, 1.5));
        std::vector<std::array<RasterVertex, 3>> first, second;
        clip_to_window(a, b, c, 32, 32, first);  // shares edge a–c ...
        clip_to_window(c, d, a, 32, 32, second); // ... walked the other way
        ASSERT_FALSE(first.empty());
        ASSERT_FALSE(second.empty());
        std::map<std::pair<int, int>, int> coverage;
        auto count = [&](const std::vector<std::array<RasterVertex, 3>>& triangles) {
            RasterOptions options;
            options.region = {0, 0, 32, 32};
            for (const auto& [p, q, r] : triangles)
                rasterize_triangle(p, q, r, options, [&](const FragmentSpan& span) {
                    for (int lane = 0; lane < span.count; ++lane) ++coverage[{span.x + lane, span.row}];
                });
        };
        count(first);
        count(second);
        for (const auto& [pixel, n] : coverage) ASSERT_EQ(n, 1) << "trial " << trial;
        // Vertices on the near plane (window z = 0 exactly); the shared edge's cut is in both.
        auto near_points = [](const std::vector<std::array<RasterVertex, 3>>& triangles) {
            std::vector<std::array<double, 3>> points;
            for (const auto& triangle : triangles)
                for (const RasterVertex& v : triangle)
                    if (v.z == 0.0) points.push_back({v.x, v.y, v.w});
            return points;
        };
        const auto near_first = near_points(first), near_second = near_points(second);
        const bool shared = std::any_of(near_first.begin(), near_first.end(), [&](const auto& point) {
            return std::find(near_second.begin(), near_second.end(), point) != near_second.end();
        });
        ASSERT_TRUE(shared) << "trial " << trial;
    }
}

TEST(ClipWinding, OutputKeepsTheInputWinding) {
    runtime::SplitMix64 random(11);
    int clipped = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        ClipVertex v[3];
        for (ClipVertex& vertex : v) vertex = clip(uniform(random, -3, 3), uniform(random, -3, 3), uniform(random, -3, 3), uniform(random, 0.5, 2));
        const double sign = window_area({to_window(v[0], 40, 30), to_window(v[1], 40, 30), to_window(v[2], 40, 30)});
        std::vector<std::array<RasterVertex, 3>> out;
        clip_to_window(v[0], v[1], v[2], 40, 30, out);
        if (out.size() > 1) ++clipped;
        for (const auto& triangle : out) {
            const double area = window_area(triangle);
            if (std::abs(area) > 1e-9) {
                ASSERT_EQ(area > 0, sign > 0) << "trial " << trial;
            }
            for (const RasterVertex& vertex : triangle) {
                ASSERT_GE(vertex.x, -1e-9);
                ASSERT_LE(vertex.x, 40 + 1e-9);
                ASSERT_GE(vertex.y, -1e-9);
                ASSERT_LE(vertex.y, 30 + 1e-9);
            }
        }
    }
    EXPECT_GT(clipped, 100); // the trials did exercise clipping
}

TEST(ClipErrors, NonFiniteValuesAreInputErrors) {
    ClipVertex bad = clip(0, 0, 0, 1);
    bad.texcoord[2][1] = INFINITY;
    std::vector<std::array<RasterVertex, 3>> out;
    try {
        clip_to_window(clip(0, 0, 0, 1), bad, clip(1, 0, 0, 1), 8, 8, out);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message, "clipper: a vertex value is not finite");
    }
}

} // namespace
} // namespace passplan::raster
