// passplan analyze: the done command in JSON, HTML and text (AB + CD on gles11, figures
// computed here from the inputs), the exhaustive search on a two-input expression, seed
// determinism, the plan choice (--optimize, --max-error, --pareto), and exit status 2 with
// the exact message and no file left behind for every bad input.

#include "runtime/binding_spec.hpp"
#include "runtime/image_io.hpp"
#include "support/input_file.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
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

int modulate(int a, int b) { return (a * b + 127) / 255; }


// Standard base64, for the heat map embedded in the HTML.
std::string decode_base64(const std::string& text) {
    const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    unsigned buffer = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        buffer = (buffer << 6) | unsigned(alphabet.find(c));
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out += char((buffer >> bits) & 0xFF);
        }
    }
    return out;
}

// The figures of AB + CD on its default inputs (A = gradient:x, B = gradient:y, C = noise:1,
// D = noise:2), from the codes: each product rounded, the sum of codes clamped to 255.
struct Expected {
    double max_lsb = 0, mean_lsb = 0, first_pass_max_lsb = 0;
    std::uint64_t exact_pixels = 0; // every channel without error
};

Expected ab_plus_cd_on_default_inputs() {
    runtime::Bindings bindings = runtime::build_bindings(
        std::vector<std::string>{"A=gradient:x", "B=gradient:y", "C=noise:1", "D=noise:2"}, {256, 256});
    Expected expected;
    double sum = 0;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            bool exact = true;
            for (std::size_t c = 0; c < 4; ++c) {
                const int ab = bindings.textures.at("A").at(x, y)[c] * bindings.textures.at("B").at(x, y)[c];
                const int cd = bindings.textures.at("C").at(x, y)[c] * bindings.textures.at("D").at(x, y)[c];
                const double error = std::abs(std::min(255, modulate(ab, 1) + modulate(cd, 1)) - std::min(255.0, (ab + cd) / 255.0));
                expected.max_lsb = std::max(expected.max_lsb, error);
                expected.first_pass_max_lsb = std::max(expected.first_pass_max_lsb, std::abs(modulate(ab, 1) - ab / 255.0));
                sum += error;
                exact = exact && error < 1e-9;
            }
            expected.exact_pixels += exact;
        }
    expected.mean_lsb = sum / (256.0 * 256.0 * 4.0);
    return expected;
}

TEST(AnalyzeCommand, JsonReportOfAbPlusCdHasTheDocumentedFigures) {
    const std::string folder = scratch_directory("analyze-json");
    auto result = run_passplan("analyze 'AB + CD' --target gles11 --report " + shell_quote(folder + "/a.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.err, "");
    EXPECT_EQ(result.out, "passplan analyze: out = ((A * B) + (C * D)); on gles11: 2 passes, bound 0.996078 LSB, found "
                          "0.996078 LSB (random+climb), measured 0.996078 LSB; wrote " +
                              folder + "/a.json, " + folder + "/a.heat.png\n");
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"a.json", "a.heat.png"}));
    const auto report = nlohmann::json::parse(read_file(folder + "/a.json"));

    EXPECT_EQ(report.at("command"), "analyze");
    EXPECT_EQ(report.at("expression"), "out = ((A * B) + (C * D));");
    EXPECT_EQ(report.at("passes"), 2);
    EXPECT_EQ(report.at("copies"), 0);
    EXPECT_EQ(report.at("bindings"), nlohmann::json::parse(R"({"A":"gradient:x","B":"gradient:y","C":"noise:1","D":"noise:2"})"));
    // Two MODULATE stages each round by at most 127/255; the blend adds two codes exactly.
    const double bound = 2 * 127.0 / 255.0;
    EXPECT_NEAR(report.at("bound").at("max_lsb").get<double>(), bound, 1e-12);
    EXPECT_EQ(report.at("bound").at("per_pass").size(), 2u);
    const auto& found = report.at("found");
    EXPECT_EQ(found.at("method"), "random+climb");
    EXPECT_EQ(found.at("samples"), 262144 + 16 * 65536);
    EXPECT_LE(found.at("max_lsb").get<double>(), bound + 1e-9);
    EXPECT_NEAR(found.at("max_lsb").get<double>(), bound, 1e-9); // both products off by 127/255 the same way
    EXPECT_EQ(report.at("interval_lsb"), nlohmann::json::array({found.at("max_lsb"), report.at("bound").at("max_lsb")}));

    const Expected expected = ab_plus_cd_on_default_inputs();
    EXPECT_NEAR(report.at("error").at("max_lsb").get<double>(), expected.max_lsb, 1e-9);
    EXPECT_NEAR(report.at("error").at("mean_lsb").get<double>(), expected.mean_lsb, 1e-9);
    EXPECT_EQ(report.at("error").at("saturated_pixels"), 0);

    const auto& per_pass = report.at("per_pass");
    ASSERT_EQ(per_pass.size(), 2u);
    EXPECT_EQ(per_pass[0].at("function"), "REPLACE(A), MODULATE(B)");
    EXPECT_EQ(per_pass[0].at("blend"), "off");
    EXPECT_EQ(per_pass[1].at("function"), "REPLACE(C), MODULATE(D)");
    EXPECT_EQ(per_pass[1].at("blend"), "FUNC_ADD(ONE, ONE)");
    EXPECT_EQ(per_pass[0].at("rounding_steps"), 1);
    EXPECT_NEAR(per_pass[0].at("bound_lsb").get<double>(), 127.0 / 255.0, 1e-12);
    EXPECT_NEAR(per_pass[0].at("measured_rounding_max_lsb").get<double>(), expected.first_pass_max_lsb, 1e-9);
    EXPECT_NEAR(per_pass[1].at("bound_lsb").get<double>(), bound, 1e-12);

    const auto& attribution = report.at("attribution");
    ASSERT_EQ(attribution.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(attribution[k].at("pass"), k + 1);
        EXPECT_EQ(attribution[k].at("kind"), "stage");
        EXPECT_NEAR(attribution[k].at("lsb").get<double>(), 127.0 / 255.0, 1e-12);
    }
    EXPECT_FALSE(report.contains("candidates"));

    // The heat map: black exactly where the error is 0.
    runtime::Texture heat = runtime::read_image_file(folder + "/a.heat.png");
    ASSERT_EQ(heat.width, 256);
    ASSERT_EQ(heat.height, 256);
    EXPECT_EQ(report.at("heat_map").at("path"), folder + "/a.heat.png");
    std::uint64_t black = 0;
    for (const auto& texel : heat.texels) black += texel[0] == 0 && texel[1] == 0 && texel[2] == 0;
    EXPECT_EQ(black, expected.exact_pixels);
    EXPECT_GT(black, 0u);
}

TEST(AnalyzeCommand, HtmlReportIsOneFileWithTablesHistogramAndTheHeatMap) {
    const std::string folder = scratch_directory("analyze-html");
    auto result = run_passplan("analyze 'AB + CD' --target gles11 --report " + shell_quote(folder + "/a.html"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"a.html", "a.heat.png"}));
    const std::string html = read_file(folder + "/a.html");
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_NE(html.find("error interval [found, bound] = <b>[0.996, 0.996] LSB</b>"), std::string::npos);
    EXPECT_NE(html.find("<td>REPLACE(C), MODULATE(D)</td><td>FUNC_ADD(ONE, ONE)</td>"), std::string::npos);
    EXPECT_NE(html.find("<td>step 1 (pass 1), unit 1: MODULATE rounds</td>"), std::string::npos);
    EXPECT_NE(html.find("<svg"), std::string::npos);
    EXPECT_NE(html.find("saturated pixels 0"), std::string::npos);
    // Self-contained: the only image is the embedded heat map, the same bytes as the file.
    const std::string prefix = "src=\"data:image/png;base64,";
    const auto at = html.find(prefix);
    ASSERT_NE(at, std::string::npos);
    const auto end = html.find('"', at + prefix.size());
    EXPECT_EQ(decode_base64(html.substr(at + prefix.size(), end - at - prefix.size())), read_file(folder + "/a.heat.png"));
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(AnalyzeCommand, TextReportGoesToStandardOutput) {
    auto result = run_passplan("analyze 'AB + CD' --samples 65536");
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.out.rfind("passplan analyze: out = ((A * B) + (C * D)); on gles11 (exact, rgba8888)\n"
                               "plan: 2 passes, 0 copies, 4 stages, 1 sync point (optimize time)\n"
                               "error interval [found, bound]: [",
                               0),
              0u)
        << result.out;
    EXPECT_NE(result.out.find("\n1     REPLACE(A), MODULATE(B)           off                   1          0.498    0.498     0.498\n"),
              std::string::npos)
        << result.out;
    EXPECT_NE(result.out.find("  0.498   step 2 (pass 2), unit 1: MODULATE rounds\n"), std::string::npos);
    EXPECT_EQ(result.out.find("heat map:"), std::string::npos); // no report, no heat map file

    const std::string folder = scratch_directory("analyze-text");
    auto to_file = run_passplan("analyze 'AB + CD' --samples 65536 --report " + shell_quote(folder + "/a.txt"));
    ASSERT_EQ(to_file.exit_status, 0) << to_file.err;
    EXPECT_EQ(read_file(folder + "/a.txt"), to_file.out);
    EXPECT_NE(to_file.out.find("heat map: " + folder + "/a.heat.png\n"), std::string::npos);
}

TEST(AnalyzeCommand, TwoInputExpressionIsSearchedExhaustively) {
    const std::string folder = scratch_directory("analyze-exhaustive");
    auto result = run_passplan("analyze AB -q --report " + shell_quote(folder + "/a.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.out, "");
    const auto report = nlohmann::json::parse(read_file(folder + "/a.json"));
    double brute_force = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) brute_force = std::max(brute_force, std::abs(modulate(a, b) - a * b / 255.0));
    EXPECT_EQ(report.at("found").at("method"), "exhaustive");
    EXPECT_EQ(report.at("found").at("samples"), 65536);
    EXPECT_NEAR(report.at("found").at("max_lsb").get<double>(), brute_force, 1e-9);
    EXPECT_NEAR(report.at("bound").at("max_lsb").get<double>(), 127.0 / 255.0, 1e-12);
    // The default inputs are all pairs too: measured = found.
    EXPECT_NEAR(report.at("error").at("max_lsb").get<double>(), brute_force, 1e-9);
}

TEST(AnalyzeCommand, SameSeedGivesTheSameBytes) {
    const std::string folder = scratch_directory("analyze-seed");
    const std::string args = "analyze 'lerp(A, B, C) + D' -q --samples 65536 --seed 5 --report ";
    ASSERT_EQ(run_passplan(args + shell_quote(folder + "/1.json")).exit_status, 0);
    ASSERT_EQ(run_passplan(args + shell_quote(folder + "/2.json")).exit_status, 0);
    std::string first = read_file(folder + "/1.json"), second = read_file(folder + "/2.json");
    // Only the heat map's path differs.
    const auto unpath = [](std::string text, const std::string& name) {
        const auto at = text.find(name);
        return at == std::string::npos ? text : text.replace(at, name.size(), "X");
    };
    EXPECT_EQ(unpath(first, "1.heat.png"), unpath(second, "2.heat.png"));
    EXPECT_EQ(read_file(folder + "/1.heat.png"), read_file(folder + "/2.heat.png"));
    const auto report = nlohmann::json::parse(first);
    EXPECT_EQ(report.at("found").at("seed"), 5);
    EXPECT_LE(report.at("found").at("max_lsb").get<double>(), report.at("bound").at("max_lsb").get<double>() + 1e-9);
}

TEST(AnalyzeCommand, UnreachableMaxErrorExitsTwoNamingTheBestBound) {
    const std::string folder = scratch_directory("analyze-max-error");
    auto result = run_passplan("analyze 'AB + CD' --target gles11 --max-error 0.2 --report " + shell_quote(folder + "/a.json"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err,
              "passplan: error: no plan for 'AB + CD' on gles11 has a bound within 0.2 LSB; the best is 0.996 LSB "
              "(2 passes, rgba8888)\n");
    EXPECT_TRUE(files_in(folder).empty());

    auto reachable = run_passplan("analyze 'AB + CD' --max-error 1 --samples 65536 -q --report " + shell_quote(folder + "/b.json"));
    ASSERT_EQ(reachable.exit_status, 0) << reachable.err;
    const auto report = nlohmann::json::parse(read_file(folder + "/b.json"));
    EXPECT_EQ(report.at("max_error_lsb"), 1.0);
    EXPECT_LE(report.at("bound").at("max_lsb").get<double>(), 1.0);
}

TEST(AnalyzeCommand, ParetoListsOnlyNonDominatedPlans) {
    const std::string folder = scratch_directory("analyze-pareto");
    for (const std::string expression : {"lerp(A, B, 0.25)", "AB + CD + EF"}) {
        auto result = run_passplan("analyze " + shell_quote(expression) +
                                   " --pareto --formats rgba16,float32 --samples 65536 -q --report " +
                                   shell_quote(folder + "/p.json"));
        ASSERT_EQ(result.exit_status, 0) << result.err;
        const auto report = nlohmann::json::parse(read_file(folder + "/p.json"));
        const auto& candidates = report.at("candidates");
        ASSERT_FALSE(candidates.empty()) << expression;
        int chosen = 0;
        for (const auto& a : candidates) {
            chosen += a.at("chosen").get<bool>();
            for (const auto& b : candidates) {
                // Bounds within 1e-9 LSB are the same bound.
                const double bound_a = a.at("bound_8bit_lsb").get<double>(), bound_b = b.at("bound_8bit_lsb").get<double>();
                const bool no_worse = b.at("passes") <= a.at("passes") && b.at("copies") <= a.at("copies") &&
                                      bound_b <= bound_a + 1e-9;
                const bool better = b.at("passes") < a.at("passes") || b.at("copies") < a.at("copies") ||
                                    bound_b < bound_a - 1e-9;
                EXPECT_FALSE(no_worse && better) << expression << ": " << b << " dominates " << a;
            }
        }
        EXPECT_EQ(chosen, 1) << expression;
    }
}

TEST(AnalyzeCommand, OptimizeErrorNeverGivesALargerBoundThanTime) {
    const std::string folder = scratch_directory("analyze-optimize");
    for (const std::string expression : {"lerp(A, B, 0.25)", "(A - B)C"}) {
        double bounds[3] = {};
        const char* objectives[3] = {"time", "error", "balanced"};
        for (int k = 0; k < 3; ++k) {
            auto result = run_passplan("analyze " + shell_quote(expression) + " --formats rgba16 --optimize " +
                                       objectives[k] + " --samples 65536 -q --report " + shell_quote(folder + "/o.json"));
            ASSERT_EQ(result.exit_status, 0) << result.err;
            const auto report = nlohmann::json::parse(read_file(folder + "/o.json"));
            EXPECT_EQ(report.at("optimize"), objectives[k]);
            // In 8-bit LSB, whatever the chosen format.
            bounds[k] = report.at("bound").at("max_lsb").get<double>() *
                        (report.at("framebuffer") == "rgba16" ? 255.0 / 65535.0 : 1.0);
        }
        EXPECT_LE(bounds[1], bounds[0] + 1e-9) << expression;
        EXPECT_LE(bounds[1], bounds[2] + 1e-9) << expression;
    }
}

TEST(AnalyzeCommand, BadInputExitsTwoAndWritesNothing) {
    const std::string folder = scratch_directory("analyze-errors");
    const std::string report = " --report " + shell_quote(folder + "/r.json");
    struct Case {
        std::string arguments;
        std::string message;
    };
    const std::vector<Case> cases{
        {"AB -t nope", "passplan: error: unknown target 'nope' (built-in targets: gl11, gl13, gl14, gles11, gles11-ext, m3g, mesa-gles11; or "
                       "give a file ending in .json)\n"},
        {"AB --optimize fast", "passplan: error: unknown --optimize 'fast' (use time, error or balanced)\n"},
        {"AB --formats rgba9", "passplan: error: unknown framebuffer format 'rgba9' in --formats (use rgba8888, rgb888, "
                               "rgb565, rgba4444, rgba5551, l8, a8, rgba16, float32)\n"},
        {"AB --max-error -1", "passplan: error: --max-error must be a number of LSB ≥ 0\n"},
        {"AB --samples -1", "passplan: error: --samples must be a whole number from 1 to 100000000 (got '-1')\n"},
        {"AB --samples 4000000000000",
         "passplan: error: --samples must be a whole number from 1 to 100000000 (got '4000000000000')\n"},
        {"AB --seed -1", "passplan: error: --seed must be a whole number from 0 to 18446744073709551615 (got '-1')\n"},
        {"AB --seed 18446744073709551616",
         "passplan: error: --seed must be a whole number from 0 to 18446744073709551615 (got '18446744073709551616')\n"},
        {"AB --bind A=gradient:x --bind A=gradient:y", "--bind:1:1: error: binding 'A' is given twice\nA=gradient:y\n^\n"},
        {"'A +'", "<expr>:1:4: error: expected an operand after '+'\nA +\n   ^\n"},
        {"'dot3(A, B)' -t gl11", "<expr>:1:1: error: target 'gl11' has no DOT3 combiner (DOT3_RGB)\ndot3(A, B)\n^\n"},
        {"AB --bind A=" + shell_quote(folder + "/missing.png"), ""},
    };
    for (const auto& c : cases) {
        auto result = run_passplan("analyze " + c.arguments + report);
        EXPECT_EQ(result.exit_status, 2) << c.arguments;
        EXPECT_EQ(result.out, "") << c.arguments;
        if (!c.message.empty()) EXPECT_EQ(result.err, c.message) << c.arguments;
        else EXPECT_NE(result.err.find("error: binding 'A'"), std::string::npos) << result.err;
        EXPECT_TRUE(files_in(folder).empty()) << c.arguments;
    }
}

} // namespace
} // namespace passplan::cli
