// passplan compile: the listing, JSON and C forms of `AB + CD` on gles11, files written
// atomically, and the exit status and message of bad input.

#include "compiler/plan.hpp"
#include "compiler/plan_json.hpp"
#include "support/input_file.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace passplan::cli {
namespace {

using passplan::testing::run_passplan;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);) lines.push_back(line);
    return lines;
}

// The lines of `listing` from the one that equals `first` up to the next blank line.
std::vector<std::string> block_starting(const std::string& listing, const std::string& first) {
    std::vector<std::string> block;
    bool inside = false;
    for (const std::string& line : lines_of(listing)) {
        if (line == first) inside = true;
        if (!inside) continue;
        if (line.empty()) break;
        block.push_back(line);
    }
    return block;
}

TEST(CompileCommand, AbPlusCdOnGles11IsTwoPassesJoinedByOneOne) {
    auto result = run_passplan("compile 'AB + CD' --target gles11");
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.err, "");
    const std::string& listing = result.out;
    EXPECT_EQ(listing.rfind("expression    out = ((A * B) + (C * D));\n", 0), 0u) << listing;
    EXPECT_NE(listing.find("\ninputs        A, B, C, D\n"), std::string::npos) << listing;

    int passes = 0;
    for (const std::string& line : lines_of(listing))
        if (line.rfind("pass ", 0) == 0) ++passes;
    EXPECT_EQ(passes, 2);
    EXPECT_EQ(block_starting(listing, "pass 1 → framebuffer"),
              (std::vector<std::string>{"pass 1 → framebuffer", "  unit 0      A  rgba   REPLACE(TEXTURE)",
                                        "  unit 1      B  rgba   MODULATE(PREVIOUS, TEXTURE)",
                                        "  result      (A * B)"}));
    EXPECT_EQ(block_starting(listing, "pass 2 → framebuffer"),
              (std::vector<std::string>{"pass 2 → framebuffer", "  unit 0      C  rgba   REPLACE(TEXTURE)",
                                        "  unit 1      D  rgba   MODULATE(PREVIOUS, TEXTURE)",
                                        "  blend       src·ONE + dst·ONE", "  result      ((A * B) + (C * D))"}));
    EXPECT_EQ(lines_of(listing).back(), "2 passes, 0 copies, 4 stages, 1 sync point");
}

TEST(CompileCommand, JsonIsThePlanWithTwoPassesAndAnAdditiveSecondBlend) {
    auto result = run_passplan("compile 'AB + CD' --target gles11 --format json");
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const plan::Plan plan = plan::load_plan(result.out, "stdout");
    EXPECT_EQ(plan.target, "gles11");
    EXPECT_EQ(plan.textures, (std::vector<std::string>{"A", "B", "C", "D"}));
    ASSERT_EQ(plan.steps.size(), 2u);
    const auto& first = std::get<plan::Pass>(plan.steps[0]);
    const auto& second = std::get<plan::Pass>(plan.steps[1]);
    EXPECT_FALSE(first.blend.enabled);
    EXPECT_TRUE(second.blend.enabled);
    EXPECT_EQ(second.blend.source_rgb, BlendFactor::One);
    EXPECT_EQ(second.blend.destination_rgb, BlendFactor::One);
    EXPECT_EQ(second.blend.equation_rgb, BlendEquation::Add);
    // The JSON writer is canonical: the same plan gives the same text.
    EXPECT_EQ(plan::plan_to_json(plan), result.out);
}

TEST(CompileCommand, OutputFileHoldsWhatStandardOutputWould) {
    const std::string folder = scratch_directory("compile-output");
    auto to_stdout = run_passplan("compile 'AB + CD' --format json");
    auto to_file = run_passplan("compile 'AB + CD' --format json -o " + shell_quote(folder + "/plan.json"));
    ASSERT_EQ(to_file.exit_status, 0) << to_file.err;
    EXPECT_EQ(to_file.out, "");
    EXPECT_EQ(read_file(folder + "/plan.json"), to_stdout.out);
}

TEST(CompileCommand, CSourceSetsTheCombinersAndTheAdditiveBlend) {
    auto result = run_passplan("compile 'AB + CD' --target gles11 --format c");
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const std::string& source = result.out;
    EXPECT_NE(source.find("#include <GLES/gl.h>\n"), std::string::npos);
    EXPECT_NE(source.find("glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);"), std::string::npos);
    EXPECT_NE(source.find("glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_MODULATE);"), std::string::npos);
    EXPECT_NE(source.find("glBlendFunc(GL_ONE, GL_ONE);"), std::string::npos) << source;
    EXPECT_NE(source.find("glEnable(GL_BLEND);"), std::string::npos) << source;
    // Only the second pass blends.
    EXPECT_LT(source.find("/* pass 1 -> framebuffer"), source.find("/* pass 2 -> framebuffer"));
    EXPECT_GT(source.find("glBlendFunc(GL_ONE, GL_ONE);"), source.find("/* pass 2 -> framebuffer"));
}

TEST(CompileCommand, JavaBuildsTheM3gObjectsInAClassNamedAfterTheFile) {
    const std::string folder = scratch_directory("compile-java");
    auto result = run_passplan("compile ABC --target m3g --format java -o " + shell_quote(folder + "/Effect.java"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const std::string source = read_file(folder + "/Effect.java");
    EXPECT_NE(source.find("public final class Effect {"), std::string::npos) << source;
    EXPECT_NE(source.find("public static Step[] steps(Image2D A, Image2D B, Image2D C)"), std::string::npos) << source;
    EXPECT_NE(source.find("compositing.setBlending(CompositingMode.MODULATE);"), std::string::npos) << source;
    auto to_stdout = run_passplan("compile ABC --target m3g --format java");
    EXPECT_NE(to_stdout.out.find("public final class PassplanPlan {"), std::string::npos);
    // GL ES 1.1's plan of AB + CD combines: no M3G class, exit 2, no file.
    auto refused = run_passplan("compile 'AB + CD' --target gles11 --format java -o " + shell_quote(folder + "/Sum.java"));
    EXPECT_EQ(refused.exit_status, 2);
    EXPECT_EQ(refused.err, "passplan: error: step 1 combines unit 0 with GL_COMBINE, which M3G's Texture2D has not; the M3G "
                           "emitter writes M3G 1.1 calls\n");
    EXPECT_FALSE(std::filesystem::exists(folder + "/Sum.java"));
}

TEST(CompileCommand, BadInputExitsTwoWithTheMessageAndNoFile) {
    const std::string folder = scratch_directory("compile-errors");
    const std::string out = " -o " + shell_quote(folder + "/out.txt");
    struct Case {
        std::string arguments;
        std::string message;
    };
    const Case cases[] = {
        {"compile 'A +'", "<expr>:1:4: error: expected an operand after '+'\nA +\n   ^\n"},
        {"compile 'AB' --target nosuch",
         "passplan: error: unknown target 'nosuch' (built-in targets: gl11, gl13, gl14, gles11, gles11-ext, m3g, mesa-gles11; or give a "
         "file ending in .json)\n"},
        {"compile", "passplan: error: no expression given (pass one, or -f FILE)\n"},
        {"compile 'AB' --bogus",
         "passplan: The following argument was not expected: --bogus\nRun 'passplan --help' for the commands and "
         "their flags.\n"},
    };
    for (const Case& test : cases) {
        auto result = run_passplan(test.arguments + out);
        EXPECT_EQ(result.exit_status, 2) << test.arguments;
        EXPECT_EQ(result.out, "") << test.arguments;
        EXPECT_EQ(result.err, test.message) << test.arguments;
        EXPECT_TRUE(std::filesystem::is_empty(folder)) << test.arguments;
    }
    auto format = run_passplan("compile 'AB' --format yaml" + out);
    EXPECT_EQ(format.exit_status, 2);
    EXPECT_EQ(format.err, "passplan: --format: yaml not in {text,json,c,java}\n"
                          "Run 'passplan --help' for the commands and their flags.\n");
    EXPECT_TRUE(std::filesystem::is_empty(folder));
}

} // namespace
} // namespace passplan::cli
