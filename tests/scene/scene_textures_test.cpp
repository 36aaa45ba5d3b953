#include "scene/scene_textures.hpp"

#include "raster/mipmap.hpp"
#include "runtime/procedural.hpp"
#include "tests/common/run_command.hpp"
#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace passplan::scene {
namespace {

const std::string image_path = source_dir + "/tests/scene/rgb_2x1.ppm";

std::string scene_with_textures(const std::string& textures) {
    return with(R"("textures": {"A": {"source": "checker:4", "size": "8x8"}})", R"("textures": {)" + textures + "}");
}

// The diagnostic of loading the textures of a scene that parses.
std::string texture_error(const std::string& text) {
    const Scene scene = parse(text);
    try {
        load_scene_textures(scene);
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

TEST(SceneTextures, ProceduralTexturesAreGeneratedAtTheirSizeWithTheirBaseFormat) {
    const auto textures = load_scene_textures(parse(scene_with_textures(
        R"("A": {"source": "checker:4", "size": "8x6", "format": "LUMINANCE_ALPHA"}, "B": {"source": "noise:9", "size": "3x5"})")));
    ASSERT_EQ(textures.size(), 2u);
    const runtime::Texture& a = textures.at("A");
    EXPECT_EQ(a.width, 8);
    EXPECT_EQ(a.height, 6);
    EXPECT_EQ(a.base_format, TextureFormat::LuminanceAlpha);
    EXPECT_EQ(a.texels, runtime::checker_texture(4, 8, 6).texels);
    const runtime::Texture& b = textures.at("B");
    EXPECT_EQ(b.base_format, TextureFormat::Rgba);
    EXPECT_EQ(b.texels, runtime::noise_texture(9, 3, 5).texels);
}

TEST(SceneTextures, ImageFilesKeepTheirOwnBaseFormatUnlessTheSceneGivesOne) {
    const auto textures = load_scene_textures(parse(scene_with_textures(
        R"("A": {"source": "tests/scene/rgb_2x1.ppm"}, "B": {"source": "tests/scene/rgb_2x1.ppm", "size": "2x1", "format": "LUMINANCE"})")));
    const runtime::Texture& a = textures.at("A");
    EXPECT_EQ(a.width, 2);
    EXPECT_EQ(a.height, 1);
    EXPECT_EQ(a.base_format, TextureFormat::Rgb); // three channels in the file
    EXPECT_EQ(a.texels, (std::vector<Rgba8>{{255, 128, 0, 255}, {16, 32, 48, 255}}));
    const runtime::Texture& b = textures.at("B");
    EXPECT_EQ(b.base_format, TextureFormat::Luminance);
    EXPECT_EQ(b.texels, a.texels); // the texture units apply the base format when they read
}

// Errors reading a texture's file point at its "source" in the scene, as every scene error does.
TEST(SceneTextures, AnImageOfAnotherSizeIsAnError) {
    EXPECT_EQ(texture_error(scene_with_textures(R"("A": {"source": "tests/scene/rgb_2x1.ppm", "size": "4x4"})")),
              "s.json:4:32: error: /textures/A/source: image " + image_path + " is 2x1, but 'size' is 4x4\n"
              "  \"textures\": {\"A\": {\"source\": \"tests/scene/rgb_2x1.ppm\", \"size\": \"4x4\"}},\n"
              "                               ^\n");
}

TEST(SceneTextures, AFileThatIsNoImageIsAnError) {
    const std::filesystem::path directory = testing::scratch_directory("scene_textures_bad_image");
    std::ofstream(directory / "bad.png") << "not a PNG";
    std::ofstream(directory / "s.json") << scene_with_textures(R"("A": {"source": "bad.png"})");
    const Scene scene = load_scene_file((directory / "s.json").string());
    try {
        load_scene_textures(scene);
        FAIL() << "loaded";
    } catch (const InputError& error) {
        const std::string expected = "/textures/A/source: " + (directory / "bad.png").string() + ": cannot read image: ";
        EXPECT_EQ(error.diagnostic().where, (directory / "s.json").string());
        EXPECT_EQ(error.diagnostic().message.substr(0, expected.size()), expected);
        ASSERT_TRUE(error.diagnostic().location);
        EXPECT_EQ(error.diagnostic().location->line, 4);
        EXPECT_EQ(error.diagnostic().location->column, 32);
    }
}

// The levels of one texture, and the diagnostic of loading them.
std::vector<runtime::Texture> levels_of(const std::string& texture) {
    const Scene scene = parse(scene_with_textures(R"("A": )" + texture));
    return load_scene_texture_levels(scene, scene.textures.front());
}

std::string levels_error(const std::string& texture) {
    const Scene scene = parse(scene_with_textures(R"("A": )" + texture));
    try {
        load_scene_texture_levels(scene, scene.textures.front());
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

TEST(SceneTextures, GivenLevelsAreMadeAtTheirChainSizes) {
    const auto levels = levels_of(R"({"levels": ["checker:2", "noise:4", "tests/scene/rgb_2x1.ppm", "#102030"], "size": "8x4",
                                      "format": "RGB", "min_filter": "nearest_mipmap_nearest"})");
    ASSERT_EQ(levels.size(), 4u); // 8x4, 4x2, 2x1, 1x1
    EXPECT_EQ(levels[0].texels, runtime::checker_texture(2, 8, 4).texels);
    EXPECT_EQ(levels[1].texels, runtime::noise_texture(4, 4, 2).texels);
    EXPECT_EQ(levels[2].texels, (std::vector<Rgba8>{{255, 128, 0, 255}, {16, 32, 48, 255}}));
    EXPECT_EQ(levels[3].texels, (std::vector<Rgba8>{{16, 32, 48, 255}}));
    for (const runtime::Texture& level : levels) EXPECT_EQ(level.base_format, TextureFormat::Rgb);
    // Without mipmaps a texture is its one level.
    EXPECT_EQ(levels_of(R"({"source": "checker:4", "size": "8x8"})").size(), 1u);
}

TEST(SceneTextures, GeneratedLevelsAreTheBoxFilteredChain) {
    const auto levels = levels_of(R"({"source": "noise:7", "size": "8x2", "generate_mipmaps": true})");
    const auto expected = raster::generate_mipmaps(runtime::noise_texture(7, 8, 2));
    ASSERT_EQ(levels.size(), 4u);
    ASSERT_EQ(expected.size(), 4u);
    for (std::size_t level = 0; level < 4; ++level) {
        EXPECT_EQ(levels[level].width, expected[level].width);
        EXPECT_EQ(levels[level].texels, expected[level].texels) << level;
    }
    // A file's levels are generated from the image read.
    const auto from_file = levels_of(R"({"source": "tests/scene/rgb_2x1.ppm", "generate_mipmaps": true})");
    ASSERT_EQ(from_file.size(), 2u);
    EXPECT_EQ(from_file[1].texels, (std::vector<Rgba8>{{136, 80, 24, 255}})); // (255+16)/2 = 135.5 → 136, 80, 24
    EXPECT_EQ(from_file[1].base_format, TextureFormat::Rgb);
}

TEST(SceneTextures, AnIncompleteOrOverlongChainIsAnErrorAtLevels) {
    EXPECT_EQ(levels_error(R"({"levels": ["checker:2", "#ff0000"], "size": "4x4", "min_filter": "linear_mipmap_linear"})"),
              "s.json:4:32: error: /textures/A/levels: 2 levels end at 2x2; the mipmap chain of a 4x4 level 0 has 3 "
              "levels, down to 1x1\n"
              "  \"textures\": {\"A\": {\"levels\": [\"checker:2\", \"#ff0000\"], \"size\": \"4x4\", \"min_filter\": "
              "\"linear_mipmap_linear\"}},\n"
              "                               ^\n");
    const std::string overlong = levels_error(R"({"levels": ["checker:2", "#ff0000", "#00ff00", "#0000ff"], "size": "4x2"})");
    EXPECT_EQ(overlong.substr(0, overlong.find('\n')),
              "s.json:4:32: error: /textures/A/levels: 4 levels are too many: the mipmap chain of a 4x2 level 0 has 3 "
              "levels, down to 1x1");
}

TEST(SceneTextures, ALevelOfTheWrongSizeIsAnErrorAtThatLevel) {
    // Level 1 of an 8x2 chain is 4x1; the file is 2x1.
    EXPECT_EQ(levels_error(R"({"levels": ["checker:2", "tests/scene/rgb_2x1.ppm", "#000000", "#000000"], "size": "8x2"})"),
              "s.json:4:46: error: /textures/A/levels/1: image " + image_path + " is 2x1, but level 1 of a 8x2 texture "
              "must be 4x1\n"
              "  \"textures\": {\"A\": {\"levels\": [\"checker:2\", \"tests/scene/rgb_2x1.ppm\", \"#000000\", \"#000000\"], "
              "\"size\": \"8x2\"}},\n"
              "                                             ^\n");
    // Level 0 keeps its own 'size' message.
    const std::string base = levels_error(R"({"levels": ["tests/scene/rgb_2x1.ppm", "#000000", "#000000"], "size": "4x1"})");
    EXPECT_EQ(base.substr(0, base.find('\n')),
              "s.json:4:33: error: /textures/A/levels/0: image " + image_path + " is 2x1, but 'size' is 4x1");
}

TEST(SceneTextures, ASceneWithoutTexturesHasNone) {
    EXPECT_TRUE(load_scene_textures(parse(R"({"passplan_scene": 1, "framebuffer": {"size": "1x1"}, "objects": []})")).empty());
}

} // namespace
} // namespace passplan::scene
