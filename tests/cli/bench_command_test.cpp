// passplan bench: the --quick table, its CSV, JSON and text reports with the exact error
// figures of AB over 64×64 gradients, the progress lines, the plot (well-formed SVG, one
// point per plan) and where it goes, a suite of one's own, and every bad input (exit 2, the
// exact message, no file written).

#include "support/input_file.hpp"
#include "support/output_files.hpp"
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

const std::string csv_header =
    "entry,expression,target,rounding,format,dither,passes,copies,stages,median_ms,min_ms,max_ms,median_mpix_per_s,"
    "min_mpix_per_s,max_mpix_per_s,max_lsb,mean_lsb,rms_lsb,rounding_max_lsb,saturation_max_lsb,bound_lsb,"
    "within_bound,pareto,sync_points";

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// Splits one CSV line (RFC 4180: a quoted cell may hold commas and doubled quotes).
std::vector<std::string> cells_of(const std::string& line) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
        else if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) cells.emplace_back();
        else cells.back() += c;
    }
    return cells;
}

// How many <circle> markers the plot's point group holds.
int plotted_points(const std::string& svg) {
    const std::size_t start = svg.find("<g class=\"points\"");
    const std::size_t end = svg.find("</g>", start);
    int count = 0;
    for (std::size_t at = svg.find("<circle", start); at < end; at = svg.find("<circle", at + 1)) ++count;
    return count;
}

// AB on 64×64 gradients: a = round(255·x/63), b = round(255·y/63), half up; the pipeline
// computes round(ab/255) (exact) or ⌊ab/255⌋ (truncate). Max and RMS over every pixel.
struct Figures {
    double max_lsb = 0;
    double rms_lsb = 0;
};
Figures ab_figures(bool truncate) {
    double max = 0, squares = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const int a = (255 * x * 2 + 63) / 126, b = (255 * y * 2 + 63) / 126;
            const double value = a * b / 255.0;
            const double code = truncate ? std::floor(value) : std::floor(value + 0.5);
            max = std::max(max, std::fabs(code - value));
            squares += (code - value) * (code - value);
        }
    return {max, std::sqrt(squares / (64 * 64))};
}

TEST(BenchCommand, QuickWritesTheTableTheCsvAndThePlotBesideIt) {
    const std::string folder = scratch_directory("bench-quick-csv");
    const std::string report = folder + "/r.csv";
    auto result = run_passplan("bench --quick --report " + shell_quote(report));
    ASSERT_EQ(result.exit_status, 0) << result.err;

    // Progress: one plain line per point, since standard error is not a terminal here.
    EXPECT_EQ(result.err, "[1/6] AB + CD gles11 exact rgba8888 dither off\n"
                          "[2/6] AB + CD gles11 truncate rgba8888 dither off\n"
                          "[3/6] AB gles11 exact rgba8888 dither off\n"
                          "[4/6] AB gles11 truncate rgba8888 dither off\n"
                          "[5/6] lerp(A, B, C) gles11 exact rgba8888 dither off\n"
                          "[6/6] lerp(A, B, C) gles11 truncate rgba8888 dither off\n");

    const auto out = lines_of(result.out);
    ASSERT_EQ(out.size(), 11u) << result.out;
    EXPECT_EQ(out[0], "passplan bench: default.json (built in) (3 entries), 64x64, median of 1 runs");
    EXPECT_EQ(out[1].rfind("entry          target  rounding  format    dither  passes", 0), 0u) << out[1];
    EXPECT_EQ(out[4].rfind("AB             gles11  exact     rgba8888  off          1", 0), 0u) << out[4];
    EXPECT_EQ(out[8].rfind("6 points in ", 0), 0u) << out[8];
    EXPECT_EQ(out[9], "plot: " + folder + "/r.svg");
    EXPECT_EQ(out[10], "report: " + report);

    const auto csv = lines_of(read_file(report));
    ASSERT_EQ(csv.size(), 7u);
    EXPECT_EQ(csv[0], csv_header);
    const std::vector<std::pair<std::string, std::string>> expected_rows{
        {"AB + CD", "exact"}, {"AB + CD", "truncate"}, {"AB", "exact"},
        {"AB", "truncate"},   {"lerp(A, B, C)", "exact"}, {"lerp(A, B, C)", "truncate"}};
    for (std::size_t i = 0; i < expected_rows.size(); ++i) {
        const auto cells = cells_of(csv[i + 1]);
        ASSERT_EQ(cells.size(), 24u) << csv[i + 1];
        EXPECT_EQ(cells[0], expected_rows[i].first);
        EXPECT_EQ(csv[i + 1].rfind(i < 4 ? cells[0] + "," : "\"lerp(A, B, C)\",", 0), 0u) << "quoted when it has commas";
        EXPECT_EQ(cells[2], "gles11");
        EXPECT_EQ(cells[3], expected_rows[i].second);
        EXPECT_EQ(cells[4], "rgba8888");
        EXPECT_EQ(cells[5], "off");
        EXPECT_EQ(cells[21], "true") << "within the bound";
        EXPECT_LE(std::stod(cells[15]), std::stod(cells[20]) + 1e-9);
    }
    // AB: one MODULATE stage; the figures of every pixel computed here.
    for (bool truncate : {false, true}) {
        const auto cells = cells_of(csv[truncate ? 4 : 3]);
        const Figures figures = ab_figures(truncate);
        EXPECT_EQ(cells[1], "out = (A * B);");
        EXPECT_EQ(cells[6], "1");
        EXPECT_NEAR(std::stod(cells[15]), figures.max_lsb, 1e-8);
        EXPECT_NEAR(std::stod(cells[17]), figures.rms_lsb, 1e-8);
        EXPECT_NEAR(std::stod(cells[20]), truncate ? 254 / 255.0 : 127 / 255.0, 1e-12);
    }

    const std::string svg = read_file(folder + "/r.svg");
    const auto check = check_xml(svg);
    EXPECT_EQ(check.problem, "");
    EXPECT_EQ(plotted_points(svg), 6);
    EXPECT_NE(svg.find("<title>AB gles11 exact rgba8888 dither off: "), std::string::npos);
    EXPECT_NE(svg.find("Pareto front of AB into rgba8888: "), std::string::npos);
}

TEST(BenchCommand, JsonReportHasTheDocumentedFields) {
    const std::string folder = scratch_directory("bench-quick-json");
    const std::string report = folder + "/r.json";
    auto result = run_passplan("bench --quick -q --repeat 3 --report " + shell_quote(report));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_EQ(result.err, "");
    const auto json = nlohmann::ordered_json::parse(read_file(report));
    EXPECT_EQ(json["command"], "bench");
    EXPECT_EQ(json["suite"], "default.json (built in)");
    EXPECT_EQ(json["width"], 64);
    EXPECT_EQ(json["height"], 64);
    EXPECT_EQ(json["repeat"], 3);
    EXPECT_EQ(json["targets"], nlohmann::ordered_json::array({"gles11"}));
    EXPECT_EQ(json["roundings"], nlohmann::ordered_json::array({"exact", "truncate"}));
    EXPECT_EQ(json["formats"], nlohmann::ordered_json::array({"rgba8888"}));
    EXPECT_EQ(json["dither"], nlohmann::ordered_json::array({"off"}));
    EXPECT_EQ(json["plot"], folder + "/r.svg");
    EXPECT_TRUE(json["skipped"].empty());
    ASSERT_EQ(json["points"].size(), 6u);
    const std::vector<std::string> fields{
        "entry",    "expression", "target",   "rounding",  "format",           "dither",
        "passes",   "copies",     "stages",   "sync_points", "median_ms", "min_ms",       "max_ms",
        "run_ms",   "median_mpix_per_s",      "min_mpix_per_s",   "max_mpix_per_s", "max_lsb",
        "mean_lsb", "rms_lsb",    "psnr_db",  "rounding_max_lsb", "saturation_max_lsb", "saturated_pixels",
        "bound_lsb", "within_bound", "pareto"};
    int on_front = 0;
    for (const auto& point : json["points"]) {
        std::vector<std::string> keys;
        for (const auto& [key, value] : point.items()) keys.push_back(key);
        EXPECT_EQ(keys, fields);
        ASSERT_EQ(point["run_ms"].size(), 3u);
        const double median = point["median_ms"];
        EXPECT_LE(double(point["min_ms"]), median);
        EXPECT_GE(double(point["max_ms"]), median);
        EXPECT_NEAR(double(point["median_mpix_per_s"]), 64 * 64 / (median * 1000), 1e-6);
        on_front += point["pareto"].get<bool>();
    }
    // Each of the three entries has at least one plan on its front.
    EXPECT_GE(on_front, 3);
    const auto& ab = json["points"][2];
    EXPECT_EQ(ab["entry"], "AB");
    EXPECT_NEAR(double(ab["max_lsb"]), ab_figures(false).max_lsb, 1e-8);
    EXPECT_NEAR(double(ab["bound_lsb"]), 127 / 255.0, 1e-12);
}

TEST(BenchCommand, TextReportIsTheTableAndThePlotGoesWhereAsked) {
    const std::string folder = scratch_directory("bench-quick-text");
    const std::string report = folder + "/bench.txt";
    const std::string plot = folder + "/elsewhere.svg";
    auto result = run_passplan("bench --quick -q --report " + shell_quote(report) + " --plot " + shell_quote(plot));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const std::string text = read_file(report);
    EXPECT_EQ(result.out, text + "plot: " + plot + "\nreport: " + report + "\n");
    EXPECT_EQ(check_xml(read_file(plot)).problem, "");
    EXPECT_FALSE(std::filesystem::exists(folder + "/bench.svg"));
}

TEST(BenchCommand, WithoutAReportThePlotGoesToTheCurrentDirectory) {
    const std::string folder = scratch_directory("bench-quick-cwd");
    const auto previous = std::filesystem::current_path();
    std::filesystem::current_path(folder);
    auto result = run_passplan("bench --quick -q --rounding exact");
    std::filesystem::current_path(previous);
    ASSERT_EQ(result.exit_status, 0) << result.err;
    EXPECT_NE(result.out.find("\nplot: passplan-bench.svg\n"), std::string::npos) << result.out;
    const std::string svg = read_file(folder + "/passplan-bench.svg");
    EXPECT_EQ(check_xml(svg).problem, "");
    EXPECT_EQ(plotted_points(svg), 3);
}

TEST(BenchCommand, RunsASuiteOfOnesOwn) {
    const std::string folder = scratch_directory("bench-own-suite");
    const std::string suite = folder + "/mine.json";
    write_file_atomically(suite, R"({"description": "sums of whole codes are exact",
  "entries": [{"name": "sum", "expression": "A + B", "bindings": {"A": "gradient:x", "B": "gradient:y"}}]})");
    auto result = run_passplan("bench --suite " + shell_quote(suite) +
                               " -q --size 16x16 --repeat 2 --targets gles11,gles11-ext --rounding exact,swrast "
                               "--formats rgba8888 --dither off,on --report " +
                               shell_quote(folder + "/r.json"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const auto json = nlohmann::json::parse(read_file(folder + "/r.json"));
    EXPECT_EQ(json["suite"], suite);
    ASSERT_EQ(json["points"].size(), 8u);
    for (const auto& point : json["points"]) {
        EXPECT_EQ(point["entry"], "sum");
        EXPECT_EQ(double(point["max_lsb"]), 0);
        EXPECT_EQ(point["within_bound"], true);
    }
    EXPECT_EQ(json["points"][1]["dither"], "on");
    EXPECT_EQ(json["points"][4]["target"], "gles11-ext");
}

// Bad input: exit 2, exactly this message, and neither report nor plot.
void expect_input_error(const std::string& name, const std::string& arguments, const std::string& message) {
    const std::string folder = scratch_directory(name);
    auto result = run_passplan("bench " + arguments + " --report " + shell_quote(folder + "/r.csv"));
    EXPECT_EQ(result.exit_status, 2) << arguments;
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err, message);
    EXPECT_TRUE(std::filesystem::is_empty(folder)) << arguments;
}

TEST(BenchCommand, BadFlagsAreInputErrors) {
    expect_input_error("bench-target", "--quick --targets gles11,nosuch",
                       "passplan: error: unknown target 'nosuch' (built-in targets: gl11, gl13, gl14, gles11, "
                       "gles11-ext, m3g, mesa-gles11; or give a file ending in .json)\n");
    expect_input_error("bench-repeat", "--quick --repeat 0",
                       "passplan: error: --repeat must be a whole number from 1 to 1000 (got '0')\n");
    expect_input_error("bench-repeat-huge", "--quick --repeat 1000000000",
                       "passplan: error: --repeat must be a whole number from 1 to 1000 (got '1000000000')\n");
    expect_input_error("bench-rounding", "--quick --rounding exact,nearest",
                       "passplan: error: unknown rounding model 'nearest' (use exact, llvmpipe, truncate, swrast or softpipe)\n");
    expect_input_error("bench-empty-item", "--quick --formats rgba8888,",
                       "passplan: error: --formats has an empty item in 'rgba8888,'\n");
    expect_input_error("bench-suite-name", "--suite nightly",
                       "passplan: error: unknown bench suite 'nightly' (built-in suites: default, targets; or give a "
                       "FILE.json)\n");
}

TEST(BenchCommand, BadSuiteFilesAreLocated) {
    const std::string folder = scratch_directory("bench-bad-suites");
    auto check = [&](const std::string& file, const std::string& text, const std::string& message) {
        const std::string path = folder + "/" + file;
        write_file_atomically(path, text);
        auto result = run_passplan("bench --quick --suite " + shell_quote(path));
        EXPECT_EQ(result.exit_status, 2) << file;
        EXPECT_EQ(result.err, path + message) << file;
    };
    check("expression.json",
          "{\"entries\": [\n  {\"name\": \"x\", \"expression\": \"A + * B\", \"bindings\": {\"A\": \"gradient:x\", "
          "\"B\": \"gradient:y\"}}\n]}\n",
          ":2:36: error: in the expression: expected an operand after '+'\n"
          "  {\"name\": \"x\", \"expression\": \"A + * B\", \"bindings\": {\"A\": \"gradient:x\", \"B\": "
          "\"gradient:y\"}}\n"
          "                                   ^\n");
    check("spec.json", "{\"entries\": [{\"name\": \"x\", \"expression\": \"A\", \"bindings\": {\"A\": \"gradient:q\"}}]}",
          ":1:65: error: binding 'A': gradient: expected gradient:x or gradient:y\n"
          "{\"entries\": [{\"name\": \"x\", \"expression\": \"A\", \"bindings\": {\"A\": \"gradient:q\"}}]}\n"
          "                                                                ^\n");
    check("unbound.json", "{\"entries\": [{\"name\": \"x\", \"expression\": \"A + C\", \"bindings\": {\"A\": \"gradient:x\"}}]}",
          ":1:63: error: entry 'x' reads texture 'C' but does not bind it\n"
          "{\"entries\": [{\"name\": \"x\", \"expression\": \"A + C\", \"bindings\": {\"A\": \"gradient:x\"}}]}\n"
          "                                                              ^\n");
    check("field.json", "{\"entries\": [{\"name\": \"x\", \"expr\": \"A\"}]}",
          ":1:28: error: unknown field 'expr' in a suite entry (accepted: name, expression, bindings or "
          "description)\n"
          "{\"entries\": [{\"name\": \"x\", \"expr\": \"A\"}]}\n"
          "                           ^\n");
    check("duplicate.json",
          "{\"entries\": [{\"name\": \"x\", \"expression\": \"A\", \"bindings\": {\"A\": \"gradient:x\"}},\n"
          "  {\"name\": \"x\", \"expression\": \"B\", \"bindings\": {\"B\": \"gradient:x\"}}]}",
          ":2:12: error: duplicate entry name 'x'\n"
          "  {\"name\": \"x\", \"expression\": \"B\", \"bindings\": {\"B\": \"gradient:x\"}}]}\n"
          "           ^\n");
    check("syntax.json", "{\"entries\": [", ":1:14: error: unexpected end of file, expected a value\n{\"entries\": [\n             ^\n");
}

} // namespace
} // namespace passplan::cli
