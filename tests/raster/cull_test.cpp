// Face culling: the facing of a triangle is the sign of the §3.5.1 area in GL's window
// coordinates (y up), decided on the rasterizer's snapped vertices; every cull mode and
// front face against the spec's table; the names scene files use.

#include "raster/cull.hpp"

#include "raster/raster.hpp"
#include "runtime/prng.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace passplan::raster {
namespace {

RasterVertex at(double x, double y) {
    RasterVertex v;
    v.x = x;
    v.y = y;
    return v;
}

// In image coordinates (y down): top-left, bottom-left, bottom-right is counter-clockwise as
// the image is seen; the reverse order is clockwise.
const RasterVertex ccw[3] = {at(2, 2), at(2, 10), at(10, 10)};
const RasterVertex cw[3] = {at(2, 2), at(10, 10), at(2, 10)};

// §3.5.1's a = ½ Σ (x_i y_{i+1} − x_{i+1} y_i) over the snapped vertices in GL's window
// coordinates, whose y counts up from the bottom of a framebuffer `height` pixels high; in
// units of 1/256 pixel squared.
double gl_area(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, int height) {
    const RasterVertex* vertex[3] = {&a, &b, &c};
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
        const RasterVertex& p = *vertex[i];
        const RasterVertex& q = *vertex[(i + 1) % 3];
        const double px = double(snap_to_subpixel(p.x)), py = double(height) * 256 - double(snap_to_subpixel(p.y));
        const double qx = double(snap_to_subpixel(q.x)), qy = double(height) * 256 - double(snap_to_subpixel(q.y));
        sum += px * qy - qx * py;
    }
    return sum / 2;
}

TEST(CullArea, IsTheRasterizersDoubledAreaInImageCoordinates) {
    // 8 × 8 pixels, halved: 32 pixels, 32·256² in snapped units, doubled.
    EXPECT_EQ(snapped_doubled_area(ccw[0], ccw[1], ccw[2]), -2 * 32 * 65536);
    EXPECT_EQ(snapped_doubled_area(cw[0], cw[1], cw[2]), 2 * 32 * 65536);
    EXPECT_EQ(gl_area(ccw[0], ccw[1], ccw[2], 16), 32.0 * 65536);
    // A vertex less than half a sub-pixel off the line through the others snaps onto it: no area.
    EXPECT_EQ(snapped_doubled_area(at(1, 1), at(1.0009, 5), at(1, 9)), 0);
    EXPECT_THROW(snapped_doubled_area(at(0, 0), at(std::numeric_limits<double>::quiet_NaN(), 1), at(1, 0)), InputError);
    EXPECT_THROW(snapped_doubled_area(at(0, 0), at(2e6, 1), at(1, 0)), InputError);
}

TEST(CullArea, IsMinusTwiceTheSpecsAreaOnRandomTriangles) {
    runtime::SplitMix64 random(11);
    auto coordinate = [&] { return double(random.next() >> 11) * 0x1p-53 * 200.0 - 50.0; };
    int front = 0, back = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const RasterVertex a = at(coordinate(), coordinate()), b = at(coordinate(), coordinate()),
                           c = at(coordinate(), coordinate());
        const std::int64_t area = snapped_doubled_area(a, b, c);
        // GL's y is height − y: a reflection, so the area changes sign whatever the height.
        for (int height : {1, 100, 4096}) EXPECT_EQ(double(area), -2 * gl_area(a, b, c, height)) << trial;
        EXPECT_EQ(front_facing(area, FrontFace::Ccw), gl_area(a, b, c, 100) > 0) << trial;
        EXPECT_EQ(front_facing(area, FrontFace::Cw), gl_area(a, b, c, 100) < 0) << trial;
        (front_facing(area, FrontFace::Ccw) ? front : back) += 1;
    }
    EXPECT_GT(front, 1000);
    EXPECT_GT(back, 1000);
}

// The spec's table: with the test off everything is drawn; BACK draws the front-facing,
// FRONT the back-facing, FRONT_AND_BACK no polygon; FrontFace says which winding is front.
TEST(CullState, EveryModeAndFrontFaceOnBothWindings) {
    struct Case {
        CullMode mode;
        FrontFace front_face;
        bool ccw_drawn, cw_drawn;
    };
    const Case cases[] = {
        {CullMode::None, FrontFace::Ccw, true, true},          {CullMode::None, FrontFace::Cw, true, true},
        {CullMode::Back, FrontFace::Ccw, true, false},         {CullMode::Back, FrontFace::Cw, false, true},
        {CullMode::Front, FrontFace::Ccw, false, true},        {CullMode::Front, FrontFace::Cw, true, false},
        {CullMode::FrontAndBack, FrontFace::Ccw, false, false}, {CullMode::FrontAndBack, FrontFace::Cw, false, false},
    };
    const std::int64_t ccw_area = snapped_doubled_area(ccw[0], ccw[1], ccw[2]);
    const std::int64_t cw_area = snapped_doubled_area(cw[0], cw[1], cw[2]);
    for (const Case& c : cases) {
        const CullState state{c.mode, c.front_face};
        const std::string what = std::string(name_of(c.mode)) + " " + std::string(name_of(c.front_face));
        EXPECT_EQ(!culled(ccw_area, state), c.ccw_drawn) << what;
        EXPECT_EQ(!culled(cw_area, state), c.cw_drawn) << what;
    }
}

TEST(CullState, AZeroAreaTriangleIsBackFacing) {
    // "If this sign is positive, the polygon is frontfacing; otherwise, it is back facing."
    EXPECT_FALSE(front_facing(0, FrontFace::Ccw));
    EXPECT_FALSE(front_facing(0, FrontFace::Cw));
    EXPECT_TRUE(culled(0, CullState{CullMode::Back, FrontFace::Ccw}));
    EXPECT_FALSE(culled(0, CullState{CullMode::Front, FrontFace::Cw}));
}

TEST(CullNames, RoundTrip) {
    for (const auto& [mode, name] : cull_mode_names()) EXPECT_EQ(name_of(mode), name);
    for (const auto& [face, name] : front_face_names()) EXPECT_EQ(name_of(face), name);
    EXPECT_EQ(cull_mode_names().size(), 4u);
    EXPECT_EQ(name_of(CullMode::FrontAndBack), "front_and_back");
    EXPECT_EQ(name_of(FrontFace::Cw), "cw");
    EXPECT_EQ(CullState{}, (CullState{CullMode::None, FrontFace::Ccw})); // GL's defaults, culling off
}

} // namespace
} // namespace passplan::raster
