#include "scene/scene_textures.hpp"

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

TEST(SceneTextures, ASceneWithoutTexturesHasNone) {
    EXPECT_TRUE(load_scene_textures(parse(R"({"passplan_scene": 1, "framebuffer": {"size": "1x1"}, "objects": []})")).empty());
}

} // namespace
} // namespace passplan::scene
