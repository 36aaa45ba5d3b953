// Input a careless or hostile user gives: invalid UTF-8, sizes beyond memory, image headers
// that claim more than the file holds, plans of endless steps, expressions whose trees are
// exponential. Each ends at once with exit status 2 and a clear, located message, or with
// success where the input is valid, and leaves no file behind.

#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace passplan::cli {
namespace {

using passplan::testing::CommandResult;
using passplan::testing::files_in;
using passplan::testing::run_passplan;
using passplan::testing::run_shell;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

std::string write(const std::string& folder, const std::string& name, const std::string& bytes) {
    const std::string path = folder + "/" + name;
    write_file_atomically(path, bytes);
    return path;
}

// --- invalid UTF-8 and other bytes JSON forbids ---------------------------------------------

TEST(HostileInput, InvalidUtf8InAPlanIsLocatedAndTheRoundTripCaseIsRefused) {
    const std::string folder = scratch_directory("utf8-plan");
    const std::string plan = write(folder, "p.json", "{\"version\":1,\"steps\":[{\"kind\":\"copy\",\"temporary\":\"\xff\"}]}");
    const CommandResult result = run_passplan("run --plan " + shell_quote(plan) + " -s 8x8 -o " + shell_quote(folder + "/out.png"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err, plan + ":1:51: error: invalid UTF-8 in a string (byte 0xff)\n"
                                 "{\"version\":1,\"steps\":[{\"kind\":\"copy\",\"temporary\":\"?\"}]}\n" +
                              std::string(50, ' ') + "^\n");
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"p.json"}));

    const std::string textures = write(folder, "t.json", "{\"version\":1,\"textures\":[\"\xff\",\"\xfe\"]}");
    EXPECT_EQ(run_passplan("run --plan " + shell_quote(textures)).err.substr(textures.size()),
              ":1:27: error: invalid UTF-8 in a string (byte 0xff)\n{\"version\":1,\"textures\":[\"?\",\"?\"]}\n" +
                  std::string(26, ' ') + "^\n");
}

TEST(HostileInput, InvalidUtf8InATargetNameOfAPlan) {
    const std::string folder = scratch_directory("utf8-target");
    const std::string plan = write(folder, "p.json", "{\"version\": 1, \"target\": \"gl\xc3\x28\"}");
    const CommandResult result = run_passplan("run --plan " + shell_quote(plan));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err.substr(plan.size()), ":1:29: error: invalid UTF-8 in a string (byte 0xc3)\n"
                                              "{\"version\": 1, \"target\": \"gl?(\"}\n" +
                                                  std::string(28, ' ') + "^\n");
}

TEST(HostileInput, InvalidUtf8InASceneObjectNameLeavesNoImage) {
    const std::string folder = scratch_directory("utf8-scene");
    const std::string scene = write(folder, "s.json", R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"}, "target": "gles11",
  "textures": {"A": {"source": "noise:1", "size": "8x8"}},
  "objects": [{"name": "q)" "\xed\xa0\x80" R"(", "material": "A", "rect": [0, 0, 8, 8]}]})");
    const CommandResult result =
        run_passplan("render " + shell_quote(scene) + " -o " + shell_quote(folder + "/out.png") + " --report " +
                     shell_quote(folder + "/r.json"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_NE(result.err.find("s.json:3:26: error: invalid UTF-8 in a string (byte 0xed)"), std::string::npos) << result.err;
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"s.json"}));
}

TEST(HostileInput, InvalidUtf8InABenchEntryName) {
    const std::string folder = scratch_directory("utf8-suite");
    const std::string suite = write(folder, "suite.json", "{\"entries\": [{\"name\": \"\\ud800\", \"expression\": \"AB\", "
                                                          "\"bindings\": {\"A\": \"noise:1\", \"B\": \"noise:2\"}}]}");
    const CommandResult result = run_passplan("bench --suite " + shell_quote(suite) + " --size 8x8 --repeat 1 --plot " +
                                              shell_quote(folder + "/plot.svg"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_NE(result.err.find("suite.json:1:24: error: a UTF-16 high surrogate (\\ud800) not followed by a low one in a string"),
              std::string::npos)
        << result.err;
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"suite.json"}));
}

TEST(HostileInput, NulAndOverlongIntegersInAPlan) {
    const std::string folder = scratch_directory("plan-values");
    const std::string nul = write(folder, "nul.json", R"({"version": 1, "target": "a\u0000b"})");
    EXPECT_EQ(run_passplan("run --plan " + shell_quote(nul)).err.substr(nul.size()),
              ":1:28: error: a NUL character (\\u0000) in a string\n{\"version\": 1, \"target\": \"a\\u0000b\"}\n" +
                  std::string(27, ' ') + "^\n");
    const std::string big = write(folder, "big.json", R"({"version": 123456789012345678901234567890})");
    EXPECT_EQ(run_passplan("run --plan " + shell_quote(big)).err.substr(big.size()),
              ":1:13: error: integer 12345678901234567890… out of range (integers have at most 64 bits)\n"
              "{\"version\": 123456789012345678901234567890}\n" + std::string(12, ' ') + "^\n");
}

// --- plans -------------------------------------------------------------------------------------

TEST(HostileInput, APlanOfTenThousandAndOneStepsIsRefusedBeforeItRuns) {
    const std::string folder = scratch_directory("plan-steps");
    std::string steps;
    for (int i = 0; i < 10001; ++i) steps += std::string(i ? "," : "") + R"({"kind": "clear", "color": [0, 0, 0, 0]})";
    const std::string plan = write(folder, "p.json", R"({"version": 1, "steps": [)" + steps + "]}");
    const CommandResult result = run_passplan("run --plan " + shell_quote(plan));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err.substr(0, result.err.find('\n') + 1), plan + ":1:25: error: a plan has at most 10000 steps, not 10001\n");
}

TEST(HostileInput, APlanWithoutAnExpressionRunsWithoutAnErrorMeasure) {
    const std::string folder = scratch_directory("plan-no-expression");
    const std::string plan = write(folder, "p.json", R"({"version": 1, "target": "gles11", "textures": ["A"],
  "steps": [{"kind": "pass", "stages": [{"texture": "A"}]}]})");
    const CommandResult result = run_passplan("run --plan " + shell_quote(plan) + " -b A=noise:1 -s 4x4 --report " +
                                              shell_quote(folder + "/r.json"));
    EXPECT_EQ(result.exit_status, 0) << result.err;
    EXPECT_NE(result.out.find("passplan run: (no expression) on gles11"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("error not measured (the plan has no expression)"), std::string::npos) << result.out;
    EXPECT_NE(run_shell("cat " + shell_quote(folder + "/r.json")).out.find("\"error\": null"), std::string::npos);
}

// --- the scheduler and printer are polynomial -------------------------------------------------

TEST(HostileInput, SumsAndSquaringChainsCompile) {
    std::string sum = "T0";
    for (int i = 1; i < 13; ++i) sum += " + T" + std::to_string(i);
    const CommandResult thirteen = run_passplan("compile " + shell_quote(sum) + " --target gles11");
    EXPECT_EQ(thirteen.exit_status, 0) << thirteen.err;
    EXPECT_NE(thirteen.out.find("7 passes, 0 copies"), std::string::npos);

    std::string chain = "let a0 = A + B;";
    for (int i = 1; i <= 40; ++i)
        chain += " let a" + std::to_string(i) + " = a" + std::to_string(i - 1) + " * a" + std::to_string(i - 1) + ";";
    chain += " out = a40;";
    const CommandResult forty = run_passplan("run " + shell_quote(chain) + " -b A=noise:1 -b B=noise:2 -s 8x8");
    EXPECT_EQ(forty.exit_status, 0) << forty.err;
    EXPECT_NE(forty.out.find("passplan run: let v0 = (A + B); let v1 = (v0 * v0);"), std::string::npos) << forty.out;
}

// --- memory --------------------------------------------------------------------------------

TEST(HostileInput, ASizeBeyondMemoryIsRefusedWithWhatItWouldTake) {
    // 4096 × 4096 = 16 Mi pixels: a framebuffer of 8 bytes per pixel, two 4-byte textures and
    // a band of 16 rows of the references, 128 bytes per pixel.
    const CommandResult run =
        run_shell("PASSPLAN_MEMORY_LIMIT=64M \"$PASSPLAN\" run AB -b A=noise:1 -b B=noise:2 -s 4096x4096 </dev/null");
    EXPECT_EQ(run.exit_status, 2);
    EXPECT_EQ(run.err, "passplan: error: run at 4096x4096 would take about 264.0 MiB (the framebuffer 128.0 MiB, "
                       "2 input textures 128.0 MiB, a band of the references 8.0 MiB), more than the 64.0 MiB "
                       "allowed (PASSPLAN_MEMORY_LIMIT)\n");
    // Without an error to measure only the framebuffer and the textures are held.
    const CommandResult quiet =
        run_shell("PASSPLAN_MEMORY_LIMIT=64M \"$PASSPLAN\" run AB -b A=noise:1 -b B=noise:2 -s 4096x4096 -q </dev/null");
    EXPECT_EQ(quiet.err, "passplan: error: run at 4096x4096 would take about 256.0 MiB (the framebuffer 128.0 MiB, "
                         "2 input textures 128.0 MiB), more than the 64.0 MiB allowed (PASSPLAN_MEMORY_LIMIT)\n");

    // analyze and bench hold both references whole: 64 + 64 bytes per pixel more.
    const std::map<std::string, std::string> expected = {
        {"run AB", "run at 16384x16384 would take about 4.0 GiB (the framebuffer 2.0 GiB, 2 input textures 2.0 GiB, a "
                   "band of the references 8.0 MiB)"},
        {"analyze AB", "analyze at 16384x16384 would take about 48.0 GiB (the framebuffer 2.0 GiB, 2 input textures "
                       "2.0 GiB, the exact and clamped references 32.0 GiB, the replay's framebuffer 2.0 GiB, the error "
                       "image and heat map 10.0 GiB)"},
        {"bench --quick", "bench at 16384x16384 would take about 45.0 GiB (9 input textures 9.0 GiB, the largest run "
                          "with its references 36.0 GiB)"}};
    for (const auto& [command, message] : expected) {
        const CommandResult result =
            run_shell("PASSPLAN_MEMORY_LIMIT=1G \"$PASSPLAN\" " + command + " --size 16384x16384 </dev/null");
        EXPECT_EQ(result.exit_status, 2) << command;
        EXPECT_EQ(result.err, "passplan: error: " + message + ", more than the 1.0 GiB allowed (PASSPLAN_MEMORY_LIMIT)\n")
            << command;
    }
    EXPECT_EQ(run_shell("PASSPLAN_MEMORY_LIMIT=lots \"$PASSPLAN\" run AB </dev/null").err,
              "passplan: error: PASSPLAN_MEMORY_LIMIT must be a number of bytes, with an optional K, M, G or T suffix "
              "(got 'lots')\n");
}

TEST(HostileInput, ASceneOfEightHugeTexturesIsRefusedBeforeAnyIsMade) {
    const std::string folder = scratch_directory("huge-scene");
    std::string textures;
    for (int i = 0; i < 8; ++i)
        textures += std::string(i ? ", " : "") + "\"T" + std::to_string(i) + "\": {\"source\": \"noise:" + std::to_string(i) +
                    "\", \"size\": \"16384x16384\"}";
    const std::string scene = write(folder, "s.json", R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"}, "target": "gles11",
  "textures": {)" + textures + R"(}, "objects": [{"name": "q", "material": "T0 * T1", "rect": [0, 0, 8, 8]}]})");
    const CommandResult result = run_shell("PASSPLAN_MEMORY_LIMIT=4G \"$PASSPLAN\" render " + shell_quote(scene) + " -o " +
                                           shell_quote(folder + "/out.png") + " </dev/null");
    EXPECT_EQ(result.exit_status, 2);
    // The framebuffer: 8 × 8 pixels of four 16-bit codes and a 24-bit depth (no stencil).
    EXPECT_EQ(result.err, "passplan: error: rendering " + scene +
                              " would take about 8.0 GiB (8 textures 8.0 GiB, the framebuffer 768 bytes, the output image "
                              "512 bytes), more than the 4.0 GiB allowed (PASSPLAN_MEMORY_LIMIT)\n");
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"s.json"}));
}

TEST(HostileInput, AComposedSceneCountsItsScratchBufferAndTemporaries) {
    // The multipass glass: its pane is composed (a 64 × 64 scratch buffer and its texture,
    // 12 bytes a pixel) and its floor copies to one temporary (4 bytes a pixel).
    const std::string scene = std::string(PASSPLAN_SOURCE_DIR) + "/examples/scenes/multipass_glass.json";
    const std::string folder = scratch_directory("composed-memory");
    const CommandResult result = run_shell("PASSPLAN_MEMORY_LIMIT=150K \"$PASSPLAN\" render " + shell_quote(scene) +
                                           " -o " + shell_quote(folder + "/out.png") + " </dev/null");
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err, "passplan: error: rendering " + scene +
                              " would take about 203.0 KiB (8 textures 59.0 KiB, the framebuffer 48.0 KiB, the output "
                              "image 32.0 KiB, the scratch buffer 48.0 KiB, 1 temporary 16.0 KiB), more than the 150.0 "
                              "KiB allowed (PASSPLAN_MEMORY_LIMIT)\n");
    EXPECT_TRUE(files_in(folder).empty());
}

// --- image headers ---------------------------------------------------------------------------

// A 69-byte PNG that claims 16384 × 16384 RGBA16, and a 21-byte PGM header that claims as
// much: refused on the header, before any pixel is allocated.
TEST(HostileInput, ImageHeadersAreComparedWithTheSizeBeforePixelsAreRead) {
    const std::string folder = scratch_directory("image-headers");
    const std::string png = write(folder, "big.png", std::string(
        "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52"
        "\x00\x00\x40\x00\x00\x00\x40\x00\x10\x06\x00\x00\x00\xf9\x58\xcc"
        "\xc7\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\x60\xa0\x0c\x00"
        "\x00\x00\x40\x00\x01\xb7\x34\x7c\xef\x00\x00\x00\x00\x49\x45\x4e"
        "\x44\xae\x42\x60\x82",
        69));
    const CommandResult from_png = run_passplan("run AB -b A=" + shell_quote(png) + " -b B=noise:1 -s 8x8");
    EXPECT_EQ(from_png.exit_status, 2);
    EXPECT_EQ(from_png.err, "--bind:1:3: error: binding 'A': image " + png + " is 16384x16384, but --size is 8x8\nA=" + png +
                                "\n  ^\n");
    const std::string pgm = write(folder, "big.pgm", "P5 16384 16384 65535\n");
    const CommandResult from_pgm = run_passplan("run AB -b A=" + shell_quote(pgm) + " -b B=noise:1 -s 8x8");
    EXPECT_EQ(from_pgm.err, "--bind:1:3: error: binding 'A': image " + pgm + " is 16384x16384, but --size is 8x8\nA=" + pgm +
                                "\n  ^\n");
}

// libpng's own "libpng error: …" line never reaches the terminal, and the reason is one line.
TEST(HostileInput, ACorruptPngIsOneMessageInPassplansWords) {
    const std::string folder = scratch_directory("corrupt-png");
    const std::string good = folder + "/good.png";
    ASSERT_EQ(run_passplan("run AB -b A=noise:1 -b B=noise:2 -s 8x8 -q -o " + shell_quote(good)).exit_status, 0);
    const std::string cut = folder + "/cut.png";
    ASSERT_EQ(run_shell("head -c 100 " + shell_quote(good) + " > " + shell_quote(cut)).exit_status, 0);
    const CommandResult result = run_passplan("run AB -b A=" + shell_quote(cut) + " -b B=noise:1 -s 8x8");
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err, "--bind:1:3: error: binding 'A': " + cut +
                              ": cannot read image: not a valid PNG file (Read error: hit end of file)\nA=" + cut + "\n  ^\n");
}

} // namespace
} // namespace passplan::cli
