#include "scene/scene_json.hpp"

#include "support/diagnostic.hpp"
#include "tests/common/run_command.hpp"
#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace passplan::scene {
namespace {

TEST(SceneJson, TheMinimalSceneHasEveryDefault) {
    const Scene scene = parse(minimal);
    EXPECT_EQ(scene.version, 1);
    EXPECT_EQ(scene.path, "s.json");
    EXPECT_EQ(scene.width, 32);
    EXPECT_EQ(scene.height, 16);
    EXPECT_EQ(scene.format, PixelFormat::Rgba8888);
    EXPECT_EQ(scene.target, "gles11");
    EXPECT_FALSE(scene.rounding);
    EXPECT_FALSE(scene.dither);
    EXPECT_EQ(scene.depth_bits, 24);
    EXPECT_EQ(scene.stencil_bits, 0);
    EXPECT_EQ(scene.clear.color, (Rgba8{0, 0, 0, 255}));
    EXPECT_EQ(scene.clear.depth, 1.0);
    EXPECT_EQ(scene.clear.stencil, 0u);

    ASSERT_EQ(scene.textures.size(), 1u);
    const SceneTexture& texture = scene.textures[0];
    EXPECT_EQ(texture.name, "A");
    EXPECT_EQ(texture.source, runtime::TextureSource(runtime::ProceduralTexture(runtime::Checker{4})));
    EXPECT_EQ(texture.size, (runtime::ImageSize{8, 8}));
    EXPECT_EQ(texture.base_format, TextureFormat::Rgba);
    EXPECT_FALSE(texture.base_format_from_file);
    EXPECT_EQ(texture.sampler, raster::SamplerState{});
    EXPECT_EQ(texture.coordinate_set, 0);
    EXPECT_EQ(texture.json_pointer, "/textures/A");

    ASSERT_EQ(scene.objects.size(), 1u);
    const SceneObject& object = scene.objects[0];
    EXPECT_EQ(object.name, "object 0");
    EXPECT_EQ(object.material, "A");
    EXPECT_EQ(object.material_where, "s.json:/objects/0/material");
    EXPECT_TRUE(object.texture_names.empty());
    EXPECT_EQ(object.material_textures, (std::map<std::string, std::string>{{"A", "A"}}));
    EXPECT_EQ(object.space, CoordinateSpace::Pixels);
    EXPECT_FALSE(object.transparent);
    EXPECT_EQ(object.blend, plan::BlendState{});
    plan::DepthState depth;
    depth.enabled = true;
    EXPECT_EQ(object.depth, depth);
    EXPECT_EQ(object.stencil, plan::StencilState{});
    EXPECT_EQ(object.alpha_test, plan::AlphaTest{});
    EXPECT_EQ(object.cull, (raster::CullState{raster::CullMode::None, raster::FrontFace::Ccw}));
    EXPECT_EQ(object.json_pointer, "/objects/0");
}

TEST(SceneJson, CullAndFrontFaceTakeEveryName) {
    for (const auto& [mode, mode_name] : raster::cull_mode_names()) {
        for (const auto& [face, face_name] : raster::front_face_names()) {
            const Scene scene = parse(with_object(R"({"material": "A", "rect": [0, 0, 32, 16], "cull": ")" +
                                                  std::string(mode_name) + R"(", "front_face": ")" +
                                                  std::string(face_name) + R"("})"));
            EXPECT_EQ(scene.objects[0].cull, (raster::CullState{mode, face})) << mode_name << " " << face_name;
        }
    }
    // Either alone; the other keeps GL's default.
    EXPECT_EQ(parse(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "cull": "back"})")).objects[0].cull,
              (raster::CullState{raster::CullMode::Back, raster::FrontFace::Ccw}));
    EXPECT_EQ(parse(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "front_face": "cw"})")).objects[0].cull,
              (raster::CullState{raster::CullMode::None, raster::FrontFace::Cw}));
}

TEST(SceneJson, ARectIsTwoTrianglesWithTexcoordsFromTheTopLeft) {
    const Scene scene = parse(with_object(
        R"({"material": "A", "rect": [2, 4, 10, 12], "z": 0.25, "color": "#ff000080", "uv_rects": [[0, 0, 1, 1], [0.5, 1, 2, 3]]})"));
    const SceneObject& object = scene.objects[0];
    ASSERT_EQ(object.vertices.size(), 4u);
    const std::array<std::array<double, 4>, 4> positions{{{2, 4, 0.25, 1}, {10, 4, 0.25, 1}, {10, 12, 0.25, 1}, {2, 12, 0.25, 1}}};
    const std::array<std::array<double, 2>, 4> set0{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    const std::array<std::array<double, 2>, 4> set1{{{0.5, 1}, {2, 1}, {2, 3}, {0.5, 3}}};
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(object.vertices[i].position, positions[i]) << i;
        EXPECT_EQ(object.vertices[i].color, (std::array<double, 4>{1, 0, 0, 128 / 255.0})) << i;
        EXPECT_EQ(object.vertices[i].texcoords, (std::vector{set0[i], set1[i]})) << i;
    }
    EXPECT_EQ(object.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(SceneJson, AClipSpaceRectHasItsTopAtY1) {
    const Scene scene = parse(with_object(R"({"material": "A", "space": "clip", "rect": [-1, -0.5, 1, 0.5], "z": -2})"));
    const SceneObject& object = scene.objects[0];
    EXPECT_EQ(object.space, CoordinateSpace::Clip);
    EXPECT_EQ(object.vertices[0].position, (std::array<double, 4>{-1, 0.5, -2, 1}));
    EXPECT_EQ(object.vertices[0].texcoords[0], (std::array<double, 2>{0, 0}));
    EXPECT_EQ(object.vertices[2].position, (std::array<double, 4>{1, -0.5, -2, 1}));
    EXPECT_EQ(object.vertices[2].texcoords[0], (std::array<double, 2>{1, 1}));
}

TEST(SceneJson, VerticesTakeTwoToFourCoordinatesAndEitherUvForm) {
    const Scene scene = parse(with_object(R"({"material": "color", "color": [0.5, 0.25, 0], "vertices": [
        {"position": [1, 2]},
        {"position": [3, 4, 0.5], "uv": [0.25, 0.75], "color": [0, 0, 1, 0.5]},
        {"position": [5, 6, 1, 2], "uv": [[1, 2], [3, 4]]}],
      "triangles": [[0, 1, 2], [2, 1, 0]]})"));
    const SceneObject& object = scene.objects[0];
    ASSERT_EQ(object.vertices.size(), 3u);
    EXPECT_EQ(object.vertices[0].position, (std::array<double, 4>{1, 2, 0, 1}));
    EXPECT_EQ(object.vertices[0].color, (std::array<double, 4>{0.5, 0.25, 0, 1}));
    EXPECT_TRUE(object.vertices[0].texcoords.empty());
    EXPECT_EQ(object.vertices[1].position, (std::array<double, 4>{3, 4, 0.5, 1}));
    EXPECT_EQ(object.vertices[1].color, (std::array<double, 4>{0, 0, 1, 0.5}));
    EXPECT_EQ(object.vertices[1].texcoords, (std::vector<std::array<double, 2>>{{0.25, 0.75}}));
    EXPECT_EQ(object.vertices[2].position, (std::array<double, 4>{5, 6, 1, 2}));
    EXPECT_EQ(object.vertices[2].texcoords, (std::vector<std::array<double, 2>>{{1, 2}, {3, 4}}));
    EXPECT_EQ(object.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 1, 0}}));
}

TEST(SceneJson, TransparentObjectsBlendOverAndDoNotWriteDepth) {
    const Scene scene = parse(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "transparent": true})"));
    const SceneObject& object = scene.objects[0];
    EXPECT_TRUE(object.transparent);
    plan::BlendState over;
    over.enabled = true;
    over.source_rgb = over.source_alpha = BlendFactor::SrcAlpha;
    over.destination_rgb = over.destination_alpha = BlendFactor::OneMinusSrcAlpha;
    EXPECT_EQ(object.blend, over);
    EXPECT_TRUE(object.depth.enabled);
    EXPECT_FALSE(object.depth.write);
    EXPECT_EQ(object.depth.function, CompareFunction::Less);
}

TEST(SceneJson, EveryStateFieldIsRead) {
    const Scene scene = parse(with(R"("framebuffer": {"size": "32x16"})",
                                   R"("framebuffer": {"size": "32x16", "format": "rgb565", "depth_bits": 16, "stencil_bits": 8, "dither": true},
  "target": "gles11-ext", "rounding": "llvmpipe", "description": "all of it",
  "clear": {"color": [1, 0.5, 0, 0], "depth": 0.5, "stencil": 7})",
                                   with_object(R"({"name": "n", "material": "A", "rect": [0, 0, 1, 1], "transparent": true,
      "blend": {"source": "ONE", "destination": "ONE_MINUS_SRC_COLOR", "source_alpha": "ZERO", "destination_alpha": "DST_ALPHA",
                "equation": "FUNC_REVERSE_SUBTRACT", "equation_alpha": "MAX", "constant": "#01020304"},
      "depth": {"enabled": true, "function": "LEQUAL", "write": true, "offset_factor": -1.5, "offset_units": -2},
      "stencil": {"function": "EQUAL", "reference": 3, "value_mask": 15, "write_mask": 240, "fail": "ZERO", "depth_fail": "INCR_WRAP", "depth_pass": "INVERT"},
      "alpha_test": {"function": "GEQUAL", "reference": 128}})")));
    EXPECT_EQ(scene.description, "all of it");
    EXPECT_EQ(scene.format, PixelFormat::Rgb565);
    EXPECT_EQ(scene.depth_bits, 16);
    EXPECT_EQ(scene.stencil_bits, 8);
    EXPECT_TRUE(scene.dither);
    EXPECT_EQ(scene.target, "gles11-ext");
    EXPECT_EQ(scene.rounding, RoundingModel::Llvmpipe);
    EXPECT_EQ(scene.clear.color, (Rgba8{255, 128, 0, 0}));
    EXPECT_EQ(scene.clear.depth, 0.5);
    EXPECT_EQ(scene.clear.stencil, 7u);
    const SceneObject& object = scene.objects[0];
    EXPECT_EQ(object.name, "n");
    plan::BlendState blend{true,
                           BlendFactor::One,
                           BlendFactor::OneMinusSrcColor,
                           BlendFactor::Zero,
                           BlendFactor::DstAlpha,
                           BlendEquation::ReverseSubtract,
                           BlendEquation::Max,
                           Rgba8{1, 2, 3, 4}};
    EXPECT_EQ(object.blend, blend);
    plan::DepthState depth;
    depth.enabled = true;
    depth.function = CompareFunction::Lequal;
    depth.write = true;
    depth.offset_factor = -1.5;
    depth.offset_units = -2;
    EXPECT_EQ(object.depth, depth);
    plan::StencilState stencil{true, CompareFunction::Equal, 3, 15, 240, StencilOp::Zero, StencilOp::IncrWrap,
                               StencilOp::Invert};
    EXPECT_EQ(object.stencil, stencil);
    EXPECT_EQ(object.alpha_test, (plan::AlphaTest{true, CompareFunction::Gequal, 128}));
}

TEST(SceneJson, WithoutADepthBufferTheDepthTestIsOff) {
    const Scene scene = parse(with(R"({"size": "32x16"})", R"({"size": "32x16", "depth_bits": 0})"));
    EXPECT_FALSE(scene.objects[0].depth.enabled);
}

TEST(SceneJson, TexturesReadEveryField) {
    const Scene scene = parse(with(R"("textures": {"A": {"source": "checker:4", "size": "8x8"}})",
                                   R"("textures": {
      "A": {"source": "checker:4", "size": "8x8"},
      "T1": {"source": "#ff8000", "size": "1x2", "format": "LUMINANCE_ALPHA", "filter": "linear", "wrap": ["clamp_to_edge", "repeat"], "set": 3},
      "brick": {"source": "tests/scene/rgb_2x1.ppm", "filter": "nearest", "wrap": "clamp_to_edge"},
      "grey": {"source": "tests/scene/rgb_2x1.ppm", "size": "2x1", "format": "LUMINANCE"}})"));
    ASSERT_EQ(scene.textures.size(), 4u);
    EXPECT_EQ(scene.textures[0].name, "A"); // sorted by name
    const SceneTexture& t1 = scene.textures[1];
    EXPECT_EQ(t1.name, "T1");
    EXPECT_EQ(t1.source, runtime::TextureSource(runtime::ProceduralTexture(runtime::SolidColor{{255, 128, 0, 255}})));
    EXPECT_EQ(t1.size, (runtime::ImageSize{1, 2}));
    EXPECT_EQ(t1.base_format, TextureFormat::LuminanceAlpha);
    EXPECT_EQ(t1.sampler,
              (raster::SamplerState{raster::SampleFilter::Linear, raster::WrapMode::ClampToEdge, raster::WrapMode::Repeat}));
    EXPECT_EQ(t1.coordinate_set, 3);
    const SceneTexture& brick = scene.textures[2];
    EXPECT_EQ(brick.name, "brick");
    EXPECT_EQ(brick.source, runtime::TextureSource(runtime::ImageFile{source_dir + "/tests/scene/rgb_2x1.ppm"}));
    EXPECT_FALSE(brick.size);
    EXPECT_TRUE(brick.base_format_from_file);
    EXPECT_EQ(brick.sampler, (raster::SamplerState{raster::SampleFilter::Nearest, raster::WrapMode::ClampToEdge,
                                                    raster::WrapMode::ClampToEdge}));
    const SceneTexture& grey = scene.textures[3];
    EXPECT_EQ(grey.size, (runtime::ImageSize{2, 1}));
    EXPECT_FALSE(grey.base_format_from_file);
    EXPECT_EQ(grey.base_format, TextureFormat::Luminance);
}

TEST(SceneJson, MipmapLevelsAreGivenOrGeneratedAndMinFilterDefaultsToFilter) {
    const Scene scene = parse(with(R"("textures": {"A": {"source": "checker:4", "size": "8x8"}})",
                                   R"("textures": {
      "A": {"source": "checker:4", "size": "8x8"},
      "G": {"source": "noise:3", "size": "8x4", "generate_mipmaps": true, "filter": "linear", "min_filter": "linear_mipmap_linear"},
      "L": {"levels": ["checker:2", "#ff0000", "tests/scene/rgb_2x1.ppm", "#00ff00"], "size": "8x8", "min_filter": "nearest_mipmap_nearest"},
      "M": {"source": "checker:4", "size": "8x8", "filter": "linear", "min_filter": "nearest"}})"));
    ASSERT_EQ(scene.textures.size(), 4u);
    const SceneTexture& a = scene.textures[0];
    EXPECT_FALSE(a.has_mipmaps());
    EXPECT_EQ(a.sampler.min_filter, raster::SampleFilter::Nearest);
    const SceneTexture& g = scene.textures[1];
    EXPECT_TRUE(g.generate_mipmaps);
    EXPECT_TRUE(g.level_sources.empty());
    EXPECT_EQ(g.sampler, (raster::SamplerState{raster::SampleFilter::Linear, raster::WrapMode::Repeat, raster::WrapMode::Repeat,
                                               raster::SampleFilter::LinearMipmapLinear}));
    const SceneTexture& l = scene.textures[2];
    EXPECT_FALSE(l.generate_mipmaps);
    EXPECT_EQ(l.source, runtime::TextureSource(runtime::ProceduralTexture(runtime::Checker{2})));
    ASSERT_EQ(l.level_sources.size(), 3u);
    EXPECT_EQ(l.level_sources[1], runtime::TextureSource(runtime::ImageFile{source_dir + "/tests/scene/rgb_2x1.ppm"}));
    EXPECT_EQ(l.level_source_at.size(), 3u);
    EXPECT_EQ(l.sampler.mag_filter, raster::SampleFilter::Nearest);
    EXPECT_EQ(l.sampler.min_filter, raster::SampleFilter::NearestMipmapNearest);
    const SceneTexture& m = scene.textures[3];
    EXPECT_EQ(m.sampler.mag_filter, raster::SampleFilter::Linear);
    EXPECT_EQ(m.sampler.min_filter, raster::SampleFilter::Nearest);
}

TEST(SceneJson, MaterialsMapTheirTextureNames) {
    const Scene scene = parse(with(R"("textures": {"A": {"source": "checker:4", "size": "8x8"}})",
                                   R"("textures": {"A": {"source": "checker:4", "size": "8x8"}, "wood": {"source": "noise:3", "size": "4x4", "set": 1}})",
                                   with_object(R"({"material": "let k = 0.5; texture d; A d + k B", "textures": {"d": "wood", "B": "A"},
        "vertices": [{"position": [0, 0], "uv": [[0, 0], [0, 0]]}, {"position": [1, 0], "uv": [[0, 0], [0, 0]]}, {"position": [0, 1], "uv": [[0, 0], [1, 1]]}],
        "triangles": [[0, 1, 2]]})")));
    const SceneObject& object = scene.objects[0];
    EXPECT_EQ(object.texture_names, (std::map<std::string, std::string>{{"B", "A"}, {"d", "wood"}}));
    EXPECT_EQ(object.material_textures, (std::map<std::string, std::string>{{"A", "A"}, {"B", "A"}, {"d", "wood"}}));
}

TEST(SceneJson, ATargetFileResolvesAgainstTheSceneDirectory) {
    const Scene scene = parse(with(R"("framebuffer")", R"("target": "tests/golden/targets/good/small.json", "framebuffer")"));
    EXPECT_EQ(scene.target, source_dir + "/tests/golden/targets/good/small.json");
}

TEST(SceneJson, LoadSceneFileNamesTheFileAndResolvesBesideIt) {
    const std::filesystem::path directory = testing::scratch_directory("scene_json_load");
    std::filesystem::copy_file(source_dir + "/tests/scene/rgb_2x1.ppm", directory / "brick.ppm",
                               std::filesystem::copy_options::overwrite_existing);
    const std::string path = (directory / "room.json").string();
    std::ofstream(path) << with(R"("source": "checker:4", "size": "8x8")", R"("source": "brick.ppm")");
    const Scene scene = load_scene_file(path);
    EXPECT_EQ(scene.path, path);
    EXPECT_EQ(std::get<runtime::ImageFile>(scene.textures[0].source).path, (directory / "brick.ppm").string());

    std::ofstream(path) << with(R"("source": "checker:4", "size": "8x8")", R"("source": "bricks.ppm")");
    try {
        load_scene_file(path);
        FAIL() << "loaded";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().where, path);
        EXPECT_EQ(error.diagnostic().message,
                  "/textures/A/source: no such image file 'bricks.ppm' (" + (directory / "bricks.ppm").string() + ")");
    }
    try {
        load_scene_file((directory / "none.json").string());
        FAIL() << "loaded";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(), (directory / "none.json").string() + ": error: no such scene file\n");
    }
}

} // namespace
} // namespace passplan::scene
