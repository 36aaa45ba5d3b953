// The scene renderer: every example scene gives the same bytes with and without skipping,
// the skips are counted, the glass example comes out as the book says, and a full-screen
// scene equals the full-screen executor running the same plan.

#include "compiler/compile.hpp"
#include "raster/mipmap.hpp"
#include "raster/sampler.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"
#include "runtime/procedural.hpp"
#include "scene/exact_render.hpp"
#include "scene/prepare.hpp"
#include "scene/render.hpp"
#include "scene/scene_json.hpp"
#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace passplan::scene {
namespace {

const std::string examples_dir = source_dir + "/examples/scenes";

RenderResult render(const Scene& scene, bool skip, int threads = 0) {
    const PreparedScene prepared = prepare_scene(scene);
    RenderOptions options;
    options.skip = skip;
    options.threads = threads;
    return render_scene(prepared, options);
}

bool same_fragments(const FragmentCounters& a, const FragmentCounters& b) {
    return a.rasterized == b.rasterized && a.shaded == b.shaded && a.early_z_rejected == b.early_z_rejected &&
           a.written == b.written && a.tiles_rejected == b.tiles_rejected;
}

plan::Rgba8 pixel(const runtime::Framebuffer& framebuffer, int x, int y) {
    return runtime::read_rgba8(framebuffer).at(x, y);
}

class EveryExampleScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryExampleScene, SkippingChangesNoByte) {
    const Scene scene = load_scene_file(examples_dir + "/" + GetParam());
    const RenderResult skipped = render(scene, true);
    const RenderResult full = render(scene, false);
    EXPECT_EQ(skipped.framebuffer.color, full.framebuffer.color);
    // Skipping never shades more, and without it nothing is skipped.
    EXPECT_LE(skipped.counters.fragments.shaded, full.counters.fragments.shaded);
    EXPECT_EQ(full.counters.fragments.early_z_rejected, 0u);
    EXPECT_EQ(full.counters.fragments.tiles_rejected, 0u);
    EXPECT_EQ(full.counters.passes.skipped, 0);
    EXPECT_EQ(full.counters.fragments.shaded, full.counters.fragments.rasterized);
    EXPECT_EQ(skipped.counters.visible_pixels, full.counters.visible_pixels);
}

TEST_P(EveryExampleScene, EveryThreadCountGivesTheSameBytesAndCounts) {
    const Scene scene = load_scene_file(examples_dir + "/" + GetParam());
    for (bool skip : {true, false}) {
        const RenderResult one = render(scene, skip, 1);
        for (int threads : {2, 3, 8}) {
            const RenderResult many = render(scene, skip, threads);
            EXPECT_EQ(many.framebuffer.color, one.framebuffer.color) << threads << " threads";
            EXPECT_EQ(many.framebuffer.depth, one.framebuffer.depth) << threads << " threads";
            EXPECT_EQ(many.framebuffer.stencil, one.framebuffer.stencil) << threads << " threads";
            EXPECT_TRUE(same_fragments(many.counters.fragments, one.counters.fragments)) << threads << " threads";
            EXPECT_EQ(many.counters.visible_pixels, one.counters.visible_pixels);
            ASSERT_EQ(many.counters.objects.size(), one.counters.objects.size());
            for (std::size_t index = 0; index < one.counters.objects.size(); ++index)
                EXPECT_TRUE(same_fragments(many.counters.objects[index].fragments, one.counters.objects[index].fragments))
                    << one.counters.objects[index].name;
        }
    }
}


// The corridor recedes into its fog: within one LSB of the exact render everywhere, the door at
// its far end (two passes: the second adds C·D fogged towards black) all but gone into the fog.
TEST(SceneRender, TheFoggedCorridorIsWithinOneLsbOfItsExactRender) {
    const Scene scene = load_scene_file(examples_dir + "/fogged_corridor.json");
    const PreparedScene prepared = prepare_scene(scene);
    const RenderResult result = render_scene(prepared);
    const runtime::ErrorMetrics metrics = runtime::measure_error(result.framebuffer, render_exact(prepared));
    EXPECT_GT(metrics.max_lsb, 0.0);
    EXPECT_LT(metrics.max_lsb, 1.0);
    EXPECT_EQ(metrics.saturated_pixels, 0u);
    const plan::Rgba8 fog = scene.fog->color_code();
    const plan::Rgba8 centre = pixel(result.framebuffer, 64, 64);
    for (std::size_t channel = 0; channel < 3; ++channel) EXPECT_LE(std::abs(centre[channel] - fog[channel]), 40);
    for (const PreparedObject& object : prepared.objects) {
        ASSERT_FALSE(object.passes.empty());
        for (std::size_t index = 0; index < object.passes.size(); ++index) {
            ASSERT_TRUE(object.passes[index].fog.has_value()) << object.object->name;
            const plan::Rgba8 expected = index == 0 ? fog : plan::Rgba8{0, 0, 0, fog[3]};
            EXPECT_EQ(object.passes[index].fog->color, expected) << object.object->name;
        }
    }
}

TEST(SceneRender, GlassComesOutAsTheBookSays) {
    const Scene scene = load_scene_file(examples_dir + "/glass.json");
    const PreparedScene prepared = prepare_scene(scene);
    const RenderResult result = render_scene(prepared);
    // White behind blue glass behind red glass, both 50 %: (0.75, 0.25, 0.5) exactly, and
    // the 8-bit pipeline within the error the report states.
    const runtime::ImageF exact = render_exact(prepared);
    EXPECT_DOUBLE_EQ(exact.at(30, 30, 0), 0.75);
    EXPECT_DOUBLE_EQ(exact.at(30, 30, 1), 0.25);
    EXPECT_DOUBLE_EQ(exact.at(30, 30, 2), 0.5);
    EXPECT_EQ(pixel(result.framebuffer, 30, 30), (plan::Rgba8{191, 63, 127, 159}));
    const runtime::ErrorMetrics metrics = runtime::measure_error(result.framebuffer, exact);
    EXPECT_LE(std::abs(191 - 0.75 * 255), metrics.max_lsb);
    EXPECT_LE(metrics.max_lsb, 1.0);
    // The two glass quads are drawn after the opaque one, blue (farther) first.
    ASSERT_EQ(result.counters.objects.size(), 3u);
    EXPECT_EQ(result.counters.objects[0].name, prepared.objects[0].object->name);
    EXPECT_FALSE(prepared.objects[0].object->transparent);
    EXPECT_TRUE(prepared.objects[1].object->transparent);
    EXPECT_GT(prepared.objects[1].farthest_z, prepared.objects[2].farthest_z);
}

TEST(SceneRender, OverdrawShadesEachVisiblePixelOnce) {
    const Scene scene = load_scene_file(examples_dir + "/overdraw.json");
    const RenderResult skipped = render(scene, true);
    const RenderResult full = render(scene, false);
    const std::uint64_t pixels = std::uint64_t(scene.width) * std::uint64_t(scene.height);
    EXPECT_EQ(skipped.counters.visible_pixels, pixels);
    // Front to back with tile rejection: only the front layer is even rasterized.
    EXPECT_EQ(skipped.counters.fragments.shaded, pixels);
    EXPECT_EQ(skipped.counters.fragments.rasterized, pixels);
    // Each hidden layer is two triangles, halves of the square along its diagonal, each
    // rejected in every 16×16 tile it touches: n(n + 1)/2 of the n × n tiles.
    const std::uint64_t n = std::uint64_t(scene.width) / 16;
    ASSERT_EQ(scene.width, scene.height);
    EXPECT_EQ(skipped.counters.fragments.tiles_rejected, std::uint64_t(scene.objects.size() - 1) * n * (n + 1));
    EXPECT_EQ(full.counters.fragments.shaded, pixels * scene.objects.size());
}

// A scene of its own: one full-screen `AB + CD` quad.
std::string ab_plus_cd_scene(const std::string& c_source, int stencil_bits, const std::string& d_source = "noise:3") {
    return R"({"passplan_scene": 1, "framebuffer": {"size": "64x32", "stencil_bits": )" + std::to_string(stencil_bits) +
           R"(}, "textures": {"A": {"source": "gradient:x", "size": "64x32"}, "B": {"source": "gradient:y", "size": "64x32"},
           "C": {"source": ")" + c_source + R"(", "size": "64x32"}, "D": {"source": ")" + d_source + R"(", "size": "64x32"}},
           "objects": [{"name": "quad", "material": "AB + CD", "rect": [0, 0, 64, 32]}]})";
}

TEST(SceneRender, AFullScreenQuadEqualsTheFullScreenExecutor) {
    const Scene scene = parse(ab_plus_cd_scene("checker:4", 0));
    const RenderResult rendered = render(scene, true);
    // The same plan, full screen: texel (x, y) of every texture feeds pixel (x, y), which is
    // what nearest sampling of a texture of the framebuffer's size at pixel centres gives.
    const compiler::Compiled compiled = compiler::compile("AB + CD", "<expr>", compiler::builtin_target("gles11"));
    const runtime::Bindings bindings = runtime::build_bindings(
        std::vector<std::string>{"A=gradient:x", "B=gradient:y", "C=checker:4", "D=noise:3"}, {64, 32});
    runtime::Framebuffer framebuffer = runtime::make_framebuffer(64, 32, PixelFormat::Rgba8888);
    runtime::execute(compiled.plan, bindings, framebuffer);
    EXPECT_EQ(rendered.framebuffer.color, framebuffer.color);
    EXPECT_EQ(rendered.counters.clears_elided, (std::vector<std::string>{"color", "depth"}));
}

TEST(SceneRender, APassThatAConstantInputMakesAnIdentityIsDropped) {
    // C and D are constant and C is transparent black: the second pass adds C·D = 0, which leaves every
    // destination unchanged.
    const Scene scene = parse(ab_plus_cd_scene("#00000000", 0, "#ffffff"));
    const RenderResult skipped = render(scene, true);
    const RenderResult full = render(scene, false);
    EXPECT_EQ(skipped.framebuffer.color, full.framebuffer.color);
    EXPECT_EQ(skipped.counters.passes.planned, 2);
    EXPECT_EQ(skipped.counters.passes.skipped, 1);
    EXPECT_EQ(skipped.counters.passes.run, 1);
    EXPECT_EQ(full.counters.passes.run, 2);
    EXPECT_EQ(skipped.counters.fragments.shaded, 64u * 32u);
}

TEST(SceneRender, BuffersNoPassUsesAreNotAllocated) {
    const Scene scene = parse(ab_plus_cd_scene("checker:4", 8));
    EXPECT_EQ(render(scene, true).counters.buffers_allocated, (std::vector<std::string>{"color", "depth"}));
    EXPECT_EQ(render(scene, false).counters.buffers_allocated, (std::vector<std::string>{"color", "depth", "stencil"}));
}

TEST(SceneRender, ConstantInputsFoldAPassIntoItsColour) {
    // Every input constant: the pass runs without units, with the same bytes.
    const Scene scene = parse(R"({"passplan_scene": 1, "framebuffer": {"size": "16x16"},
        "textures": {"A": {"source": "#804020", "size": "4x4"}, "B": {"source": "#ff8000", "size": "4x4", "filter": "linear"}},
        "objects": [{"name": "quad", "material": "AB color", "color": [0.4, 1, 1, 1], "rect": [0, 0, 16, 16]}]})");
    const RenderResult skipped = render(scene, true);
    const RenderResult full = render(scene, false);
    EXPECT_EQ(skipped.framebuffer.color, full.framebuffer.color);
    EXPECT_EQ(skipped.counters.passes.folded, 1);
    // colour 0.4 → 102; red 102·255/255 = 102, ·128/255 = 51.2 → 51; green 128·64/255 → 32.
    EXPECT_EQ(pixel(skipped.framebuffer, 5, 5), (plan::Rgba8{51, 32, 0, 255}));
}

TEST(SceneRender, EarlyDepthRejectsHiddenFragmentsBeforeShading) {
    // A small quad behind a large one, drawn second: its fragments fail the depth test.
    // With a slope-dependent polygon offset tile rejection leaves the triangles alone, so the
    // early depth test sees them.
    const Scene scene = parse(R"({"passplan_scene": 1, "framebuffer": {"size": "32x32"},
        "textures": {"A": {"source": "checker:4", "size": "8x8"}},
        "objects": [{"name": "front", "material": "A", "rect": [0, 0, 32, 32], "z": 0.25},
                    {"name": "back", "material": "A", "rect": [4, 4, 12, 12], "z": 0.75,
                     "depth": {"offset_factor": 1, "offset_units": 0}}]})");
    const RenderResult skipped = render(scene, true);
    const RenderResult full = render(scene, false);
    EXPECT_EQ(skipped.framebuffer.color, full.framebuffer.color);
    ASSERT_EQ(skipped.counters.objects.size(), 2u);
    EXPECT_EQ(skipped.counters.objects[1].name, "back");
    EXPECT_EQ(skipped.counters.objects[1].fragments.rasterized, 64u);
    EXPECT_EQ(skipped.counters.objects[1].fragments.early_z_rejected, 64u);
    EXPECT_EQ(skipped.counters.objects[1].fragments.shaded, 0u);
    EXPECT_EQ(full.counters.objects[1].fragments.shaded, 64u);
}


// One full-screen quad of `material` over 32×32, textures A (varying) and W (white).
std::string constant_unit_scene(const std::string& material, const std::string& rounding) {
    return R"({"passplan_scene": 1, "framebuffer": {"size": "32x32"}, "rounding": ")" + rounding + R"(",
        "textures": {"A": {"source": "noise:5", "size": "32x32"}, "W": {"source": "#ffffffff", "size": "2x2"},
                     "K": {"source": "#80604020", "size": "2x2"}},
        "objects": [{"name": "quad", "material": ")" + material + R"(", "rect": [0, 0, 32, 32]}]})";
}

TEST(SceneRender, AUnitThatReturnsItsPreviousIsDropped) {
    // Modulating by white is the identity under exact rounding (a·255/255 rounds to a).
    const Scene scene = parse(constant_unit_scene("AW", "exact"));
    const RenderResult skipped = render(scene, true);
    const RenderResult full = render(scene, false);
    EXPECT_EQ(skipped.framebuffer.color, full.framebuffer.color);
    EXPECT_EQ(skipped.counters.passes.stages_planned, 2);
    EXPECT_EQ(skipped.counters.passes.stages_run, 1);
    EXPECT_EQ(full.counters.passes.stages_run, 2);
}

TEST(SceneRender, AUnitThatChangesItsPreviousIsKept) {
    // Modulating by a constant other than white changes bytes under every model: the
    // unit stays, and the result is the same either way.
    for (const char* rounding : {"exact", "truncate", "llvmpipe", "swrast"}) {
        const Scene scene = parse(constant_unit_scene("AK", rounding));
        const RenderResult skipped = render(scene, true);
        EXPECT_EQ(skipped.framebuffer.color, render(scene, false).framebuffer.color) << rounding;
        EXPECT_EQ(skipped.counters.passes.stages_run, 2) << rounding;
    }
}

TEST(SceneRender, LeadingConstantUnitsBecomeThePassColour) {
    for (const char* rounding : {"exact", "truncate", "llvmpipe", "swrast"}) {
        const Scene scene = parse(constant_unit_scene("KA", rounding));
        const RenderResult skipped = render(scene, true);
        const RenderResult full = render(scene, false);
        EXPECT_EQ(skipped.framebuffer.color, full.framebuffer.color) << rounding;
        EXPECT_EQ(skipped.counters.passes.stages_planned, 2) << rounding;
        EXPECT_EQ(skipped.counters.passes.stages_run, 1) << rounding;
    }
}

// A 16×16 pixel-space square over the whole framebuffer with (s, t) from 0 to 1, sampling an
// N×N noise texture with generated levels: N/16 texels a pixel along each axis, λ = log2(N/16).
std::string ratio_scene(int texels, const std::string& min_filter) {
    const std::string size = std::to_string(texels) + "x" + std::to_string(texels);
    return R"({"passplan_scene": 1, "framebuffer": {"size": "16x16"},
        "textures": {"A": {"source": "noise:11", "size": ")" + size + R"(", "generate_mipmaps": true,
                           "min_filter": ")" + min_filter + R"("}},
        "objects": [{"material": "A", "rect": [0, 0, 16, 16]}]})";
}

TEST(SceneRender, MipmapLevelsAreChosenByTheTexelToPixelRatio) {
    // At λ = log2(ratio), an integer, every pixel centre lies on a texel centre of the level
    // the mipmap filters pick: they all read that level's texel, NEAREST reads level 0 at
    // the centre's texel and LINEAR averages level 0's 2×2 texels round it. λ ≤ 0 magnifies
    // (NEAREST, the default magnification filter, on level 0).
    const char* filters[] = {"nearest", "linear", "nearest_mipmap_nearest", "linear_mipmap_nearest",
                             "nearest_mipmap_linear", "linear_mipmap_linear"};
    for (int texels : {8, 16, 32, 64}) {
        const std::vector<runtime::Texture> levels = raster::generate_mipmaps(runtime::noise_texture(11, texels, texels));
        const int ratio_times_2 = texels / 8; // 1, 2, 4, 8
        for (const std::string filter : filters) {
            const Scene scene = parse(ratio_scene(texels, filter));
            const PreparedScene prepared = prepare_scene(scene);
            const RenderResult result = render_scene(prepared);
            const runtime::Texture image = runtime::read_rgba8(result.framebuffer);
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 16; ++x) {
                    plan::Rgba8 expected{};
                    if (ratio_times_2 <= 2) {
                        expected = levels[0].at(x * ratio_times_2 / 2, y * ratio_times_2 / 2); // magnified
                    } else if (filter == "nearest") {
                        const int ratio = ratio_times_2 / 2;
                        expected = levels[0].at(ratio * x + ratio / 2, ratio * y + ratio / 2);
                    } else if (filter == "linear") {
                        const int ratio = ratio_times_2 / 2, x0 = ratio * x + ratio / 2 - 1, y0 = ratio * y + ratio / 2 - 1;
                        for (std::size_t c = 0; c < 4; ++c)
                            expected[c] = std::uint8_t((levels[0].at(x0, y0)[c] + levels[0].at(x0 + 1, y0)[c] +
                                                        levels[0].at(x0, y0 + 1)[c] + levels[0].at(x0 + 1, y0 + 1)[c] + 2) >> 2);
                    } else {
                        expected = levels[std::size_t(std::log2(ratio_times_2 / 2))].at(x, y);
                    }
                    ASSERT_EQ(image.at(x, y), expected) << texels << " texels, " << filter << " at " << x << ", " << y;
                }
            // On texel centres the exact render agrees: no error at all but LINEAR's rounding.
            const double error = runtime::measure_error(result.framebuffer, render_exact(prepared)).max_lsb;
            if (filter == "linear" && ratio_times_2 > 2) EXPECT_LE(error, 0.5) << texels;
            else EXPECT_EQ(error, 0.0) << texels << " " << filter;
        }
    }
}

TEST(SceneRender, ATextureIsConstantOnlyWhenEveryLevelItReadsIs) {
    // Level 0 is white and level 1 black: minified 2:1 the mipmap filter reads black, NEAREST
    // reads white; skipping folds only the latter and changes no byte.
    for (const char* filter : {"nearest", "nearest_mipmap_nearest"}) {
        const Scene scene = parse(R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"},
            "textures": {"A": {"levels": ["#ffffff", "#000000", "#000000", "#000000", "#000000"], "size": "16x16",
                               "min_filter": ")" + std::string(filter) + R"("}},
            "objects": [{"material": "A", "rect": [0, 0, 8, 8]}]})");
        const RenderResult skipped = render(scene, true);
        EXPECT_EQ(skipped.framebuffer.color, render(scene, false).framebuffer.color) << filter;
        const plan::Rgba8 expected = std::string(filter) == "nearest" ? plan::Rgba8{255, 255, 255, 255} : plan::Rgba8{0, 0, 0, 255};
        EXPECT_EQ(pixel(skipped.framebuffer, 3, 5), expected) << filter;
        EXPECT_EQ(skipped.counters.passes.folded, std::string(filter) == "nearest" ? 1 : 0) << filter;
    }
}

TEST(SceneRender, TheMipmappedFloorIsWithinTheSamplersBound) {
    const Scene scene = load_scene_file(examples_dir + "/mipmapped_floor.json");
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_TRUE(prepared.objects[0].needs_derivatives);
    const RenderResult result = render_scene(prepared);
    const runtime::ErrorMetrics metrics = runtime::measure_error(result.framebuffer, render_exact(prepared));
    // The material is the texel (REPLACE): the image's error is the sampler's alone.
    const double bound = raster::sampling_error_bound(scene.textures[0].sampler);
    EXPECT_EQ(bound, 1 + 765.0 / 512);
    EXPECT_GT(metrics.max_lsb, 0.5);
    EXPECT_LE(metrics.max_lsb, bound);
    // Towards the horizon the squares shrink to the average grey, (0 + 255 + 255 + 0 + 2)/4 = 128,
    // from level 4 on; near the viewer the checker shows in black and white.
    EXPECT_EQ(pixel(result.framebuffer, 64, 69), (plan::Rgba8{128, 128, 128, 255}));
    const runtime::Texture image = runtime::read_rgba8(result.framebuffer);
    int black = 0, white = 0;
    for (int x = 0; x < 128; ++x) {
        black += image.at(x, 124)[0] < 8;
        white += image.at(x, 124)[0] > 247;
    }
    EXPECT_GT(black, 20);
    EXPECT_GT(white, 20);
}

// The scene with culling off and every back face taken out of the file by hand: each
// triangle's §3.5.1 area a = ½ Σ (x_i y_{i+1} − x_{i+1} y_i) in GL's window coordinates (y
// up), in doubles, kept when a > 0. For clip-space objects that need no clipping.
Scene without_back_faces(Scene scene) {
    for (SceneObject& object : scene.objects) {
        EXPECT_EQ(object.space, CoordinateSpace::Clip);
        std::vector<std::array<int, 3>> front;
        for (const auto& triangle : object.triangles) {
            double area = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const auto& p = object.vertices[std::size_t(triangle[k])].position;
                const auto& q = object.vertices[std::size_t(triangle[(k + 1) % 3])].position;
                const double px = (p[0] / p[3] + 1) * scene.width / 2, py = (p[1] / p[3] + 1) * scene.height / 2;
                const double qx = (q[0] / q[3] + 1) * scene.width / 2, qy = (q[1] / q[3] + 1) * scene.height / 2;
                area += (px * qy - qx * py) / 2;
            }
            if (area > 0) front.push_back(triangle);
        }
        object.triangles = front;
        object.cull = raster::CullState{};
    }
    return scene;
}

TEST(SceneRender, TheCulledMeshIsItsFrontFacesAloneWithLessWork) {
    const Scene scene = load_scene_file(examples_dir + "/culled_mesh.json");
    const Scene front_faces = without_back_faces(scene);
    ASSERT_EQ(front_faces.objects[0].triangles.size(), 6u); // three faces of the cube
    Scene unculled = scene;
    unculled.objects[0].cull = raster::CullState{};
    for (const bool skip : {true, false}) {
        const RenderResult culled = render(scene, skip);
        const RenderResult reference = render(front_faces, skip);
        EXPECT_EQ(culled.framebuffer.color, reference.framebuffer.color) << skip;
        EXPECT_EQ(culled.framebuffer.depth, reference.framebuffer.depth) << skip;
        EXPECT_TRUE(same_fragments(culled.counters.fragments, reference.counters.fragments)) << skip;
        EXPECT_EQ(culled.counters.triangles.drawn, 6u);
        EXPECT_EQ(culled.counters.triangles.culled, 6u);
        // Without culling the depth test hides the back faces: the same image, for more work
        // (the file lists a back face first, so even early depth shades some of it).
        const RenderResult full = render(unculled, skip);
        EXPECT_EQ(full.framebuffer.color, culled.framebuffer.color) << skip;
        EXPECT_EQ(full.counters.triangles.drawn, 12u);
        EXPECT_EQ(full.counters.triangles.culled, 0u);
        EXPECT_LT(culled.counters.fragments.rasterized, full.counters.fragments.rasterized) << skip;
        EXPECT_LT(culled.counters.fragments.shaded, full.counters.fragments.shaded) << skip;
        EXPECT_EQ(culled.counters.visible_pixels, full.counters.visible_pixels) << skip;
    }
    // Every pixel is one flat face colour: the 8-bit image is the exact render's.
    const PreparedScene prepared = prepare_scene(scene);
    const RenderResult culled = render_scene(prepared);
    EXPECT_EQ(runtime::measure_error(culled.framebuffer, render_exact(prepared)).max_lsb, 0.0);
    // The front faces tile the silhouette: each visible pixel is shaded once. Without culling
    // twice as many are rasterized; early depth rejects the back faces drawn after the front.
    EXPECT_EQ(culled.counters.fragments.shaded, culled.counters.visible_pixels);
    EXPECT_EQ(culled.counters.visible_pixels, 3850u);
    const RenderResult full = render(unculled, true);
    EXPECT_EQ(full.counters.fragments.rasterized, 2 * 3850u);
    EXPECT_EQ(full.counters.fragments.shaded, 6396u);
    EXPECT_EQ(render(unculled, false).counters.fragments.shaded, 2 * 3850u);
}

// --- composed objects and temporaries ------------------------------------------------------

// round(a·b/255) of two 8-bit codes: a product never ties.
int times(int a, int b) { return (2 * a * b + 255) / 510; }

// The pane (A·B + C·D at alpha 0.5, two passes) over the floor ((AB + CD)(AB + CD), a copy to
// a temporary between its passes), worked out per pixel in integers as the exact model rounds:
// the pane's passes compose A·B + C·D in the scratch buffer, which the composite pass blends
// over the floor once; the floor's last pass multiplies the temporary by the framebuffer.
TEST(SceneCompose, TheMultipassGlassBlendsItsComposedColourOnce) {
    const Scene scene = load_scene_file(examples_dir + "/multipass_glass.json");
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_EQ(prepared.objects.size(), 2u);
    const PreparedObject& floor = prepared.objects[0];
    const PreparedObject& pane = prepared.objects[1];
    ASSERT_EQ(pane.object->name, "pane");
    EXPECT_FALSE(floor.composite.has_value());
    ASSERT_EQ(floor.copies.size(), 1u);
    EXPECT_EQ(floor.copies[0].before_pass, 2u);
    ASSERT_TRUE(pane.composite.has_value());
    EXPECT_EQ(pane.groups, (std::vector<std::size_t>{0})); // the rect's two halves share no pixel
    EXPECT_EQ(pane.passes.size(), 2u);
    EXPECT_FALSE(pane.passes[0].blend.enabled);            // the plan's own blend: ONE, ONE later
    EXPECT_EQ(pane.composite->blend, pane.object->blend);  // SRC_ALPHA, ONE_MINUS_SRC_ALPHA once

    auto texel = [&](const std::string& name, int x, int y) { return prepared.textures.at(name)[0].at(x, y); };
    for (const bool skip : {true, false}) {
        const RenderResult result = render(scene, skip);
        const runtime::Texture image = runtime::read_rgba8(result.framebuffer);
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                plan::Rgba8 floor_colour{}, expected{};
                for (std::size_t c = 0; c < 4; ++c) {
                    const int sum = std::min(times(texel("tiles", x, y)[c], texel("light", 0, 0)[c]) +
                                                 times(texel("dust", x, y)[c], texel("shade", 0, 0)[c]),
                                             255);
                    floor_colour[c] = std::uint8_t(times(sum, sum));
                }
                expected = floor_colour;
                if (x >= 8 && x < 56 && y >= 8 && y < 56) {
                    const int u = x - 8, v = y - 8;
                    for (std::size_t c = 0; c < 4; ++c) {
                        const int pane_colour =
                            c == 3 ? 128
                                   : std::min(times(texel("A", u, v)[c], texel("B", u, v)[c]) +
                                                  times(texel("C", u, v)[c], texel("D", 0, 0)[c]),
                                              255);
                        // Over: (s·128 + d·127)/255, rounded once.
                        expected[c] = std::uint8_t((2 * (pane_colour * 128 + floor_colour[c] * 127) + 255) / 510);
                    }
                }
                ASSERT_EQ(image.at(x, y), expected) << x << ", " << y << (skip ? "" : " without skipping");
            }
        // The floor's copy, the pane's scratch buffer, and the read-back.
        EXPECT_EQ(result.counters.passes.copies, 2);
        EXPECT_EQ(result.counters.passes.composites, 1);
        EXPECT_EQ(result.counters.objects[1].passes.run, 2);
        EXPECT_EQ(result.counters.buffers_allocated,
                  (std::vector<std::string>{"color", "depth", "scratch", "temporary t0"}));
        EXPECT_EQ(result.counters.visible_pixels, 64u * 64u);
    }
    // Within 1.47 LSB of the exact render: the floor squares a sum rounded once.
    const runtime::ErrorMetrics metrics = runtime::measure_error(render_scene(prepared).framebuffer, render_exact(prepared));
    EXPECT_NEAR(metrics.max_lsb, 1.463, 0.001);
}

// One object of two overlapping squares, (1, 1)–(5, 5) and (3, 3)–(7, 7), transparent with a
// two-pass material: the second square blends over the first where they overlap, as two
// objects drawn in turn would.
std::string overlapping_squares(const std::string& material, const std::string& state) {
    const std::string square_vertices = R"({"position": [1, 1, 0.5], "uv": [0, 0]}, {"position": [5, 1, 0.5], "uv": [1, 0]},
        {"position": [5, 5, 0.5], "uv": [1, 1]}, {"position": [1, 5, 0.5], "uv": [0, 1]},
        {"position": [3, 3, 0.5], "uv": [0, 0]}, {"position": [7, 3, 0.5], "uv": [1, 0]},
        {"position": [7, 7, 0.5], "uv": [1, 1]}, {"position": [3, 7, 0.5], "uv": [0, 1]})";
    return R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"}, "clear": {"color": "#102030ff"},
        "textures": {"A": {"source": "#804020", "size": "1x1"}, "B": {"source": "#ff8040", "size": "1x1"},
                     "C": {"source": "#404040", "size": "1x1"}, "D": {"source": "#ffffff80", "size": "1x1"}},
        "objects": [{"name": "squares", "material": ")" + material + R"(", )" + state + R"(
                     "vertices": [)" + square_vertices + R"(],
                     "triangles": [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]}]})";
}

TEST(SceneCompose, TrianglesThatOverlapAreComposedInGroupsInTheirOrder) {
    const Scene scene = parse(overlapping_squares("out.rgb = AB + CD; out.a = D.a;", R"("transparent": true,)"));
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_TRUE(prepared.objects[0].composite.has_value());
    EXPECT_EQ(prepared.objects[0].groups, (std::vector<std::size_t>{0, 2}));
    for (const bool skip : {true, false}) {
        const RenderResult result = render(scene, skip);
        EXPECT_EQ(result.counters.passes.composites, 2);
        EXPECT_EQ(result.counters.passes.copies, 2);
        // A·B + C·D = (192, 96, 72) at alpha 128/255 over (16, 32, 48): blended once, and twice
        // where the squares overlap.
        auto over = [](int s, int d) { return (2 * (s * 128 + d * 127) + 255) / 510; };
        const plan::Rgba8 once{std::uint8_t(over(192, 16)), std::uint8_t(over(96, 32)), std::uint8_t(over(72, 48)),
                               std::uint8_t(over(128, 255))};
        const plan::Rgba8 twice{std::uint8_t(over(192, once[0])), std::uint8_t(over(96, once[1])),
                                std::uint8_t(over(72, once[2])), std::uint8_t(over(128, once[3]))};
        EXPECT_EQ(once, (plan::Rgba8{104, 64, 60, 191}));
        EXPECT_EQ(twice, (plan::Rgba8{148, 80, 66, 159}));
        EXPECT_EQ(pixel(result.framebuffer, 2, 2), once);
        EXPECT_EQ(pixel(result.framebuffer, 4, 4), twice);
        EXPECT_EQ(pixel(result.framebuffer, 6, 6), once);
        EXPECT_EQ(pixel(result.framebuffer, 6, 1), (plan::Rgba8{16, 32, 48, 255}));
    }
    const runtime::ErrorMetrics metrics = runtime::measure_error(render_scene(prepared).framebuffer, render_exact(prepared));
    EXPECT_LE(metrics.max_lsb, 1.0);
}

TEST(SceneCompose, AnAlphaTestedObjectTestsTheComposedAlpha) {
    // Alpha A.a + C.a·D.a from two passes: the first alone (0.25) fails GREATER 0.5, the sum passes.
    const Scene scene = parse(R"({"passplan_scene": 1, "framebuffer": {"size": "4x4"}, "clear": {"color": "#000000ff"},
        "textures": {"A": {"source": "#80402040", "size": "1x1"}, "C": {"source": "#40404080", "size": "1x1"},
                     "D": {"source": "#ffffffff", "size": "1x1"}, "E": {"source": "#ffffff00", "size": "1x1"}},
        "objects": [{"name": "cut-out", "material": "A + CD", "rect": [0, 0, 4, 2],
                     "alpha_test": {"function": "GREATER", "reference": 128}},
                    {"name": "cut-away", "material": "A + CE", "rect": [0, 2, 4, 4],
                     "alpha_test": {"function": "GREATER", "reference": 128}}]})");
    const PreparedScene prepared = prepare_scene(scene);
    for (const PreparedObject& object : prepared.objects) {
        ASSERT_EQ(object.passes.size(), 2u) << object.object->name;
        ASSERT_TRUE(object.composite.has_value());
        EXPECT_FALSE(object.passes[0].alpha_test.enabled);
        EXPECT_TRUE(object.composite->alpha_test.enabled);
    }
    const RenderResult result = render(scene, true);
    EXPECT_EQ(pixel(result.framebuffer, 1, 0), (plan::Rgba8{192, 128, 96, 192})); // 64 + 128 > 128: drawn
    EXPECT_EQ(pixel(result.framebuffer, 1, 3), (plan::Rgba8{0, 0, 0, 255}));      // 64 + 0: refused
    EXPECT_EQ(result.framebuffer.color, render(scene, false).framebuffer.color);
}

TEST(SceneCompose, AnObjectWithoutTheDepthTestIsComposedToo) {
    // Depth EQUAL cannot find fragments whose depth was never written: an object without the
    // depth test is composed, and shows A·B + C·D over the nearer wall drawn before it.
    const Scene scene = parse(R"({"passplan_scene": 1, "framebuffer": {"size": "4x4"},
        "textures": {"A": {"source": "#804020", "size": "1x1"}, "B": {"source": "#ff8040", "size": "1x1"},
                     "C": {"source": "#404040", "size": "1x1"}, "D": {"source": "#ffffff", "size": "1x1"},
                     "W": {"source": "#204060", "size": "1x1"}},
        "objects": [{"name": "wall", "material": "W", "rect": [0, 0, 4, 4], "z": 0.75},
                    {"name": "sticker", "material": "AB + CD", "rect": [0, 0, 2, 4], "z": 0.875,
                     "depth": {"enabled": false}}]})");
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_EQ(prepared.objects[1].object->name, "sticker");
    EXPECT_TRUE(prepared.objects[1].composite.has_value());
    const RenderResult result = render(scene, true);
    EXPECT_EQ(pixel(result.framebuffer, 1, 1), (plan::Rgba8{192, 96, 72, 255}));
    EXPECT_EQ(pixel(result.framebuffer, 3, 1), (plan::Rgba8{32, 64, 96, 255}));
    EXPECT_EQ(result.framebuffer.color, render(scene, false).framebuffer.color);
}

TEST(SceneCompose, AComposedObjectInAFormatWithoutAlphaMustNotReadTheSourceAlpha) {
    const std::string scene_text = R"({"passplan_scene": 1, "framebuffer": {"size": "4x4", "format": "rgb888"},
        "textures": {"A": {"source": "#804020", "size": "1x1"}, "B": {"source": "#ff8040", "size": "1x1"},
                     "C": {"source": "#404040", "size": "1x1"}, "D": {"source": "#ffffff", "size": "1x1"}},
        "objects": [{"name": "pane", "material": "AB + CD", "rect": [0, 0, 4, 4], "transparent": true, "blend": BLEND}]})";
    auto with_blend = [&](const std::string& blend) {
        std::string text = scene_text;
        return text.replace(text.find("BLEND"), 5, blend);
    };
    try {
        prepare_scene(parse(with_blend("{}")));
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message,
                  "s.json:/objects/0/material: material 'AB + CD' needs 2 passes on target 'gles11', so the transparent "
                  "object is composed in a scratch buffer of the framebuffer's format, and rgb888 keeps no alpha for its "
                  "blend to read");
    }
    // An additive blend reads no alpha: (192, 96, 72) added to black.
    const Scene additive = parse(with_blend(R"({"source": "ONE", "destination": "ONE"})"));
    EXPECT_EQ(pixel(render(additive, true).framebuffer, 2, 2), (plan::Rgba8{192, 96, 72, 255}));
}

// --- later passes under a stencil test -------------------------------------------------------

// An 8×8 wall at depth 0.5, a stencil mask over (2, 2)–(6, 6) that draws nothing the wall does
// not cover again, and a two-pass decal `AB + CD` coplanar with the wall (LEQUAL) with the
// stencil test `decal_stencil`.
std::string masked_decal_scene(const std::string& decal_stencil, const std::string& c_source = "#404040") {
    return R"({"passplan_scene": 1, "framebuffer": {"size": "8x8", "stencil_bits": 8},
        "textures": {"A": {"source": "#804020", "size": "2x2"}, "B": {"source": "#ff8040", "size": "2x2"},
                     "C": {"source": ")" + c_source + R"(", "size": "2x2"}, "D": {"source": "#ffffff", "size": "2x2"},
                     "W": {"source": "#204060", "size": "2x2"}},
        "objects": [{"name": "wall", "material": "W", "rect": [0, 0, 8, 8], "z": 0.5},
                    {"name": "mask", "material": "color", "color": "#000000", "rect": [2, 2, 6, 6], "z": 0.25,
                     "depth": {"write": false}, "stencil": {"function": "ALWAYS", "reference": 1, "depth_pass": "REPLACE"}},
                    {"name": "decal", "material": "AB + CD", "rect": [0, 0, 8, 8], "z": 0.5,
                     "depth": {"function": "LEQUAL"}, "stencil": )" + decal_stencil + "}]}";
}

TEST(SceneStencil, LaterPassesShadeOnlyThePixelsTheFirstPassDrew) {
    // The decal tests EQUAL 1 and increments where it draws: its second pass must test EQUAL 2.
    const Scene scene = parse(masked_decal_scene(R"({"function": "EQUAL", "reference": 1, "depth_pass": "INCR"})"));
    const PreparedScene prepared = prepare_scene(scene);
    ASSERT_EQ(prepared.objects.size(), 3u);
    const PreparedObject& decal = prepared.objects[2];
    ASSERT_EQ(decal.object->name, "decal");
    ASSERT_EQ(decal.passes.size(), 2u);
    EXPECT_EQ(decal.passes[1].stencil.function, CompareFunction::Equal);
    EXPECT_EQ(decal.passes[1].stencil.reference, 2u);
    EXPECT_EQ(decal.passes[1].stencil.value_mask, 0xFFu);
    EXPECT_EQ(decal.passes[1].stencil.depth_pass, StencilOp::Keep);
    EXPECT_EQ(decal.passes[1].depth.function, CompareFunction::Equal);
    for (const bool skip : {true, false}) {
        const RenderResult result = render(scene, skip);
        const runtime::Texture image = runtime::read_rgba8(result.framebuffer);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const bool masked = x >= 2 && x < 6 && y >= 2 && y < 6;
                // A·B = (128, 32, 8) (64·128/255 = 32.1, 32·64/255 = 8.03), C·D = (64, 64, 64).
                // Outside the mask the wall, which the decal's second pass passes depth EQUAL
                // against: without the stencil test it would add C·D there, (96, 128, 160).
                const plan::Rgba8 expected = masked ? plan::Rgba8{192, 96, 72, 255} : plan::Rgba8{32, 64, 96, 255};
                EXPECT_EQ(image.at(x, y), expected) << x << ", " << y << (skip ? "" : " without skipping");
                const std::size_t pixel = std::size_t(y) * 8 + std::size_t(x);
                EXPECT_EQ(result.framebuffer.stencil[pixel], masked ? 2 : 0) << x << ", " << y;
            }
    }
}

TEST(SceneStencil, ALaterPassKeepsAMaskTestThatChangesNothing) {
    const Scene scene = parse(masked_decal_scene(R"({"function": "EQUAL", "reference": 1})"));
    const PreparedScene prepared = prepare_scene(scene);
    const plan::Pass& later = prepared.objects[2].passes[1];
    EXPECT_TRUE(later.stencil.enabled);
    EXPECT_EQ(later.stencil.function, CompareFunction::Equal);
    EXPECT_EQ(later.stencil.reference, 1u);
    EXPECT_EQ(pixel(render_scene(prepared).framebuffer, 3, 3), (plan::Rgba8{192, 96, 72, 255}));
    EXPECT_EQ(pixel(render_scene(prepared).framebuffer, 7, 0), (plan::Rgba8{32, 64, 96, 255}));
}

TEST(SceneStencil, ALaterPassThatOnlyTestsStencilMayBeAnIdentity) {
    // C·D = 0 adds nothing: the second pass is dropped, its stencil test notwithstanding.
    const Scene scene =
        parse(masked_decal_scene(R"({"function": "EQUAL", "reference": 1, "depth_pass": "INCR"})", "#00000000"));
    const RenderResult skipped = render(scene, true);
    EXPECT_EQ(skipped.counters.objects[2].passes.skipped, 1);
    EXPECT_EQ(skipped.framebuffer.color, render(scene, false).framebuffer.color);
    EXPECT_EQ(pixel(skipped.framebuffer, 3, 3), (plan::Rgba8{128, 32, 8, 255}));
}

TEST(SceneStencil, FirstPassOpsThatHideWhatTheyDrewAreRefused) {
    // ZERO where it drew: the drawn pixels hold 0, as the ones the mask never reached do.
    try {
        prepare_scene(parse(masked_decal_scene(R"({"function": "EQUAL", "reference": 1, "depth_pass": "ZERO"})")));
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message,
                  "s.json:/objects/2/stencil: material 'AB + CD' needs 2 passes on target 'gles11', and no stencil test of "
                  "its later passes finds the pixels its first pass drew: its stencil ops (fail KEEP, depth_fail KEEP, "
                  "depth_pass ZERO) leave the value 0 both where it drew and where its stencil test failed; give it ops "
                  "that keep the values it tests, or that write a value the pixels it refuses cannot hold");
    }
}

std::vector<std::string> example_files() {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(examples_dir))
        if (entry.path().extension() == ".json") names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

INSTANTIATE_TEST_SUITE_P(Examples, EveryExampleScene, ::testing::ValuesIn(example_files()),
                         [](const auto& info) { return std::filesystem::path(info.param).stem().string(); });

} // namespace
} // namespace passplan::scene
