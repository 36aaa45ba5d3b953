// `--backend gl`: the same image and report as the emulator, from the real GL ES 1.1 device.

#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace passplan::cli {
namespace {

using passplan::testing::CommandResult;
using passplan::testing::run_shell;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

const std::string llvmpipe = "GALLIUM_DRIVER=llvmpipe LIBGL_ALWAYS_SOFTWARE=1 ";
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

} // namespace
} // namespace passplan::cli
