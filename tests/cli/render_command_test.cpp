// passplan render: the image, the report's counters and error, --no-skip giving the same
// bytes, and bad input (exit 2, no output file).

#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace passplan::testing {
namespace {

const std::string examples = std::string(PASSPLAN_SOURCE_DIR) + "/examples/scenes/";

TEST(RenderCommand, WritesTheImageAndAReportWithTheCounters) {
    const std::string dir = scratch_directory("render_report");
    const auto result = run_passplan("render " + shell_quote(examples + "overdraw.json") + " -o " +
                                     shell_quote(dir + "/out.png") + " --report " + shell_quote(dir + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_TRUE(std::filesystem::exists(dir + "/out.png"));
    const auto report = nlohmann::json::parse(read_file(dir + "/r.json"));
    EXPECT_EQ(report["fragments"]["shaded"], 128 * 128);
    EXPECT_EQ(report["fragments"]["rasterized"], 128 * 128);
    EXPECT_EQ(report["fragments"]["early_z_rejected"], 0);
    EXPECT_EQ(report["passes"]["planned"], 32);
    EXPECT_EQ(report["passes"]["skipped"], 0);
    EXPECT_EQ(report["buffers"]["allocated"], 2);
    EXPECT_EQ(report["shaded_per_visible_pixel"], 1.0);
    EXPECT_EQ(report["objects"].size(), 32u);
    EXPECT_EQ(report["sync_points"], 1); // the read-back
    EXPECT_EQ(report["error"]["max_lsb"], 0.0); // the front layer is white × gradient × white: exact
    EXPECT_NE(result.out.find("1 per visible pixel"), std::string::npos) << result.out;
}

TEST(RenderCommand, NoSkipGivesTheSameBytes) {
    const std::string dir = scratch_directory("render_no_skip");
    for (const char* scene :
         {"glass.json", "lightmap_room.json", "culled_mesh.json", "mipmapped_floor.json", "multipass_glass.json"}) {
        const std::string skipped = dir + "/skip.png", full = dir + "/full.png";
        ASSERT_EQ(run_passplan("render " + shell_quote(examples + scene) + " -q -o " + shell_quote(skipped)).exit_status, 0);
        ASSERT_EQ(run_passplan("render " + shell_quote(examples + scene) + " -q --no-skip -o " + shell_quote(full)).exit_status, 0);
        EXPECT_EQ(read_file(skipped), read_file(full)) << scene;
    }
}

TEST(RenderCommand, EveryThreadCountGivesTheSameBytes) {
    const std::string dir = scratch_directory("render_threads");
    std::string expected;
    for (const char* threads : {"1", "2", "5"}) {
        const std::string out = dir + "/out" + threads + ".png";
        ASSERT_EQ(run_passplan("render " + shell_quote(examples + "lightmap_room.json") + " -q --threads " + threads +
                               " -o " + shell_quote(out))
                      .exit_status,
                  0);
        if (expected.empty()) expected = read_file(out);
        EXPECT_EQ(read_file(out), expected) << threads << " threads";
    }
    const auto bad = run_passplan("render " + shell_quote(examples + "glass.json") + " --threads 0 -o " +
                                  shell_quote(dir + "/bad.png"));
    EXPECT_EQ(bad.exit_status, 2);
    EXPECT_EQ(bad.err, "passplan: error: --threads must be a whole number from 1 to 256 (got '0')\n");
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
}

TEST(RenderCommand, GlassReportStatesTheErrorOfTheBooksValue) {
    const std::string dir = scratch_directory("render_glass");
    const auto result = run_passplan("render " + shell_quote(examples + "glass.json") + " -q -o " +
                                     shell_quote(dir + "/glass.png") + " --report " + shell_quote(dir + "/g.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(dir + "/g.json"));
    // (0.75, 0.25, 0.5) comes out as (191, 63, 127): 0.25, 0.75 and 0.5 LSB away.
    EXPECT_DOUBLE_EQ(report["error"]["max_lsb"].get<double>(), 0.75);
}

TEST(RenderCommand, TheMultipassGlassReportCountsItsCopiesAndStatesTheError) {
    const std::string dir = scratch_directory("render_multipass_glass");
    const auto result = run_passplan("render " + shell_quote(examples + "multipass_glass.json") + " -q -o " +
                                     shell_quote(dir + "/glass.png") + " --report " + shell_quote(dir + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(dir + "/r.json"));
    // The floor's copy to a temporary, the pane's scratch buffer, the read-back.
    EXPECT_EQ(report["sync_points"], 3);
    EXPECT_EQ(report["passes"]["copies"], 2);
    EXPECT_EQ(report["passes"]["composites"], 1);
    EXPECT_EQ(report["buffers"]["names"],
              nlohmann::json::parse(R"(["color", "depth", "scratch", "temporary t0"])"));
    ASSERT_EQ(report["objects"].size(), 2u);
    EXPECT_EQ(report["objects"][1]["name"], "pane");
    EXPECT_EQ(report["objects"][1]["passes"]["composites"], 1);
    EXPECT_NEAR(report["error"]["max_lsb"].get<double>(), 1.463, 0.001);
}

TEST(RenderCommand, TheReportCountsTheCulledTriangles) {
    const std::string dir = scratch_directory("render_culled");
    const auto result = run_passplan("render " + shell_quote(examples + "culled_mesh.json") + " -q -o " +
                                     shell_quote(dir + "/cube.png") + " --report " + shell_quote(dir + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(dir + "/r.json"));
    EXPECT_EQ(report["triangles"], nlohmann::json::parse(R"({"drawn": 6, "culled": 6})"));
    ASSERT_EQ(report["objects"].size(), 1u);
    EXPECT_EQ(report["objects"][0]["triangles"], report["triangles"]);
    EXPECT_EQ(report["fragments"]["shaded"], report["visible_pixels"]);
    EXPECT_EQ(report["error"]["max_lsb"], 0.0);
}

TEST(RenderCommand, AnUnknownCullModeIsALocatedErrorAndWritesNothing) {
    const std::string dir = scratch_directory("render_bad_cull");
    write_file_atomically(dir + "/bad.json", R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"},
  "objects": [{"material": "color", "rect": [0, 0, 8, 8], "cull": "backface"}]})");
    const std::string output = " -o " + shell_quote(dir + "/out.png");
    const auto result = run_passplan("render " + shell_quote(dir + "/bad.json") + output);
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err,
              dir + "/bad.json:2:67: error: /objects/0/cull: unknown cull mode 'backface'; expected none, back, front or "
                    "front_and_back\n"
                    "  \"objects\": [{\"material\": \"color\", \"rect\": [0, 0, 8, 8], \"cull\": \"backface\"}]}\n"
                    "                                                                  ^\n");
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));

    write_file_atomically(dir + "/winding.json", R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"},
  "objects": [{"material": "color", "rect": [0, 0, 8, 8], "front_face": "CCW"}]})");
    const auto winding = run_passplan("render " + shell_quote(dir + "/winding.json") + output);
    EXPECT_EQ(winding.exit_status, 2);
    EXPECT_NE(winding.err.find("winding.json:2:73: error: /objects/0/front_face: unknown winding 'CCW'; expected ccw "
                               "or cw"),
              std::string::npos)
        << winding.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));
}

TEST(RenderCommand, TheMipmappedFloorReportStatesItsError) {
    const std::string dir = scratch_directory("render_mipmapped_floor");
    const auto result = run_passplan("render " + shell_quote(examples + "mipmapped_floor.json") + " -q -o " +
                                     shell_quote(dir + "/floor.png") + " --report " + shell_quote(dir + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(dir + "/r.json"));
    // The material is the texel: the error is LINEAR_MIPMAP_LINEAR's, within its bound
    // ½ + (½ + 255/256) + 255/512 = 2.494 LSB (docs/rasterizer.md).
    const double max_lsb = report["error"]["max_lsb"].get<double>();
    EXPECT_GT(max_lsb, 1.0);
    EXPECT_LE(max_lsb, 1 + 765.0 / 512);
    EXPECT_EQ(report["fragments"]["shaded"], report["visible_pixels"]);
}

// Mipmap mistakes: a located error, exit status 2, nothing written; those of the level files
// are found when the textures are read.
TEST(RenderCommand, MipmapMistakesAreLocatedErrors) {
    const std::string dir = scratch_directory("render_bad_mipmaps");
    const std::string image = std::string(PASSPLAN_SOURCE_DIR) + "/tests/scene/rgb_2x1.ppm";
    struct Case {
        std::string texture;
        std::string error;
    };
    const Case cases[] = {
        {R"({"levels": ["checker:2", "#ff0000"], "size": "4x4", "min_filter": "nearest_mipmap_linear"})",
         "bad.json:2:32: error: /textures/A/levels: 2 levels end at 2x2; the mipmap chain of a 4x4 level 0 has 3 levels, "
         "down to 1x1\n"},
        {R"({"levels": ["checker:2", ")" + image + R"(", "#000000", "#000000"], "size": "8x2"})",
         "bad.json:2:46: error: /textures/A/levels/1: image " + image + " is 2x1, but level 1 of a 8x2 texture must be 4x1\n"},
        {R"({"source": "checker:2", "size": "4x4", "generate_mipmaps": true, "min_filter": "mipmap"})",
         "bad.json:2:100: error: /textures/A/min_filter: unknown minification filter 'mipmap'; expected nearest, linear, "
         "nearest_mipmap_nearest, linear_mipmap_nearest, nearest_mipmap_linear or linear_mipmap_linear\n"},
        {R"({"source": "checker:2", "size": "4x4", "min_filter": "linear_mipmap_nearest"})",
         "bad.json:2:74: error: /textures/A/min_filter: 'linear_mipmap_nearest' reads mipmap levels: give the texture "
         "'levels' or \"generate_mipmaps\": true\n"},
    };
    int number = 0;
    for (const Case& c : cases) {
        // A file of its own each: one written over could take the inode of a file this
        // process read (run_passplan's output), which the writer refuses as an input.
        const std::string folder = dir + "/" + std::to_string(number++);
        std::filesystem::create_directories(folder);
        write_file_atomically(folder + "/bad.json", R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"},
  "textures": {"A": )" + c.texture + R"(},
  "objects": [{"material": "A", "rect": [0, 0, 8, 8]}]})");
        const auto result = run_passplan("render " + shell_quote(folder + "/bad.json") + " -o " + shell_quote(folder + "/out.png"));
        EXPECT_EQ(result.exit_status, 2) << c.texture;
        EXPECT_EQ(result.err.substr(0, result.err.find('\n') + 1), folder + "/" + c.error) << c.texture;
        EXPECT_FALSE(std::filesystem::exists(folder + "/out.png"));
    }
}

TEST(RenderCommand, ABadSceneIsALocatedErrorAndWritesNothing) {
    const std::string dir = scratch_directory("render_bad");
    write_file_atomically(dir + "/bad.json", R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"},
  "objects": [{"material": "A +", "rect": [0, 0, 8, 8]}]})");
    const auto result = run_passplan("render " + shell_quote(dir + "/bad.json") + " -o " + shell_quote(dir + "/out.png"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_NE(result.err.find("/objects/0/material"), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));

    const auto missing = run_passplan("render " + shell_quote(dir + "/none.json") + " -o " + shell_quote(dir + "/out.png"));
    EXPECT_EQ(missing.exit_status, 2);
    EXPECT_NE(missing.err.find("no such scene file"), std::string::npos) << missing.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));

    const auto no_output = run_passplan("render " + shell_quote(examples + "glass.json"));
    EXPECT_EQ(no_output.exit_status, 2);
}

} // namespace
} // namespace passplan::testing
