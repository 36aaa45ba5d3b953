// Composed objects: which objects are composed, the groups their triangles are drawn in (no
// pixel covered twice within one), the format the scratch buffer is read back as, and the
// composite pass that carries the object's state.

#include "scene/composite.hpp"

#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

namespace passplan::scene {
namespace {

using Triangle = std::array<raster::RasterVertex, 3>;

raster::RasterVertex at(double x, double y) {
    raster::RasterVertex vertex;
    vertex.x = x;
    vertex.y = y;
    return vertex;
}

// The two triangles of the square (x0, y0)–(x1, y1), split along its diagonal.
std::vector<Triangle> square(double x0, double y0, double x1, double y1) {
    return {{at(x0, y0), at(x1, y0), at(x1, y1)}, {at(x0, y0), at(x1, y1), at(x0, y1)}};
}

std::vector<Triangle> joined(std::vector<Triangle> a, const std::vector<Triangle>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

TEST(Composite, WhichObjectsAreComposed) {
    SceneObject object;
    object.depth.enabled = true;
    EXPECT_FALSE(needs_composition(object, 1, 24));
    EXPECT_FALSE(needs_composition(object, 2, 24)); // depth EQUAL finds what the first pass drew
    EXPECT_TRUE(needs_composition(object, 2, 0));   // no depth buffer
    SceneObject no_writes = object;
    no_writes.depth.write = false;
    EXPECT_TRUE(needs_composition(no_writes, 2, 24));
    SceneObject no_test = object;
    no_test.depth.enabled = false;
    EXPECT_TRUE(needs_composition(no_test, 3, 24));
    SceneObject glass = object;
    glass.transparent = true;
    EXPECT_FALSE(needs_composition(glass, 1, 24));
    EXPECT_TRUE(needs_composition(glass, 2, 24));
    SceneObject cut_out = object;
    cut_out.alpha_test.enabled = true;
    EXPECT_TRUE(needs_composition(cut_out, 2, 24));
}

TEST(Composite, GroupsAreRunsOfTrianglesThatShareNoPixel) {
    EXPECT_TRUE(disjoint_groups({}, 8, 8).empty());
    // A square's halves share the diagonal's edge, never a pixel.
    EXPECT_EQ(disjoint_groups(square(0, 0, 4, 4), 8, 8), (std::vector<std::size_t>{0}));
    // Two squares side by side are one group; overlapping ones start a second at the overlap.
    EXPECT_EQ(disjoint_groups(joined(square(0, 0, 4, 4), square(4, 0, 8, 4)), 8, 8), (std::vector<std::size_t>{0}));
    EXPECT_EQ(disjoint_groups(joined(square(0, 0, 4, 4), square(2, 2, 6, 6)), 8, 8), (std::vector<std::size_t>{0, 2}));
    // A third square over the first only joins the second group, which it does not overlap;
    // one over the second starts a third.
    EXPECT_EQ(disjoint_groups(joined(joined(square(0, 0, 4, 4), square(2, 2, 6, 6)), square(0, 0, 2, 2)), 8, 8),
              (std::vector<std::size_t>{0, 2}));
    EXPECT_EQ(disjoint_groups(joined(joined(square(0, 0, 4, 4), square(2, 2, 6, 6)), square(5, 5, 6, 6)), 8, 8),
              (std::vector<std::size_t>{0, 2, 4}));
}

TEST(Composite, TheScratchBufferIsReadWithEveryComponentItKeeps) {
    EXPECT_EQ(scratch_texture_format(PixelFormat::Rgba8888), TextureFormat::Rgba);
    EXPECT_EQ(scratch_texture_format(PixelFormat::Rgba4444), TextureFormat::Rgba);
    EXPECT_EQ(scratch_texture_format(PixelFormat::Rgb565), TextureFormat::Rgb);
    EXPECT_EQ(scratch_texture_format(PixelFormat::L8), TextureFormat::Luminance);
    EXPECT_EQ(scratch_texture_format(PixelFormat::A8), TextureFormat::Alpha);
}

TEST(Composite, TheCompositePassCarriesTheObjectsState) {
    const Scene scene = parse(R"({"passplan_scene": 1, "framebuffer": {"size": "4x4", "stencil_bits": 8, "dither": true},
        "objects": [{"material": "color", "rect": [0, 0, 4, 4], "transparent": true,
                     "blend": {"source": "ONE", "destination": "ONE"}, "stencil": {"function": "EQUAL", "reference": 3},
                     "alpha_test": {"function": "GREATER", "reference": 9}, "depth": {"offset_units": -1}}]})");
    const SceneObject& object = scene.objects[0];
    const plan::Pass pass = composite_pass(scene, object);
    ASSERT_EQ(pass.stages.size(), 1u);
    EXPECT_EQ(pass.stages[0].texture, scratch_texture_name);
    EXPECT_EQ(pass.stages[0].rgb.function, CombineFunction::Replace);
    EXPECT_EQ(pass.stages[0].alpha.function, CombineFunction::Replace);
    EXPECT_EQ(pass.blend, object.blend);
    EXPECT_EQ(pass.stencil, object.stencil);
    EXPECT_EQ(pass.alpha_test, object.alpha_test);
    EXPECT_EQ(pass.depth, object.depth);
    EXPECT_FALSE(pass.depth.write);
    EXPECT_TRUE(pass.dither);
    EXPECT_FALSE(pass.fog.has_value());
    // An opaque object replaces what it covers.
    SceneObject opaque = object;
    opaque.transparent = false;
    EXPECT_FALSE(composite_pass(scene, opaque).blend.enabled);
}

} // namespace
} // namespace passplan::scene
