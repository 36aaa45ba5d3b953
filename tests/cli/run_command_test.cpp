// passplan run: the image it writes (exact values over all 65,536 pairs), the report in its
// three forms, plans loaded from files, tile-size invariance, every rounding model, and the
// exit status, message and absence of output files for every bad input.

#include "runtime/image_io.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace passplan::cli {
namespace {

using passplan::testing::run_passplan;
using passplan::testing::files_in;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

const std::string gradient_pairs = " --bind A=gradient:x --bind B=gradient:y --size 256x256";

// round(a·b/255) for codes: a product of two 8-bit values never ties.
int modulate(int a, int b) { return (a * b + 127) / 255; }


// Checks every channel of every pixel of a 256×256 gradient-pairs image against expected(a, b).
template <class Expected> void expect_every_pair(const std::string& image_path, Expected expected) {
    runtime::Texture image = runtime::read_image_file(image_path);
    ASSERT_EQ(image.width, 256);
    ASSERT_EQ(image.height, 256);
    int wrong = 0;
    for (int b = 0; b < 256; ++b)
        for (int a = 0; a < 256; ++a)
            for (int channel = 0; channel < 4; ++channel) {
                const int value = image.at(a, b)[std::size_t(channel)];
                if (value != expected(a, b) && ++wrong <= 5)
                    ADD_FAILURE() << "a=" << a << " b=" << b << " channel " << channel << ": " << value << ", expected "
                                  << expected(a, b);
            }
    EXPECT_EQ(wrong, 0);
}

TEST(RunCommand, AbWritesTheRoundedProductOfEveryPair) {
    const std::string folder = scratch_directory("run-ab");
    const std::string out = folder + "/out.png";
    auto result = run_passplan("run 'AB'" + gradient_pairs + " -o " + shell_quote(out));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.err, "");
    EXPECT_EQ(result.out.rfind("passplan run: out = (A * B); on gles11 (exact, rgba8888): 1 passes, 0 copies, 256x256 in ",
                               0),
              0u)
        << result.out;
    EXPECT_NE(result.out.find("; error max 0.498039 LSB, rms 0.286703 LSB; wrote " + out + "\n"), std::string::npos)
        << result.out;
    expect_every_pair(out, modulate);
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"out.png"}));
}

TEST(RunCommand, JsonReportHasTheDocumentedFieldsWithTheirValues) {
    const std::string folder = scratch_directory("run-report-json");
    const std::string report_path = folder + "/r.json";
    auto result = run_passplan("run 'AB'" + gradient_pairs + " -q --report " + shell_quote(report_path));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.out, "");
    const auto report = nlohmann::json::parse(read_file(report_path));

    // The exact figures of round(a·b/255) over all pairs, every channel alike.
    double sum = 0, sum_squares = 0;
    for (int b = 0; b < 256; ++b)
        for (int a = 0; a < 256; ++a) {
            const double error = std::abs(modulate(a, b) - a * b / 255.0);
            sum += error;
            sum_squares += error * error;
        }
    const double mean = sum / 65536, mean_square = sum_squares / 65536;

    EXPECT_EQ(report.at("command"), "run");
    EXPECT_EQ(report.at("expression"), "out = (A * B);");
    EXPECT_EQ(report.at("target"), "gles11");
    EXPECT_EQ(report.at("rounding"), "exact");
    EXPECT_EQ(report.at("framebuffer"), "rgba8888");
    EXPECT_EQ(report.at("passes"), 1);
    const auto& error = report.at("error");
    EXPECT_NEAR(error.at("max_lsb").get<double>(), 127.0 / 255.0, 1e-9);
    EXPECT_LE(error.at("max_lsb").get<double>(), 0.5);
    EXPECT_NEAR(error.at("mean_lsb").get<double>(), mean, 1e-9);
    EXPECT_NEAR(error.at("rms_lsb").get<double>(), std::sqrt(mean_square), 1e-9);
    EXPECT_NEAR(error.at("psnr_db").get<double>(), 10 * std::log10(255.0 * 255.0 / mean_square), 1e-6);
    EXPECT_EQ(error.at("saturated_pixels"), 0);
    EXPECT_NEAR(error.at("rounding_max_lsb").get<double>(), 127.0 / 255.0, 1e-9);
    EXPECT_EQ(error.at("saturation_max_lsb").get<double>(), 0.0);
    const auto& timing = report.at("timing");
    ASSERT_TRUE(timing.at("execute_ms").is_number());
    EXPECT_GE(timing.at("execute_ms").get<double>(), 0.0);
    EXPECT_LT(timing.at("execute_ms").get<double>(), 60000.0);
}

TEST(RunCommand, TheDoneCommandWritesImageAndReport) {
    const std::string folder = scratch_directory("run-ab-cd");
    auto result = run_passplan("run 'AB + CD' --target gles11 --bind A=gradient:x --bind B=gradient:y --bind C=checker:8 "
                               "--bind D=noise:1 --size 256x256 -o " +
                               shell_quote(folder + "/out.png") + " --report " + shell_quote(folder + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(folder + "/r.json"));
    EXPECT_EQ(report.at("passes"), 2);
    EXPECT_EQ(report.at("copies"), 0);
    EXPECT_EQ(report.at("sync_points"), 1); // the read-back
    // 256 rows in bands of 64 (the default), every band through both passes.
    EXPECT_EQ(report.at("counters").at("tiles"), 4);
    EXPECT_GE(report.at("timing").at("threads").get<int>(), 1);
    // C is 0 or 255, so C·D is exact and blending adds codes: all the error is A·B's rounding,
    // at most 127/255 LSB (a·b mod 255 = 127 or 128), which the squares where C = 0 reach.
    EXPECT_NEAR(report.at("error").at("max_lsb").get<double>(), 127.0 / 255.0, 1e-9);
    EXPECT_EQ(report.at("error").at("saturation_max_lsb").get<double>(), 0.0);
    EXPECT_EQ(report.at("counters").at("passes_run"), 2);
    EXPECT_EQ(report.at("counters").at("fragments"), 2 * 65536);
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"out.png", "r.json"}));

    // Per pass: A·B's rounding after pass 1 (every pair: 127/255 at most, reached), and the
    // same after pass 2, whose blend of exact codes adds none; the last equals the total.
    const auto& per_pass = report.at("per_pass");
    ASSERT_EQ(per_pass.size(), 2u);
    EXPECT_EQ(per_pass[0].at("result"), "(A * B)");
    EXPECT_EQ(per_pass[0].at("blend"), false);
    EXPECT_NEAR(per_pass[0].at("rounding_max_lsb").get<double>(), 127.0 / 255.0, 1e-9);
    EXPECT_EQ(per_pass[1].at("result"), "((A * B) + (C * D))");
    EXPECT_EQ(per_pass[1].at("blend"), true);
    EXPECT_EQ(per_pass[1].at("rounding_max_lsb").get<double>(), report.at("error").at("rounding_max_lsb").get<double>());
    EXPECT_EQ(per_pass[1].at("rounding_rms_lsb").get<double>(), report.at("error").at("rms_lsb").get<double>());
}

TEST(RunCommand, ACopyToATemporaryIsASyncPoint) {
    // dot3(A + B, N) on gles11 spills A + B to a temporary: one copy, then the read-back.
    const std::string folder = scratch_directory("run-sync");
    auto result = run_passplan("run 'dot3(A + B, N)' -q --bind A=gradient:x --bind B=gradient:y --bind N=noise:2 "
                               "--size 64x64 --report " + shell_quote(folder + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(folder + "/r.json"));
    EXPECT_EQ(report.at("copies"), 1);
    EXPECT_EQ(report.at("sync_points"), 2);
    EXPECT_EQ(report.at("counters").at("copies"), 1);
}

TEST(RunCommand, HtmlAndTextReportsShowTheSameFields) {
    const std::string folder = scratch_directory("run-report-forms");
    auto html = run_passplan("run 'AB'" + gradient_pairs + " -q --report " + shell_quote(folder + "/r.html"));
    ASSERT_EQ(html.exit_status, 0) << html.err;
    const std::string page = read_file(folder + "/r.html");
    EXPECT_EQ(page.rfind("<!DOCTYPE html>\n", 0), 0u);
    EXPECT_NE(page.find("<title>passplan run: out = (A * B);</title>"), std::string::npos);
    EXPECT_NE(page.find("<th>max_lsb</th><td>0.498039216</td>"), std::string::npos);
    EXPECT_NE(page.find("<th>saturated_pixels</th><td>0</td>"), std::string::npos);
    EXPECT_NE(page.find("</html>"), std::string::npos);

    auto text = run_passplan("run 'AB'" + gradient_pairs + " -q --report " + shell_quote(folder + "/r.txt"));
    ASSERT_EQ(text.exit_status, 0) << text.err;
    const std::string lines = read_file(folder + "/r.txt");
    EXPECT_EQ(lines.rfind("passplan run: out = (A * B);\n", 0), 0u);
    for (const char* line : {"\npasses: 1\n", "\nerror.max_lsb: 0.498039216\n", "\nerror.saturated_pixels: 0\n",
                             "\nerror.rounding_max_lsb: 0.498039216\n", "\nerror.saturation_max_lsb: 0.0\n",
                             "\ntiming.execute_ms: "})
        EXPECT_NE(lines.find(line), std::string::npos) << line;
    EXPECT_EQ(lines.find('<'), std::string::npos);
}

TEST(RunCommand, PlanFromCompileGivesTheSameImageBytes) {
    const std::string folder = scratch_directory("run-plan");
    const std::string bindings = " --bind A=gradient:x --bind B=noise:3 --bind C=checker:5 --bind D=gradient:y --size 256x256";
    auto compiled = run_passplan("compile 'AB + CD' --target gles11 --format json -o " + shell_quote(folder + "/plan.json"));
    ASSERT_EQ(compiled.exit_status, 0) << compiled.err;
    auto direct = run_passplan("run 'AB + CD' -q" + bindings + " -o " + shell_quote(folder + "/direct.png"));
    ASSERT_EQ(direct.exit_status, 0) << direct.err;
    auto loaded = run_passplan("run --plan " + shell_quote(folder + "/plan.json") + " -q" + bindings + " -o " +
                               shell_quote(folder + "/loaded.png"));
    ASSERT_EQ(loaded.exit_status, 0) << loaded.err;
    const std::string direct_bytes = read_file(folder + "/direct.png");
    ASSERT_FALSE(direct_bytes.empty());
    EXPECT_EQ(read_file(folder + "/loaded.png"), direct_bytes);
    EXPECT_EQ(runtime::read_image_file(folder + "/loaded.png").texels,
              runtime::read_image_file(folder + "/direct.png").texels);
}

// The golden fogged plan: A*B fogged towards a colour, C*D added fogged towards black, is the
// expression fogged once; with A·B + C·D ≤ 1 its error is the roundings' alone (two products,
// two fog blends: below 2 LSB).
TEST(RunCommand, AFoggedPlanIsMeasuredAgainstItsExpressionFoggedOnce) {
    const std::string folder = scratch_directory("run-fog");
    const std::string plan = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/plans/fog_gles11.json";
    auto result = run_passplan("run --plan " + shell_quote(plan) +
                               " -q --bind A=gradient:x --bind B=const:0.5,0.5,0.5 --bind C=gradient:y --bind "
                               "D=const:0.5,0.5,0.5 --bind fog_coordinate=gradient:x --size 64x64 --report " +
                               shell_quote(folder + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(folder + "/r.json"));
    const double max_lsb = report["error"]["max_lsb"].get<double>();
    EXPECT_GT(max_lsb, 0.0);
    EXPECT_LT(max_lsb, 2.0);
    // Without the fog coordinate it does not run.
    auto unbound = run_passplan("run --plan " + shell_quote(plan) +
                                " -q --bind A=gradient:x --bind B=gradient:y --bind C=checker:8 --bind D=noise:1");
    EXPECT_EQ(unbound.exit_status, 2);
    EXPECT_EQ(unbound.err, "passplan: error: no binding for the fog coordinate (use --bind fog_coordinate=SPEC)\n");
}

TEST(RunCommand, EveryTileSizeAndThreadCountGivesTheSameBytes) {
    const std::string folder = scratch_directory("run-tiles");
    std::string expected;
    const std::pair<int, int> layouts[] = {{64, 1}, {1, 2}, {7, 3}, {4096, 1}, {16, 8}};
    for (const auto& [tile_size, threads] : layouts) {
        const std::string out = folder + "/tile" + std::to_string(tile_size) + "_" + std::to_string(threads) + ".png";
        auto result = run_passplan("run 'AB + CD' -q --bind A=gradient:x --bind B=noise:9 --bind C=checker:3 --bind "
                                   "D=gradient:y --size 200x150 --tile-size " +
                                   std::to_string(tile_size) + " --threads " + std::to_string(threads) + " -o " +
                                   shell_quote(out));
        ASSERT_EQ(result.exit_status, 0) << result.err;
        const std::string bytes = read_file(out);
        if (expected.empty()) expected = bytes;
        EXPECT_EQ(bytes, expected) << "tile size " << tile_size << ", threads " << threads;
    }
    for (const char* threads : {"0", "257", "-1", "two"}) {
        auto bad = run_passplan("run 'AB'" + gradient_pairs + " --threads " + threads + " -o " +
                                shell_quote(folder + "/bad.png"));
        EXPECT_EQ(bad.exit_status, 2) << threads;
        EXPECT_EQ(bad.err, "passplan: error: --threads must be a whole number from 1 to 256 (got '" + std::string(threads) + "')\n")
            << threads;
        EXPECT_FALSE(std::filesystem::exists(folder + "/bad.png"));
    }
    auto zero = run_passplan("run 'AB'" + gradient_pairs + " --tile-size 0 -o " + shell_quote(folder + "/zero.png"));
    EXPECT_EQ(zero.exit_status, 2);
    EXPECT_EQ(zero.err, "passplan: --tile-size: Value 0 not in range 1 to 4096\n"
                        "Run 'passplan --help' for the commands and their flags.\n");
    EXPECT_FALSE(std::filesystem::exists(folder + "/zero.png"));
}

TEST(RunCommand, EveryRoundingModelRunsWithItsOwnProduct) {
    // AB on gles11 is REPLACE(A) then MODULATE(PREVIOUS = A, TEXTURE = B): one product a·b.
    struct Model {
        const char* name;
        int (*product)(int, int);
    };
    const Model models[] = {
        {"exact", [](int a, int b) { return modulate(a, b); }},
        {"llvmpipe", [](int a, int b) { return modulate(a, b); }}, // texture stages round like exact
        {"truncate", [](int a, int b) { return a * b / 255; }},
        {"swrast", [](int a, int b) { return (a * (b + 1)) >> 8; }},
    };
    const std::string folder = scratch_directory("run-rounding");
    for (const Model& model : models) {
        SCOPED_TRACE(model.name);
        const std::string out = folder + "/" + model.name + ".png", report = folder + "/" + model.name + ".json";
        auto result = run_passplan("run 'AB'" + gradient_pairs + " -q --rounding " + model.name + " -o " +
                                   shell_quote(out) + " --report " + shell_quote(report));
        ASSERT_EQ(result.exit_status, 0) << result.err;
        expect_every_pair(out, model.product);
        const auto json = nlohmann::json::parse(read_file(report));
        EXPECT_EQ(json.at("rounding"), model.name);
        // Every model's product lies within one LSB of the real a·b/255.
        EXPECT_LT(json.at("error").at("max_lsb").get<double>(), 1.0);
    }
}

// --- bad input: exit status 2, the message on stderr, nothing on stdout, no file written.

struct FailedRun {
    int exit_status;
    std::string out;
    std::string err;
    std::set<std::string> files; // what the scratch folder holds afterwards
};

// Runs `arguments` with -o out.png --report r.json inside a fresh folder.
FailedRun run_failing(const std::string& folder, const std::string& arguments) {
    auto result = run_passplan(arguments + " -o " + shell_quote(folder + "/out.png") + " --report " +
                               shell_quote(folder + "/r.json"));
    return {result.exit_status, result.out, result.err, files_in(folder)};
}

void expect_failure(const FailedRun& run, const std::string& message, const std::set<std::string>& files = {}) {
    EXPECT_EQ(run.exit_status, 2);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err, message);
    EXPECT_EQ(run.files, files) << "no output file may be left behind";
}

TEST(RunCommandErrors, MissingBinding) {
    const std::string folder = scratch_directory("run-error-binding");
    expect_failure(run_failing(folder, "run 'AB' --bind A=gradient:x"),
                   "passplan: error: no binding for texture 'B' (use --bind B=SPEC)\n");
}

TEST(RunCommandErrors, UnreadableImage) {
    const std::string folder = scratch_directory("run-error-unreadable");
    expect_failure(run_failing(folder, "run 'AB' --bind A=/nonexistent.png --bind B=gradient:y"),
                   "--bind:1:3: error: binding 'A': no such file '/nonexistent.png'\n"
                   "A=/nonexistent.png\n"
                   "  ^\n");
}

TEST(RunCommandErrors, ImageOfAnotherSize) {
    const std::string folder = scratch_directory("run-error-size-mismatch");
    const std::string small = folder + "/small.png";
    runtime::write_image_file(small, 16, 8, std::vector<plan::Rgba8>(16 * 8, plan::Rgba8{1, 2, 3, 255}));
    expect_failure(run_failing(folder, "run 'AB' --bind A=" + shell_quote(small) + " --bind B=gradient:y"),
                   "--bind:1:3: error: binding 'A': image " + small + " is 16x8, but --size is 256x256\n"
                   "A=" + small + "\n"
                   "  ^\n",
                   {"small.png"});
}

TEST(RunCommandErrors, UnknownTarget) {
    const std::string folder = scratch_directory("run-error-target");
    expect_failure(run_failing(folder, "run 'AB'" + gradient_pairs + " --target gles99"),
                   "passplan: error: unknown target 'gles99' (built-in targets: gl11, gl13, gl14, gles11, "
                   "gles11-ext, m3g, mesa-gles11; or give a file ending in .json)\n");
}

TEST(RunCommandErrors, UnknownFramebufferFormat) {
    const std::string folder = scratch_directory("run-error-framebuffer");
    expect_failure(run_failing(folder, "run 'AB'" + gradient_pairs + " --framebuffer rgb999"),
                   "passplan: error: unknown framebuffer format 'rgb999' (use rgba8888, rgb888, rgb565, rgba4444, "
                   "rgba5551, l8, a8, rgba16, float32)\n");
}

TEST(RunCommandErrors, UnknownRoundingModel) {
    const std::string folder = scratch_directory("run-error-rounding");
    expect_failure(run_failing(folder, "run 'AB'" + gradient_pairs + " --rounding nearest"),
                   "passplan: error: unknown rounding model 'nearest' (use exact, llvmpipe, truncate, swrast or softpipe)\n");
}

TEST(RunCommandErrors, BadSize) {
    const std::string folder = scratch_directory("run-error-size");
    expect_failure(run_failing(folder, "run 'AB' --bind A=gradient:x --bind B=gradient:y --size 256by256"),
                   "--size:1:1: error: expected WxH, such as 256x256\n"
                   "256by256\n"
                   "^\n");
    expect_failure(run_failing(folder, "run 'AB' --bind A=gradient:x --bind B=gradient:y --size 0x3"),
                   "--size:1:1: error: width and height must be between 1 and 16384\n"
                   "0x3\n"
                   "^\n");
}

TEST(RunCommandErrors, UnknownFlag) {
    const std::string folder = scratch_directory("run-error-flag");
    expect_failure(run_failing(folder, "run 'AB'" + gradient_pairs + " --bogus"),
                   "passplan: The following argument was not expected: --bogus\n"
                   "Run 'passplan --help' for the commands and their flags.\n");
}

TEST(RunCommandErrors, MissingExpression) {
    const std::string folder = scratch_directory("run-error-expression");
    expect_failure(run_failing(folder, "run" + gradient_pairs),
                   "passplan: error: no expression given (pass one, or -f FILE)\n");
}

TEST(RunCommandErrors, BadExpression) {
    const std::string folder = scratch_directory("run-error-parse");
    expect_failure(run_failing(folder, "run 'A +'" + gradient_pairs),
                   "<expr>:1:4: error: expected an operand after '+'\n"
                   "A +\n"
                   "   ^\n");
}

TEST(RunCommandErrors, BadPlanFile) {
    const std::string folder = scratch_directory("run-error-plan");
    const std::string plan = folder + "/bad.json";
    write_file_atomically(plan, "{\"version\": 1, \"steps\": [{\"kind\": \"pass\", \"blend\": 3}]}\n");
    expect_failure(run_failing(folder, "run --plan " + shell_quote(plan) + gradient_pairs),
                   plan + ":1:52: error: the blend state must be a JSON object, not an integer\n"
                          "{\"version\": 1, \"steps\": [{\"kind\": \"pass\", \"blend\": 3}]}\n"
                          "                                                   ^\n",
                   {"bad.json"});

    write_file_atomically(plan, "not json\n");
    expect_failure(run_failing(folder, "run --plan " + shell_quote(plan) + gradient_pairs),
                   plan + ":1:1: error: expected a value\n"
                          "not json\n"
                          "^\n",
                   {"bad.json"});

    const std::string absent = folder + "/absent.json";
    expect_failure(run_failing(folder, "run --plan " + shell_quote(absent) + gradient_pairs),
                   "passplan: error: " + absent + ": no such file\n", {"bad.json"});
}

TEST(RunCommandErrors, ExpressionAndPlanTogether) {
    const std::string folder = scratch_directory("run-error-both");
    auto compiled = run_passplan("compile 'AB' --format json -o " + shell_quote(folder + "/plan.json"));
    ASSERT_EQ(compiled.exit_status, 0) << compiled.err;
    expect_failure(run_failing(folder, "run 'AB' --plan " + shell_quote(folder + "/plan.json") + gradient_pairs),
                   "passplan: error: give an expression, -f FILE or --plan FILE, not several\n", {"plan.json"});
}

TEST(RunCommandErrors, UnwritableOutputLeavesNoReport) {
    const std::string folder = scratch_directory("run-error-output");
    auto result = run_passplan("run 'AB'" + gradient_pairs + " -o " + shell_quote(folder + "/out.xyz") + " --report " +
                               shell_quote(folder + "/r.json"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err, "passplan: error: " + folder +
                              "/out.xyz: unknown image format '.xyz' (use .png, .tga, .ppm, .bmp, .tif, .tiff, .jpg, "
                              ".jpeg, .exr)\n");
    EXPECT_EQ(files_in(folder), std::set<std::string>{});
}

} // namespace
} // namespace passplan::cli
