// passplan stress: the --quick run (CSV with figures of the first passes computed here from
// the blend formula, JSON fields, the plot, the progress lines), exit status 1 with the case
// and N named when a bound is violated (an injected bound too small), and bad input.

#include "support/input_file.hpp"
#include "tests/common/run_command.hpp"
#include "tests/support/well_formed_xml.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace passplan::cli {
namespace {

using passplan::testing::check_xml;
using passplan::testing::run_passplan;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> cells_of(const std::string& line) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    return cells;
}

// Max, mean and mean signed error over the 256 × 4 pixels (r, g, b alike) of one pass whose
// exact result is value(A, S) for A = 0..255 and S the row's start 0, 1, 254, 255; the 8-bit
// blend rounds it once to nearest (no ties: the denominators are odd).
struct Figures {
    double max = 0, mean = 0, drift = 0;
};
template <class Value> Figures one_pass(Value value) {
    Figures figures;
    for (int start : {0, 1, 254, 255})
        for (int a = 0; a < 256; ++a) {
            const double exact = std::min(255.0, value(a, start));
            const double error = std::floor(exact + 0.5) - exact;
            figures.max = std::max(figures.max, std::fabs(error));
            figures.mean += std::fabs(error) / 1024;
            figures.drift += error / 1024;
        }
    return figures;
}

TEST(StressCommand, QuickWritesTheCsvWithTheFiguresOfTheFirstPass) {
    const std::string folder = scratch_directory("stress-quick-csv");
    const std::string report = folder + "/s.csv";
    auto result = run_passplan("stress --quick --report " + shell_quote(report));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.err, "[1/3] feedback\n[2/3] equal-mix\n[3/3] modulation\n");
    EXPECT_EQ(lines_of(result.out)[0],
              "passplan stress: 3 chains, N up to 100, rounding exact, framebuffer rgba8888, stuck window 10 passes");
    EXPECT_NE(result.out.find("\nplot: " + folder + "/s.svg\nreport: " + report + "\n"), std::string::npos);

    const auto csv = lines_of(read_file(report));
    ASSERT_EQ(csv.size(), 22u);
    EXPECT_EQ(csv[0], "case,passes,max_lsb,mean_lsb,bound_lsb,stuck_pixels,drift_lsb,dithered_mean_lsb,"
                      "dithered_max_lsb,dithered_bound_lsb,dithered_stuck_pixels,dithered_drift_lsb,within_bound");
    const std::vector<std::string> cases{"feedback", "equal-mix", "modulation"};
    const std::vector<std::string> counts{"1", "2", "5", "10", "20", "50", "100"};
    for (std::size_t c = 0; c < cases.size(); ++c)
        for (std::size_t n = 0; n < counts.size(); ++n) {
            const auto cells = cells_of(csv[1 + c * counts.size() + n]);
            ASSERT_EQ(cells.size(), 13u);
            EXPECT_EQ(cells[0], cases[c]);
            EXPECT_EQ(cells[1], counts[n]);
            EXPECT_LE(std::stod(cells[2]), std::stod(cells[4]) + 1e-6) << "bound at " << cases[c] << " N=" << counts[n];
            EXPECT_LE(std::stod(cells[8]), std::stod(cells[9]) + 1e-6) << "dithered bound";
            EXPECT_EQ(cells[12], "true");
        }
    auto expect_figures = [&](std::size_t row, const Figures& expected) {
        const auto cells = cells_of(csv[row]);
        EXPECT_NEAR(std::stod(cells[2]), expected.max, 1e-6) << csv[row];
        EXPECT_NEAR(std::stod(cells[3]), expected.mean, 1e-6) << csv[row];
        EXPECT_NEAR(std::stod(cells[6]), expected.drift, 1e-6) << csv[row];
    };
    // feedback, N = 1: S·229/255 + A·26/255.
    expect_figures(1, one_pass([](int a, int s) { return (s * 229 + a * 26) / 255.0; }));
    // equal mix, N = 1: α = 255/255, the layer itself: exact.
    expect_figures(8, Figures{});
    // modulation, N = 1: S·A/255.
    expect_figures(15, one_pass([](int a, int s) { return s * a / 255.0; }));
    // One rounded blend: the bound is 127/255.
    EXPECT_NEAR(std::stod(cells_of(csv[1])[4]), 127 / 255.0, 1e-9);
    EXPECT_NEAR(std::stod(cells_of(csv[15])[4]), 127 / 255.0, 1e-9);

    const std::string svg = read_file(folder + "/s.svg");
    const auto check = check_xml(svg);
    EXPECT_EQ(check.problem, "");
    EXPECT_EQ(check.elements.at("circle"), 21); // one per (case, N); the legend draws lines
    EXPECT_EQ(check.elements.at("polyline"), 6); // measured and bound per case
}

TEST(StressCommand, JsonReportHasTheDocumentedFields) {
    const std::string folder = scratch_directory("stress-quick-json");
    const std::string report = folder + "/s.json";
    auto result = run_passplan("stress --quick -q --max-passes 20 --report " + shell_quote(report));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.err, "");
    const auto json = nlohmann::ordered_json::parse(read_file(report));
    EXPECT_EQ(json["command"], "stress");
    EXPECT_EQ(json["rounding"], "exact");
    EXPECT_EQ(json["format"], "rgba8888");
    EXPECT_EQ(json["max_passes"], 20);
    EXPECT_EQ(json["seed"], 1);
    EXPECT_EQ(json["stuck_window"], 10);
    EXPECT_EQ(json["pass_counts"], nlohmann::ordered_json::array({1, 2, 5, 10, 20}));
    EXPECT_EQ(json["plot"], folder + "/s.svg");
    EXPECT_TRUE(json["violations"].empty());
    ASSERT_EQ(json["cases"].size(), 3u);
    const std::vector<std::string> row_fields{"passes",
                                              "max_lsb",
                                              "mean_lsb",
                                              "bound_lsb",
                                              "stuck_pixels",
                                              "drift_lsb",
                                              "dithered_mean_lsb",
                                              "dithered_max_lsb",
                                              "dithered_bound_lsb",
                                              "dithered_stuck_pixels",
                                              "dithered_drift_lsb",
                                              "within_bound"};
    for (const auto& stress_case : json["cases"]) {
        EXPECT_EQ(stress_case["width"], 256);
        EXPECT_EQ(stress_case["height"], 4);
        EXPECT_FALSE(stress_case["description"].get<std::string>().empty());
        ASSERT_EQ(stress_case["rows"].size(), 5u);
        for (const auto& row : stress_case["rows"]) {
            std::vector<std::string> keys;
            for (const auto& [key, value] : row.items()) keys.push_back(key);
            EXPECT_EQ(keys, row_fields);
        }
    }
    EXPECT_EQ(json["cases"][0]["name"], "feedback");
    EXPECT_EQ(json["cases"][0]["description"],
              "fb <- (1 - a)*fb + a*A, a = 26/255 = 0.10196; blend (SRC_ALPHA, ONE_MINUS_SRC_ALPHA)");
}

TEST(StressCommand, AViolatedBoundExitsWithOneAfterWritingTheReport) {
    const std::string folder = scratch_directory("stress-violation");
    const std::string report = folder + "/v.json";
    auto result = run_passplan("stress --quick -q --max-passes 1 --scale-bound 0.25 --report " + shell_quote(report));
    EXPECT_EQ(result.exit_status, 1);
    const auto err = lines_of(result.err);
    ASSERT_FALSE(err.empty());
    // feedback after one pass: 0.498039 = 127/255 measured, against a quarter of 127/255.
    EXPECT_EQ(err[0], "passplan stress: bound violated: feedback at N=1: measured 0.498039 LSB > bound 0.124510 LSB");
    EXPECT_NE(result.out.find("  NO\n"), std::string::npos) << result.out;
    const auto json = nlohmann::json::parse(read_file(report));
    ASSERT_FALSE(json["violations"].empty());
    EXPECT_EQ(json["violations"][0]["case"], "feedback");
    EXPECT_EQ(json["violations"][0]["passes"], 1);
    EXPECT_EQ(json["violations"][0]["dithered"], false);
    EXPECT_TRUE(std::filesystem::exists(folder + "/v.svg"));
}

void expect_input_error(const std::string& name, const std::string& arguments, const std::string& message) {
    const std::string folder = scratch_directory(name);
    auto result = run_passplan("stress " + arguments + " --report " + shell_quote(folder + "/s.csv"));
    EXPECT_EQ(result.exit_status, 2) << arguments;
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err, message);
    EXPECT_TRUE(std::filesystem::is_empty(folder)) << arguments;
}

TEST(StressCommand, BadFlagsAreInputErrors) {
    expect_input_error("stress-passes", "--max-passes 0",
                       "passplan: error: --max-passes must be a whole number from 1 to 100000 (got '0')\n");
    expect_input_error("stress-passes-huge", "--max-passes 1000000000",
                       "passplan: error: --max-passes must be a whole number from 1 to 100000 (got '1000000000')\n");
    expect_input_error("stress-seed", "--seed -1",
                       "passplan: error: --seed must be a whole number from 0 to 18446744073709551615 (got '-1')\n");
    expect_input_error("stress-rounding", "--quick --rounding nearest",
                       "passplan: error: unknown rounding model 'nearest' (use exact, llvmpipe, truncate, swrast or softpipe)\n");
    expect_input_error("stress-format", "--quick --format a8",
                       "passplan: error: passplan stress measures colour codes: framebuffer format 'a8' has none (use "
                       "rgba8888, rgb888, rgb565, rgba4444, rgba5551, l8 or rgba16)\n");
}

} // namespace
} // namespace passplan::cli
