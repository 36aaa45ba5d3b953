// `--backend gl`: the same image and report as the emulator, from the real GL ES 1.1 device.

#include "runtime/image_io.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <string>
#include <vector>

namespace passplan::cli {
namespace {

using passplan::testing::CommandResult;
using passplan::testing::run_shell;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

// LeakSanitizer is off for the programs that keep Mesa's driver loaded (tests/CMakeLists.txt).
const std::string no_leak_scan = "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ";
const std::string llvmpipe = no_leak_scan + "GALLIUM_DRIVER=llvmpipe LIBGL_ALWAYS_SOFTWARE=1 ";
const std::string on_softpipe = no_leak_scan + "GALLIUM_DRIVER=softpipe LIBGL_ALWAYS_SOFTWARE=1 ";
const std::string inputs = " -b A=gradient:x -b B=gradient:y -b C=noise:1 -b D=noise:2 -s 64x48";

TEST(GlBackend, RunWritesTheEmulatorsImageAndAReportWithTheDevice) {
    const std::string folder = scratch_directory("gl-run");
    const CommandResult device = run_shell(llvmpipe + "\"$PASSPLAN\" run 'AB + CD' --backend gl" + inputs + " -o " +
                                           shell_quote(folder + "/gl.png") + " --report " + shell_quote(folder + "/gl.json"));
    ASSERT_EQ(device.exit_status, 0) << device.err;
    EXPECT_NE(device.out.find("on gles11 (the GL device llvmpipe"), std::string::npos) << device.out;
    const CommandResult emulator = run_shell("\"$PASSPLAN\" run 'AB + CD'" + inputs + " -q -o " +
                                             shell_quote(folder + "/emulator.png") + " --report " +
                                             shell_quote(folder + "/emulator.json"));
    ASSERT_EQ(emulator.exit_status, 0) << emulator.err;
    EXPECT_EQ(run_shell("cmp " + shell_quote(folder + "/gl.png") + " " + shell_quote(folder + "/emulator.png")).exit_status, 0);
    const std::string report = run_shell("cat " + shell_quote(folder + "/gl.json")).out;
    for (const char* field : {"\"backend\": \"gl\"", "\"platform\": \"surfaceless\"", "\"vendor\": \"Mesa", "\"renderer\": \"llvmpipe",
                              "\"version\": \"OpenGL ES-CM 1.1", "\"extensions_used\": [", "\"GL_OES_framebuffer_object\""})
        EXPECT_NE(report.find(field), std::string::npos) << field << "\n" << report;
    // The same bytes measure the same error.
    const auto error_of = [&](const std::string& name) {
        return nlohmann::json::parse(run_shell("cat " + shell_quote(folder + "/" + name)).out)["error"];
    };
    EXPECT_EQ(error_of("gl.json"), error_of("emulator.json"));
    EXPECT_GT(error_of("gl.json")["max_lsb"].get<double>(), 0.5);
}

TEST(GlBackend, WhatTheDeviceLacksExitsTwoNamingIt) {
    const CommandResult luminance =
        run_shell(llvmpipe + "\"$PASSPLAN\" run AB --backend gl --framebuffer l8 -b A=noise:1 -b B=noise:2 -s 8x8 </dev/null");
    EXPECT_EQ(luminance.exit_status, 2);
    EXPECT_NE(luminance.err.find("cannot run this plan: it has no l8 framebuffer"), std::string::npos) << luminance.err;
    const CommandResult platform =
        run_shell("PASSPLAN_EGL_PLATFORM=x11-on-mars \"$PASSPLAN\" run AB --backend gl -b A=noise:1 -b B=noise:2 -s 8x8 </dev/null");
    EXPECT_EQ(platform.exit_status, 2);
    EXPECT_EQ(platform.err, "passplan: error: PASSPLAN_EGL_PLATFORM must be surfaceless, device or default, not 'x11-on-mars'\n");
    const CommandResult backend = run_shell("\"$PASSPLAN\" run AB --backend vulkan </dev/null");
    EXPECT_EQ(backend.exit_status, 2);
}

// check: 0 differences exit 0; a model that does not match the device exits 1 and shows the
// first difference with the inputs that made it.
TEST(GlBackend, CheckComparesEveryValueWithTheDevicesModel) {
    const CommandResult same = run_shell(llvmpipe + "\"$PASSPLAN\" check 'AB + CD' </dev/null");
    EXPECT_EQ(same.exit_status, 0) << same.err;
    EXPECT_EQ(same.out.substr(0, 75), "passplan check: out = ((A * B) + (C * D)); on gles11, 64x64: the GL device ");
    EXPECT_NE(same.out.find(" against the emulator's llvmpipe model: 0 of 16384 values differ\n"), std::string::npos) << same.out;

    // Two rounding units in one pass: llvmpipe keeps the chain unrounded, the exact model does not.
    const std::string folder = scratch_directory("gl-check");
    const CommandResult differ = run_shell(llvmpipe + "\"$PASSPLAN\" check '(A+B)(C+D)' --rounding exact -s 32x32 --report " +
                                           shell_quote(folder + "/check.json") + " </dev/null");
    EXPECT_EQ(differ.exit_status, 1) << differ.err;
    EXPECT_NE(differ.out.find(" against the emulator's exact model: 1 of 4096 values differ\n"
                              "  (23, 3) b: device 190, emulator 191; inputs A=(189, 189, 189, 189) B=(25, 25, 25, 25) "
                              "C=(187, 93, 185, 41) D=(17, 49, 42, 237)\n"),
              std::string::npos)
        << differ.out;
    const nlohmann::json report = nlohmann::json::parse(run_shell("cat " + shell_quote(folder + "/check.json")).out);
    EXPECT_EQ(report["command"], "check");
    EXPECT_EQ(report["model"], "exact");
    EXPECT_EQ(report["values"], 4096);
    EXPECT_EQ(report["differing_values"], 1);
    EXPECT_EQ(report["first_differences"][0]["inputs"]["C"], nlohmann::json::parse("[187, 93, 185, 41]"));
}

// softpipe has a model of its own, chosen from the renderer.
TEST(GlBackend, CheckOnSoftpipeUsesTheSoftpipeModel) {
    const CommandResult softpipe =
        run_shell(on_softpipe + "\"$PASSPLAN\" check 'AB + CD' -s 32x32 </dev/null");
    EXPECT_EQ(softpipe.exit_status, 0) << softpipe.err;
    EXPECT_NE(softpipe.out.find("the GL device softpipe against the emulator's softpipe model: 0 of 4096 values differ\n"),
              std::string::npos)
        << softpipe.out;
    // A lerp by blending (SRC_ALPHA, ONE_MINUS_SRC_ALPHA): softpipe lerps as a2·(a0 − a1) + a1,
    // llvmpipe's model expands it, and the two differ. (With alpha the same lerp, the plan
    // would be sums of products in both groups, and no pass would lerp.)
    const std::string lerp = on_softpipe + "\"$PASSPLAN\" check 'out.rgb = A*B.a + C*(1 - B.a); out.a = 1;' -s 32x32";
    const CommandResult other = run_shell(lerp + " --rounding llvmpipe </dev/null");
    EXPECT_EQ(other.exit_status, 1) << other.err;
    EXPECT_NE(other.out.find("against the emulator's llvmpipe model: 716 of 4096 values differ"), std::string::npos) << other.out;
    EXPECT_EQ(run_shell(lerp + " -q </dev/null").exit_status, 0);
}

// bench --backend gl times every point on the device too, and prints the ratio.
TEST(GlBackend, BenchTimesEachPointOnTheDeviceBesideTheEmulator) {
    const std::string folder = scratch_directory("gl-bench");
    const CommandResult bench = run_shell(llvmpipe + "\"$PASSPLAN\" bench --quick --backend gl --rounding llvmpipe -q --plot " +
                                          shell_quote(folder + "/b.svg") + " --report " + shell_quote(folder + "/b.json") +
                                          " </dev/null");
    ASSERT_EQ(bench.exit_status, 0) << bench.err;
    EXPECT_NE(bench.out.find("device ms  emulator/device"), std::string::npos) << bench.out;
    EXPECT_NE(bench.out.find("emulator/device time: median "), std::string::npos) << bench.out;
    const nlohmann::json report = nlohmann::json::parse(run_shell("cat " + shell_quote(folder + "/b.json")).out);
    ASSERT_EQ(report["points"].size(), 3u);
    for (const auto& point : report["points"]) {
        EXPECT_GT(point["device_median_ms"].get<double>(), 0.0) << point;
        EXPECT_NEAR(point["emulator_over_device"].get<double>(),
                    point["median_ms"].get<double>() / point["device_median_ms"].get<double>(), 1e-12);
    }
    // What the device cannot run is named, and the emulator's point stays.
    const CommandResult l8 = run_shell(llvmpipe + "\"$PASSPLAN\" bench --quick --backend gl --formats l8 -q --plot " +
                                       shell_quote(folder + "/l8.svg") + " </dev/null");
    ASSERT_EQ(l8.exit_status, 0) << l8.err;
    EXPECT_NE(l8.out.find("not on the device: AB + CD gles11 exact l8 dither off: the GL device"), std::string::npos) << l8.out;
}

// analyze --backend gl measures the device's result; the bound and the search stay.
TEST(GlBackend, AnalyzeMeasuresTheDevicesResultAndCountsWhereTheModelDiffers) {
    const std::string folder = scratch_directory("gl-analyze");
    const std::string report = shell_quote(folder + "/a.json");
    const CommandResult same = run_shell(llvmpipe + "\"$PASSPLAN\" analyze ABCD --target gles11-ext --rounding llvmpipe "
                                                    "--backend gl -s 32x32 -q --report " + report + " </dev/null");
    ASSERT_EQ(same.exit_status, 0) << same.err;
    nlohmann::json json = nlohmann::json::parse(run_shell("cat " + report).out);
    EXPECT_EQ(json["backend"], "gl");
    EXPECT_NE(json["device"]["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
    EXPECT_EQ(json["device_differing_values"], 0);
    // Rounding after every unit is not what llvmpipe does: the device's error is measured.
    const CommandResult other = run_shell(llvmpipe + "\"$PASSPLAN\" analyze ABCD --target gles11-ext --rounding exact "
                                                     "--backend gl -s 32x32 </dev/null");
    ASSERT_EQ(other.exit_status, 0) << other.err;
    EXPECT_NE(other.out.find("measured on the GL device llvmpipe"), std::string::npos) << other.out;
    EXPECT_EQ(other.out.find("model in 0 values"), std::string::npos) << other.out;
}

// render --backend gl draws each object's triangles through vertex arrays: on the book's
// AB + CD, a decal and a perspective floor the device stores the emulator's bytes.
TEST(GlBackend, RenderDrawsTheScenesTrianglesOnTheDevice) {
    const std::string folder = scratch_directory("gl-render");
    for (const char* name : {"ab_plus_cd", "decal", "perspective", "culled_mesh"}) {
        const std::string scene = shell_quote(std::string(PASSPLAN_SOURCE_DIR) + "/examples/scenes/" + name + ".json");
        const std::string device_image = shell_quote(folder + "/" + name + "-gl.png");
        const std::string emulator_image = shell_quote(folder + "/" + name + ".png");
        const CommandResult device = run_shell(llvmpipe + "\"$PASSPLAN\" render " + scene + " --backend gl -o " + device_image +
                                               " --report " + shell_quote(folder + "/" + name + ".json") + " </dev/null");
        ASSERT_EQ(device.exit_status, 0) << device.err;
        EXPECT_NE(device.out.find("objects on the GL device llvmpipe"), std::string::npos) << device.out;
        ASSERT_EQ(run_shell("\"$PASSPLAN\" render " + scene + " -q -o " + emulator_image).exit_status, 0);
        EXPECT_EQ(run_shell("cmp " + device_image + " " + emulator_image).exit_status, 0) << name;
        const nlohmann::json report = nlohmann::json::parse(run_shell("cat " + shell_quote(folder + "/" + name + ".json")).out);
        EXPECT_EQ(report["backend"], "gl");
        EXPECT_NE(report["device"]["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
        EXPECT_TRUE(report["error"].contains("max_lsb"));
        EXPECT_FALSE(report.contains("fragments")); // the device counts nothing
    }
}

// A plan with fog checks as any other: its fog coordinate takes the next default binding.
TEST(GlBackend, CheckOfAFoggedPlanFindsNoDifference) {
    const std::string plan = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/plans/fog_gles11.json";
    const CommandResult result = run_shell(llvmpipe + "\"$PASSPLAN\" check --plan " + shell_quote(plan) + " -s 32x32 </dev/null");
    EXPECT_EQ(result.exit_status, 0) << result.err;
    EXPECT_NE(result.out.find("against the emulator's llvmpipe model: 0 of 4096 values differ"), std::string::npos) << result.out;
}

// --- fog in scenes --------------------------------------------------------------------------

// `scene_file` with `fields` (JSON members, each followed by a comma) after its target, and
// the llvmpipe model, written to `path`.
std::string scene_with(const std::string& scene_file, const std::string& fields, const std::string& path) {
    std::string text = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/examples/scenes/" + scene_file);
    const std::string target = "\"target\": \"gles11\",";
    text.replace(text.find(target), target.size(), target + " \"rounding\": \"llvmpipe\", " + fields);
    write_file_atomically(path, text);
    return path;
}

// The device's and the emulator's images of a scene, value by value.
struct SceneValues {
    std::vector<plan::Rgba8> device, emulator;
};
SceneValues render_both(const std::string& scene, const std::string& folder, const std::string& name) {
    const std::string device_image = folder + "/" + name + "-gl.png", emulator_image = folder + "/" + name + ".png";
    const CommandResult device =
        run_shell(llvmpipe + "\"$PASSPLAN\" render " + shell_quote(scene) + " --backend gl -q -o " + shell_quote(device_image));
    EXPECT_EQ(device.exit_status, 0) << device.err;
    const CommandResult emulator = run_shell("\"$PASSPLAN\" render " + shell_quote(scene) + " -q -o " + shell_quote(emulator_image));
    EXPECT_EQ(emulator.exit_status, 0) << emulator.err;
    return {runtime::read_image_file(device_image).texels, runtime::read_image_file(emulator_image).texels};
}

// Fog in scenes on the device: each triangle is drawn from eye coordinates whose |z_e| is the
// eye distance w, so that llvmpipe fogs by the fog coordinate the emulator uses. The
// perspective floor (byte for byte the same without fog) stays so with EXP and EXP2 fog; with
// LINEAR fog a few values differ by one code, where w interpolated in float and in double
// fall on the two sides of a rounding.
TEST(GlBackend, RenderFogsScenesAsTheDeviceDoes) {
    const std::string folder = scratch_directory("gl-fog");
    const std::pair<const char*, std::size_t> cases[] = {
        {R"("fog": {"mode": "LINEAR", "start": 1, "end": 9, "color": "#8c99b3"},)", 16},
        {R"("fog": {"mode": "EXP", "density": 0.3, "color": "#8c99b3"},)", 0},
        {R"("fog": {"mode": "EXP2", "density": 0.2, "color": "#204060"},)", 0},
    };
    int index = 0;
    for (const auto& [fog, allowed] : cases) {
        const std::string name = "perspective-" + std::to_string(index++);
        const SceneValues values = render_both(scene_with("perspective.json", fog, folder + "/" + name + ".json"), folder, name);
        ASSERT_EQ(values.device.size(), values.emulator.size());
        std::size_t differing = 0;
        for (std::size_t pixel = 0; pixel < values.device.size(); ++pixel)
            for (std::size_t channel = 0; channel < 4; ++channel) {
                const int difference = values.device[pixel][channel] - values.emulator[pixel][channel];
                if (difference == 0) continue;
                ++differing;
                EXPECT_EQ(std::abs(difference), 1) << fog << " pixel " << pixel;
            }
        EXPECT_LE(differing, allowed) << fog;
    }
}

// A composed object on the device: the multipass glass's pane drawn group by group into a
// second framebuffer object that shares the depth buffer, copied to a texture and drawn once
// more, REPLACE of that texture at the window position and the pane's blend; the floor's
// temporary read at the window position too. llvmpipe stores the emulator's llvmpipe bytes.
TEST(GlBackend, ComposedObjectsAndTemporariesDrawAsOnTheEmulator) {
    const std::string folder = scratch_directory("gl-composed");
    std::string text = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/examples/scenes/multipass_glass.json");
    const std::string exact = R"("rounding": "exact")";
    text.replace(text.find(exact), exact.size(), R"("rounding": "llvmpipe")");
    write_file_atomically(folder + "/glass.json", text);
    const SceneValues values = render_both(folder + "/glass.json", folder, "glass");
    ASSERT_EQ(values.device.size(), 64u * 64u);
    EXPECT_EQ(values.device, values.emulator);
}

// Overlapping triangles of one transparent object, composed in two groups, and a two-pass
// decal under a stencil mask whose later pass tests EQUAL 2 against what its first pass left.
TEST(GlBackend, GroupsAndLaterPassStencilTestsDrawAsOnTheEmulator) {
    const std::string folder = scratch_directory("gl-groups");
    const std::string squares = folder + "/squares.json";
    write_file_atomically(squares, R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"}, "target": "gles11",
        "rounding": "llvmpipe", "clear": {"color": "#102030ff"},
        "textures": {"A": {"source": "noise:1", "size": "8x8"}, "B": {"source": "noise:2", "size": "8x8"},
                     "C": {"source": "noise:3", "size": "8x8"}, "D": {"source": "#ffffff80", "size": "1x1"}},
        "objects": [{"name": "squares", "material": "out.rgb = AB + CD; out.a = D.a;", "transparent": true,
          "vertices": [{"position": [1, 1, 0.5], "uv": [0, 0]}, {"position": [5, 1, 0.5], "uv": [1, 0]},
                       {"position": [5, 5, 0.5], "uv": [1, 1]}, {"position": [1, 5, 0.5], "uv": [0, 1]},
                       {"position": [3, 3, 0.5], "uv": [0, 0]}, {"position": [7, 3, 0.5], "uv": [1, 0]},
                       {"position": [7, 7, 0.5], "uv": [1, 1]}, {"position": [3, 7, 0.5], "uv": [0, 1]}],
          "triangles": [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]}]})");
    const SceneValues composed = render_both(squares, folder, "squares");
    EXPECT_EQ(composed.device, composed.emulator);
    const std::string decal = folder + "/decal.json";
    write_file_atomically(decal, R"({"passplan_scene": 1, "framebuffer": {"size": "8x8", "stencil_bits": 8},
        "target": "gles11", "rounding": "llvmpipe",
        "textures": {"A": {"source": "noise:1", "size": "8x8"}, "B": {"source": "noise:2", "size": "8x8"},
                     "C": {"source": "noise:3", "size": "8x8"}, "D": {"source": "noise:4", "size": "8x8"},
                     "W": {"source": "#204060", "size": "1x1"}},
        "objects": [{"name": "wall", "material": "W", "rect": [0, 0, 8, 8], "z": 0.5},
                    {"name": "mask", "material": "color", "color": "#000000", "rect": [2, 2, 6, 6], "z": 0.25,
                     "depth": {"write": false}, "stencil": {"function": "ALWAYS", "reference": 1, "depth_pass": "REPLACE"}},
                    {"name": "decal", "material": "AB + CD", "rect": [0, 0, 8, 8], "z": 0.5,
                     "depth": {"function": "LEQUAL"}, "stencil": {"function": "EQUAL", "reference": 1, "depth_pass": "INCR"}}]})");
    const SceneValues masked = render_both(decal, folder, "decal");
    EXPECT_EQ(masked.device, masked.emulator);
}

// The fogged corridor on the device: where its shared edges rasterize differently (as they do
// without fog: the device's window coordinates are floats) values differ by whole objects;
// everywhere else fog leaves at most a few values one code apart.
TEST(GlBackend, TheFoggedCorridorDiffersOnlyWhereItsEdgesDoWithoutFog) {
    const std::string folder = scratch_directory("gl-corridor");
    const SceneValues fogged = render_both(scene_with("fogged_corridor.json", "", folder + "/fogged.json"), folder, "fogged");
    std::string plain = read_file(folder + "/fogged.json");
    const std::size_t fog = plain.find("\"fog\":");
    plain.erase(fog, plain.find('}', fog) + 3 - fog);
    write_file_atomically(folder + "/plain.json", plain);
    const SceneValues unfogged = render_both(folder + "/plain.json", folder, "plain");
    std::size_t by_one = 0, at_edges = 0;
    for (std::size_t pixel = 0; pixel < fogged.device.size(); ++pixel) {
        if (unfogged.device[pixel] != unfogged.emulator[pixel]) {
            at_edges += fogged.device[pixel] != fogged.emulator[pixel];
            continue;
        }
        for (std::size_t channel = 0; channel < 4; ++channel) {
            const int difference = fogged.device[pixel][channel] - fogged.emulator[pixel][channel];
            if (difference == 0) continue;
            ++by_one;
            EXPECT_EQ(std::abs(difference), 1) << "pixel " << pixel;
        }
    }
    EXPECT_LE(by_one, 40u);
    std::printf("fogged corridor on llvmpipe: %zu pixels differ at edges that differ without fog too, %zu values by one code\n",
                at_edges, by_one);
}

// Face culling on the device: GL_CULL_FACE, glCullFace and glFrontFace with every object's
// triangles, the culled ones included, so that the device decides their facing itself. One
// 16×16 cell per cull mode (columns) and front face (rows), each with a counter-clockwise and
// a clockwise half of a square, in pixel and in clip space: the device draws the halves the
// emulator draws, byte for byte.
TEST(GlBackend, RenderCullsAsTheDeviceDoes) {
    const std::string folder = scratch_directory("gl-cull");
    const char* modes[] = {"none", "back", "front", "front_and_back"};
    const char* faces[] = {"ccw", "cw"};
    for (const std::string space : {"pixels", "clip"}) {
        std::string objects;
        for (int column = 0; column < 4; ++column) {
            for (int row = 0; row < 2; ++row) {
                // The square (2, 2)–(14, 14) of the cell: top-left, top-right, bottom-right, bottom-left.
                std::string vertices;
                const double corners[4][2] = {{2, 2}, {14, 2}, {14, 14}, {2, 14}};
                const int ccw_half[3] = {0, 3, 2}, cw_half[3] = {0, 1, 2};
                for (const auto* half : {ccw_half, cw_half}) {
                    for (int k = 0; k < 3; ++k) {
                        double x = 16 * column + corners[half[k]][0], y = 16 * row + corners[half[k]][1];
                        if (space == "clip") {
                            x = x / 32 - 1;
                            y = 1 - y / 16;
                        }
                        vertices += std::string(vertices.empty() ? "" : ", ") + "{\"position\": [" + std::to_string(x) +
                                    ", " + std::to_string(y) + "], \"color\": \"" +
                                    (half == ccw_half ? "#ff4000" : "#00c0ff") + "\"}";
                    }
                }
                objects += std::string(objects.empty() ? "" : ",\n") + "{\"material\": \"color\", \"space\": \"" +
                           space + "\", \"cull\": \"" + modes[column] + "\", \"front_face\": \"" + faces[row] +
                           "\", \"vertices\": [" + vertices + "], \"triangles\": [[0, 1, 2], [3, 4, 5]]}";
            }
        }
        const std::string scene_file = folder + "/cull-" + space + ".json";
        write_file_atomically(scene_file, "{\"passplan_scene\": 1, \"framebuffer\": {\"size\": \"64x32\"},\n"
                                          "\"objects\": [\n" + objects + "]}\n");
        const std::string device_image = shell_quote(folder + "/cull-" + space + "-gl.png");
        const std::string emulator_image = shell_quote(folder + "/cull-" + space + ".png");
        const CommandResult device = run_shell(llvmpipe + "\"$PASSPLAN\" render " + shell_quote(scene_file) +
                                               " --backend gl -q -o " + device_image + " </dev/null");
        ASSERT_EQ(device.exit_status, 0) << device.err;
        const CommandResult emulator =
            run_shell("\"$PASSPLAN\" render " + shell_quote(scene_file) + " -q -o " + emulator_image + " --report " +
                      shell_quote(folder + "/cull-" + space + "-report.json"));
        ASSERT_EQ(emulator.exit_status, 0) << emulator.err;
        EXPECT_EQ(run_shell("cmp " + device_image + " " + emulator_image).exit_status, 0) << space;
        // Eight cells of two halves: none draws both twice, back and front one each twice,
        // front_and_back none.
        const nlohmann::json report =
            nlohmann::json::parse(run_shell("cat " + shell_quote(folder + "/cull-" + space + "-report.json")).out);
        EXPECT_EQ(report["triangles"]["drawn"], 8) << space;
        EXPECT_EQ(report["triangles"]["culled"], 8) << space;
    }
}

// Mipmapping on the device: the levels passplan generates or is given, uploaded with
// glTexImage2D per level, and GL_TEXTURE_MIN_FILTER. One 16×16 square per filter (columns)
// and texel-to-pixel ratio (rows: textures of 8, 16, 32, 64 texels, and 24, 40, 48 for the
// nearest filters), s and t from 0 to 1, NEAREST magnification. Where λ is an integer
// llvmpipe's λ (per 2×2 quad, log2 piecewise linear, exact at powers of two) is passplan's
// and every pixel centre lies on a texel centre of the level read: the device stores the
// emulator's bytes. So it does for NEAREST_MIPMAP_NEAREST at the ratios 1.5, 2.5 and 3,
// whose levels llvmpipe chooses by the exponent of ρ², as passplan does but at λ = k + ½.
// LINEAR minifying at 2:1 and 4:1 is left out: it mixes texels at α = ½, where passplan's
// bilinear rule and llvmpipe's round apart (docs/rasterizer.md).
TEST(GlBackend, RenderSamplesMipmapsAsTheDeviceDoes) {
    const std::string folder = scratch_directory("gl-mipmap");
    const char* filters[] = {"nearest", "linear", "nearest_mipmap_nearest", "linear_mipmap_nearest",
                             "nearest_mipmap_linear", "linear_mipmap_linear"};
    const int sizes[] = {8, 16, 32, 64, 24, 40, 48};
    std::string textures, objects;
    int cells = 0;
    for (int column = 0; column < 6; ++column)
        for (int row = 0; row < 7; ++row) {
            const std::string filter = filters[column];
            const bool power_of_two = row < 4;
            if (!power_of_two && filter != "nearest" && filter != "nearest_mipmap_nearest") continue;
            if (filter == "linear" && sizes[row] > 16) continue;
            const std::string name = "t" + std::to_string(column) + "_" + std::to_string(row);
            const std::string size = std::to_string(sizes[row]) + "x" + std::to_string(sizes[row]);
            textures += std::string(textures.empty() ? "" : ",\n") + "\"" + name + "\": {\"source\": \"noise:" +
                        std::to_string(1 + cells) + "\", \"size\": \"" + size +
                        "\", \"generate_mipmaps\": true, \"min_filter\": \"" + filter + "\"}";
            objects += std::string(objects.empty() ? "" : ",\n") + "{\"material\": \"A\", \"textures\": {\"A\": \"" + name +
                       "\"}, \"rect\": [" + std::to_string(16 * column) + ", " + std::to_string(16 * row) + ", " +
                       std::to_string(16 * column + 16) + ", " + std::to_string(16 * row + 16) + "]}";
            ++cells;
        }
    // Levels given one by one, each a colour: at 4:1 the filters read level 2, blue.
    textures += ",\n\"given\": {\"levels\": [\"noise:99\", \"#ff0000\", \"#0000ff\", \"#00ff00\", \"#ffffff\", \"#000000\", "
                "\"#808080\"], \"size\": \"64x64\", \"min_filter\": \"linear_mipmap_linear\"}";
    objects += ",\n{\"material\": \"A\", \"textures\": {\"A\": \"given\"}, \"rect\": [96, 0, 112, 16]}";
    const std::string scene_file = folder + "/mipmaps.json";
    write_file_atomically(scene_file, "{\"passplan_scene\": 1, \"framebuffer\": {\"size\": \"112x112\", \"depth_bits\": 0},\n"
                                      "\"textures\": {\n" + textures + "},\n\"objects\": [\n" + objects + "]}\n");
    EXPECT_EQ(cells, 6 * 4 + 2 * 3 - 2);
    const std::string device_image = shell_quote(folder + "/mipmaps-gl.png");
    const std::string emulator_image = shell_quote(folder + "/mipmaps.png");
    const CommandResult device =
        run_shell(llvmpipe + "\"$PASSPLAN\" render " + shell_quote(scene_file) + " --backend gl -q -o " + device_image + " </dev/null");
    ASSERT_EQ(device.exit_status, 0) << device.err;
    const CommandResult emulator = run_shell("\"$PASSPLAN\" render " + shell_quote(scene_file) + " -q -o " + emulator_image +
                                             " --report " + shell_quote(folder + "/mipmaps.json.report.json"));
    ASSERT_EQ(emulator.exit_status, 0) << emulator.err;
    EXPECT_EQ(run_shell("cmp " + device_image + " " + emulator_image).exit_status, 0);
    // The emulator's sampling is exact here: every sample is a texel of the level read.
    const nlohmann::json report =
        nlohmann::json::parse(run_shell("cat " + shell_quote(folder + "/mipmaps.json.report.json")).out);
    EXPECT_EQ(report["error"]["max_lsb"], 0.0);
}

// The device's own target: written by `target --from-gl`, read back by every command, and on
// llvmpipe the same capabilities as the built-in mesa-gles11.
TEST(GlBackend, TargetFromGlDescribesTheDeviceAndCompilesAsMesaGles11) {
    const std::string folder = scratch_directory("gl-target");
    const std::string file = shell_quote(folder + "/device.json");
    const CommandResult written = run_shell(llvmpipe + "\"$PASSPLAN\" target --from-gl -o " + file + " </dev/null");
    ASSERT_EQ(written.exit_status, 0) << written.err;
    const nlohmann::json target = nlohmann::json::parse(run_shell("cat " + file).out);
    EXPECT_EQ(target["name"], "gl");
    EXPECT_EQ(target["texture_units"], 8);
    EXPECT_EQ(target["combiner"]["kind"], "combine+crossbar");
    EXPECT_EQ(target["blend"]["equations"], nlohmann::json::parse(R"(["FUNC_ADD", "FUNC_SUBTRACT", "FUNC_REVERSE_SUBTRACT", "MIN", "MAX"])"));
    EXPECT_EQ(target["framebuffer"], nlohmann::json::parse(R"({"format": "rgba8888", "depth_bits": 24, "stencil_bits": 8})"));
    EXPECT_EQ(target["rounding"], "llvmpipe");
    for (const char* expression : {"min(A, B) + max(C, D)", "ABCDEFGH", "A - BC", "dot3(A, B) C"}) {
        const std::string quoted = shell_quote(expression);
        const std::string from_file = run_shell("\"$PASSPLAN\" compile " + quoted + " --target " + file + " --format json").out;
        const std::string from_device =
            run_shell(llvmpipe + "\"$PASSPLAN\" compile " + quoted + " --target gl --format json </dev/null").out;
        std::string builtin = run_shell("\"$PASSPLAN\" compile " + quoted + " --target mesa-gles11 --format json").out;
        EXPECT_EQ(from_file, from_device) << expression;
        nlohmann::json device_plan = nlohmann::json::parse(from_device), builtin_plan = nlohmann::json::parse(builtin);
        device_plan.erase("target");
        builtin_plan.erase("target");
        EXPECT_EQ(device_plan, builtin_plan) << expression;
    }
    const CommandResult bare = run_shell("\"$PASSPLAN\" target </dev/null");
    EXPECT_EQ(bare.exit_status, 2);
    EXPECT_EQ(bare.err, "passplan: error: target: give --from-gl (the device is the only source of a target this command reads)\n");
}

} // namespace
} // namespace passplan::cli
