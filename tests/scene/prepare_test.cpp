// Preparing a scene: face culling sets triangles apart before anything is drawn. A culled
// triangle is never rasterized, and what is drawn is exactly the image of the scene without
// it, in pixel and in clip space, for every cull mode and front face.

#include "scene/prepare.hpp"

#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"
#include "scene/exact_render.hpp"
#include "scene/render.hpp"
#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

namespace passplan::scene {
namespace {

RenderResult render(const Scene& scene, bool skip = true) {
    RenderOptions options;
    options.skip = skip;
    return render_scene(prepare_scene(scene), options);
}

// A 16×16 scene of one red object with `vertices` and `triangles` (JSON text) and `state`
// (more object fields, each followed by a comma).
std::string one_object(const std::string& state, const std::string& vertices, const std::string& triangles,
                       const std::string& space = "pixels") {
    return R"({"passplan_scene": 1, "framebuffer": {"size": "16x16"}, "clear": {"color": "#000000ff"},
        "objects": [{"name": "mesh", "material": "color", "color": "#ff0000", "space": ")" + space + R"(", )" + state +
           R"( "vertices": )" + vertices + R"(, "triangles": )" + triangles + "}]}";
}

// The square (2, 2)–(10, 10) in pixels: 0 top-left, 1 top-right, 2 bottom-right, 3 bottom-left.
const std::string square =
    R"([{"position": [2, 2]}, {"position": [10, 2]}, {"position": [10, 10]}, {"position": [2, 10]}])";
// Its lower-left half, counter-clockwise as the image is seen (down the left side, then
// right along the bottom), and its upper-right half, clockwise; each alone and both.
const std::string ccw_half = "[[0, 3, 2]]", cw_half = "[[0, 1, 2]]", both_halves = "[[0, 3, 2], [0, 1, 2]]";
const std::string cull_back = R"("cull": "back",)", cull_front = R"("cull": "front",)";

TEST(SceneCull, OfAQuadOfBothWindingsBackCullingDrawsExactlyTheFrontHalf) {
    const RenderResult culled = render(parse(one_object(cull_back, square, both_halves)));
    const RenderResult front_only = render(parse(one_object("", square, ccw_half)));
    EXPECT_EQ(culled.framebuffer.color, front_only.framebuffer.color);
    EXPECT_EQ(culled.framebuffer.depth, front_only.framebuffer.depth);
    // The diagonal's centres belong to the upper-right half (a left edge there, a right edge
    // here), so the lower-left half covers the centres strictly below it: 0 + 1 + … + 7.
    EXPECT_EQ(culled.counters.visible_pixels, 28u);
    EXPECT_EQ(culled.counters.fragments.rasterized, 28u);
    const runtime::Texture image = runtime::read_rgba8(culled.framebuffer);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const bool inside = x >= 2 && x < 10 && y >= 2 && y < 10 && y > x;
            EXPECT_EQ(image.at(x, y), inside ? (Rgba8{255, 0, 0, 255}) : (Rgba8{0, 0, 0, 255})) << x << ", " << y;
        }
    ASSERT_EQ(culled.counters.objects.size(), 1u);
    EXPECT_EQ(culled.counters.triangles.drawn, 1u);
    EXPECT_EQ(culled.counters.triangles.culled, 1u);
    EXPECT_EQ(culled.counters.objects[0].triangles.culled, 1u);

    // Front culling keeps the other half, 36 pixels; both halves are the whole square.
    const RenderResult front_culled = render(parse(one_object(cull_front, square, both_halves)));
    EXPECT_EQ(front_culled.framebuffer.color, render(parse(one_object("", square, cw_half))).framebuffer.color);
    EXPECT_EQ(front_culled.counters.visible_pixels, 36u);
    EXPECT_EQ(render(parse(one_object("", square, both_halves))).counters.visible_pixels, 64u);
}

// The same triangles in clip space: y points up there, and the viewport flips it back, so a
// triangle counter-clockwise in clip coordinates is counter-clockwise as the image is seen.
const std::string clip_square = R"([{"position": [-0.75, 0.75]}, {"position": [0.25, 0.75]},
    {"position": [0.25, -0.25]}, {"position": [-0.75, -0.25]}])";

TEST(SceneCull, EveryModeAndFrontFaceOnBothWindingsInBothSpaces) {
    struct Case {
        const char* cull;
        const char* front_face;
        bool ccw_drawn, cw_drawn;
    };
    const Case cases[] = {
        {"none", "ccw", true, true},   {"none", "cw", true, true},    {"back", "ccw", true, false},
        {"back", "cw", false, true},   {"front", "ccw", false, true}, {"front", "cw", true, false},
        {"front_and_back", "ccw", false, false}, {"front_and_back", "cw", false, false},
    };
    for (const char* space : {"pixels", "clip"}) {
        const std::string& vertices = std::string(space) == "pixels" ? square : clip_square;
        const RenderResult blank = render(parse(one_object(R"("cull": "front_and_back",)", vertices, ccw_half, space)));
        EXPECT_EQ(blank.counters.visible_pixels, 0u);
        for (const Case& c : cases) {
            const std::string state =
                std::string(R"("cull": ")") + c.cull + R"(", "front_face": ")" + c.front_face + R"(",)";
            for (const bool ccw : {true, false}) {
                const std::string& triangles = ccw ? ccw_half : cw_half;
                const RenderResult result = render(parse(one_object(state, vertices, triangles, space)));
                const bool drawn = ccw ? c.ccw_drawn : c.cw_drawn;
                const std::string what =
                    std::string(space) + " " + c.cull + " " + c.front_face + (ccw ? " ccw" : " cw");
                // Drawn: the image without culling; culled: the clear colour alone, nothing rasterized.
                const RenderResult expected = drawn ? render(parse(one_object("", vertices, triangles, space))) : blank;
                EXPECT_EQ(result.framebuffer.color, expected.framebuffer.color) << what;
                EXPECT_EQ(result.counters.visible_pixels, drawn ? (ccw ? 28u : 36u) : 0u) << what;
                EXPECT_EQ(result.counters.fragments.rasterized, drawn ? (ccw ? 28u : 36u) : 0u) << what;
                EXPECT_EQ(result.counters.triangles.drawn, drawn ? 1u : 0u) << what;
                EXPECT_EQ(result.counters.triangles.culled, drawn ? 0u : 1u) << what;
            }
        }
    }
}

TEST(SceneCull, AClippedTriangleIsCulledWholeByItsPolygonsArea) {
    // Beyond the right and the top plane: clipping leaves a pentagon, a fan of three.
    const std::string vertices =
        R"([{"position": [-0.5, -0.5]}, {"position": [1.5, -0.5]}, {"position": [-0.5, 1.5]}])";
    const std::string ccw_triangle = "[[0, 1, 2]]"; // y up: right, then up
    const Scene unculled = parse(one_object("", vertices, ccw_triangle, "clip"));
    const PreparedScene plain = prepare_scene(unculled);
    const std::size_t fan = plain.objects[0].triangles.size();
    EXPECT_EQ(fan, 3u);
    EXPECT_TRUE(plain.objects[0].culled_triangles.empty());

    const Scene front = parse(one_object(cull_front, vertices, ccw_triangle, "clip"));
    const PreparedScene culled = prepare_scene(front);
    EXPECT_TRUE(culled.objects[0].triangles.empty());
    EXPECT_EQ(culled.objects[0].culled_triangles.size(), fan);
    EXPECT_EQ(render_scene(culled).counters.fragments.rasterized, 0u);

    const Scene back = parse(one_object(cull_back, vertices, ccw_triangle, "clip"));
    const PreparedScene kept = prepare_scene(back);
    EXPECT_EQ(kept.objects[0].triangles.size(), fan);
    EXPECT_EQ(render_scene(kept).framebuffer.color, render_scene(plain).framebuffer.color);
}

TEST(SceneCull, CulledTrianglesCostNothingAndSkippingChangesNoByte) {
    const Scene scene = parse(one_object(cull_back, square, "[[0, 1, 2], [0, 3, 2]]"));
    for (const bool skip : {true, false}) {
        const RenderResult result = render(scene, skip);
        EXPECT_EQ(result.counters.fragments.rasterized, 28u) << skip;
        EXPECT_EQ(result.counters.fragments.shaded, 28u) << skip;
        EXPECT_EQ(result.counters.fragments.tiles_rejected, 0u) << skip;
        EXPECT_EQ(result.framebuffer.color, render(scene, !skip).framebuffer.color) << skip;
    }
    // The exact render draws the same fragments: where the pipeline is exact, the same image.
    const PreparedScene prepared = prepare_scene(scene);
    const runtime::ImageF exact = render_exact(prepared);
    EXPECT_EQ(exact.at(3, 8, 0), 1.0);  // below the diagonal: the front half
    EXPECT_EQ(exact.at(8, 3, 0), 0.0);  // above it: culled
}

TEST(SceneCull, OnlyTheDrawnTrianglesDecideTheObjectsDepthAndColour) {
    // The culled half lies nearer and is green: it neither sorts the object nor makes its colour vary.
    const std::string vertices = R"([{"position": [2, 2, 0.5]}, {"position": [10, 2, 0.5]},
        {"position": [10, 10, 0.5]}, {"position": [2, 10, 0.5]}, {"position": [10, 2, 0.1], "color": "#00ff00"},
        {"position": [2, 2, 0.1], "color": "#00ff00"}, {"position": [10, 10, 0.1], "color": "#00ff00"}])";
    const Scene scene = parse(one_object(cull_back, vertices, "[[0, 3, 2], [5, 4, 6]]"));
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_EQ(prepared.objects[0].triangles.size(), 1u);
    EXPECT_EQ(prepared.objects[0].nearest_z, 0.5);
    EXPECT_EQ(prepared.objects[0].constant_color, (Rgba8{255, 0, 0, 255}));
}

// --- fog ----------------------------------------------------------------------------------

// A full-screen clip-space quad at eye distance w = 2 with `material`, in a scene with `fog`.
std::string fogged_quad(const std::string& material, const std::string& fog, const std::string& target = "gles11") {
    return R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"}, "target": ")" + target + R"(",
        "fog": )" + fog + R"(,
        "textures": {"A": {"source": "#ff8040", "size": "1x1"}, "B": {"source": "#c0c0c0", "size": "1x1"},
                     "C": {"source": "#404040", "size": "1x1"}, "D": {"source": "#808080", "size": "1x1"}},
        "objects": [{"name": "wall", "material": ")" + material + R"(", "space": "clip",
          "vertices": [{"position": [-2, -2, 0, 2], "uv": [0, 0]}, {"position": [2, -2, 0, 2], "uv": [1, 0]},
                       {"position": [2, 2, 0, 2], "uv": [1, 1]}, {"position": [-2, 2, 0, 2], "uv": [0, 1]}],
          "triangles": [[0, 1, 2], [0, 2, 3]]}]})";
}

// Each pass of a material fogs towards what its blend needs: the first towards the fog
// colour, a later one that adds towards black.
TEST(SceneFog, EachPassFogsTowardsWhatItsBlendNeeds) {
    const Scene scene = parse(fogged_quad("AB + CD", R"({"mode": "LINEAR", "start": 0, "end": 5, "color": [1, 0.5, 0, 1]})"));
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_EQ(prepared.objects.size(), 1u);
    const std::vector<plan::Pass>& passes = prepared.objects[0].passes;
    ASSERT_EQ(passes.size(), 2u);
    ASSERT_TRUE(passes[0].fog && passes[1].fog);
    EXPECT_EQ(passes[0].fog->color, (plan::Rgba8{255, 128, 0, 255}));
    EXPECT_EQ(passes[1].fog->color, (plan::Rgba8{0, 0, 0, 255}));
    EXPECT_EQ(passes[1].fog->mode, FogMode::Linear);
    EXPECT_EQ(passes[1].fog->end, 5.0);
}

// The eye distance is w: at w = 2, LINEAR fog from 0 to 5 keeps f = 0.6 of the colour.
TEST(SceneFog, TheFogCoordinateIsTheEyeDistanceW) {
    const Scene scene = parse(fogged_quad("A", R"({"mode": "LINEAR", "start": 0, "end": 5, "color": [0, 0, 0, 1]})"));
    const RenderResult result = render(scene);
    // A = (255, 128, 64): 0.6·255 = 153, 0.6·128 = 76.8, 0.6·64 = 38.4; alpha unchanged.
    EXPECT_EQ(runtime::read_rgba8(result.framebuffer).at(3, 4), (plan::Rgba8{153, 77, 38, 255}));
    // With the scene's own fog colour every pass of AB + CD stays within its roundings of the
    // exact render (nothing saturates: A·B + C·D ≤ 1 here).
    const Scene sum = parse(fogged_quad("AB + CD", R"({"mode": "EXP", "density": 0.3, "color": [0.2, 0.4, 0.9, 1]})"));
    const PreparedScene prepared = prepare_scene(sum);
    const runtime::ErrorMetrics metrics = runtime::measure_error(render_scene(prepared).framebuffer, render_exact(prepared));
    EXPECT_LE(metrics.max_lsb, 1.5);
}

// A material whose later pass multiplies by the framebuffer cannot be fogged exactly.
TEST(SceneFog, AMaterialThatMultipliesAcrossPassesIsRefused) {
    const Scene scene = parse(fogged_quad("ABC", R"({"mode": "EXP", "density": 0.5, "color": [0.5, 0.5, 0.5, 1]})"));
    try {
        prepare_scene(scene);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message,
                  "s.json:/objects/0/material: material 'ABC' cannot be fogged exactly on target 'gles11': its pass 2 "
                  "of 2 blends DST_COLOR·s + ZERO·d, a product with the fogged framebuffer; with fog, a material must "
                  "compile into one pass or into passes that add or mix");
    }
    // On a target with three units it is one pass, and fogs.
    EXPECT_NO_THROW(prepare_scene(parse(fogged_quad("ABC", R"({"mode": "EXP", "density": 0.5})", "gles11-ext"))));
}

// A composed object is fogged once, in its composite pass, so a material that multiplies
// across passes fogs exactly there.
TEST(SceneFog, AComposedObjectIsFoggedOnceBeforeItsBlend) {
    std::string text = fogged_quad("ABC", R"({"mode": "EXP", "density": 0.5, "color": [0.5, 0.5, 0.5, 1]})");
    text.replace(text.find(R"("space": "clip",)"), 16, R"("space": "clip", "transparent": true,)");
    const Scene scene = parse(text);
    const PreparedScene prepared = prepare_scene(scene);
    const PreparedObject& wall = prepared.objects[0];
    ASSERT_TRUE(wall.composite.has_value());
    for (const plan::Pass& pass : wall.passes) EXPECT_FALSE(pass.fog.has_value());
    ASSERT_TRUE(wall.composite->fog.has_value());
    EXPECT_EQ(wall.composite->fog->color, (plan::Rgba8{128, 128, 128, 255}));
    const runtime::ErrorMetrics metrics = runtime::measure_error(render(scene).framebuffer, render_exact(prepared));
    // ABC rounds after each product and the fog after the composed colour; the blend once more.
    EXPECT_NEAR(metrics.max_lsb, 0.677, 0.001);
}

} // namespace
} // namespace passplan::scene
