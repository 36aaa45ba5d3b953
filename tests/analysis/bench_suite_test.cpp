// bench_suite: reading a suite (fields, bindings, located errors), the median, and a small
// run whose figures are computed here: AB over all pairs of 16×16 gradients, the points'
// order, progress calls, skipped entries and the repeat count.

#include "analysis/bench_suite.hpp"

#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace passplan::analysis {
namespace {

std::string message_of(const std::string& text) {
    try {
        parse_bench_suite(text, "s.json");
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

TEST(BenchSuite, ReadsEntriesAndTheirBindings) {
    const BenchSuite suite = parse_bench_suite(
        R"({"description": "d", "entries": [{"name": "n", "expression": "AB", "bindings": {"A": "gradient:x", "B": "#ff000080"}},
            {"name": "lit", "expression": "color A", "bindings": {"A": "noise:3", "color": "gradient:y"}}]})",
        "s.json");
    EXPECT_EQ(suite.where, "s.json");
    EXPECT_EQ(suite.description, "d");
    ASSERT_EQ(suite.entries.size(), 2u);
    EXPECT_EQ(suite.entries[0].name, "n");
    EXPECT_EQ(suite.entries[0].expression, "AB");
    EXPECT_EQ(suite.entries[0].bindings,
              (std::vector<runtime::BindingArgument>{{"A", "gradient:x"}, {"B", "#ff000080"}}));
    EXPECT_EQ(suite.entries[1].bindings[1], (runtime::BindingArgument{"color", "gradient:y"}));
}

TEST(BenchSuite, MistakesAreLocated) {
    EXPECT_EQ(message_of("[]"), "s.json:1:1: error: a bench suite is an object with an \"entries\" array\n[]\n^\n");
    EXPECT_EQ(message_of("{}"), "s.json:1:1: error: a bench suite needs an \"entries\" array\n{}\n^\n");
    EXPECT_EQ(message_of(R"({"entries": [{"name": "x", "expression": "color", "bindings": {}}]})"),
              "s.json:1:63: error: entry 'x' reads the vertex colour but does not bind \"color\"\n"
              "{\"entries\": [{\"name\": \"x\", \"expression\": \"color\", \"bindings\": {}}]}\n"
              "                                                              ^\n");
    EXPECT_EQ(message_of(R"({"entries": [{"name": "", "expression": "A"}]})"),
              "s.json:1:23: error: \"name\" must be a non-empty string\n"
              "{\"entries\": [{\"name\": \"\", \"expression\": \"A\"}]}\n"
              "                      ^\n");
    EXPECT_EQ(message_of(R"({"entries": [{"name": "x", "expression": "A", "bindings": {"A": 7}}]})"),
              "s.json:1:65: error: binding 'A' must be a spec string\n"
              "{\"entries\": [{\"name\": \"x\", \"expression\": \"A\", \"bindings\": {\"A\": 7}}]}\n"
              "                                                                ^\n");
    EXPECT_EQ(message_of(R"({"entries": [{"name": "x"}], "version": 2})"),
              "s.json:1:30: error: unknown field 'version' in a bench suite (accepted: description or entries)\n"
              "{\"entries\": [{\"name\": \"x\"}], \"version\": 2}\n"
              "                             ^\n");
}

TEST(BenchSuite, MedianOfOddAndEvenCounts) {
    EXPECT_EQ(median_of({3, 1, 2}), 2);
    EXPECT_EQ(median_of({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(median_of({}), 0);
}

TEST(BenchSuite, RunMeasuresEveryPointAgainstTheExactValue) {
    const BenchSuite suite = parse_bench_suite(
        R"json({"entries": [{"name": "AB", "expression": "AB", "bindings": {"A": "gradient:x", "B": "gradient:y"}},
                        {"name": "dot3", "expression": "dot3(A, B)", "bindings": {"A": "noise:1", "B": "noise:2"}}]})json",
        "s.json");
    BenchConfig config;
    config.targets = {"gl11"}; // no DOT3: the second entry is skipped
    config.roundings = {RoundingModel::Exact, RoundingModel::Truncate};
    config.formats = {PixelFormat::Rgba8888};
    config.dither = {false, true};
    config.size = {16, 16};
    config.repeat = 2;
    std::vector<std::string> progress;
    const BenchResult result = run_bench(suite, config, [&](std::size_t index, std::size_t count, const BenchKey& key) {
        progress.push_back(std::to_string(index) + "/" + std::to_string(count) + " " + key.entry + " " +
                           std::string(name_of(key.rounding)) + (key.dither ? " on" : " off"));
    });
    EXPECT_EQ(progress, (std::vector<std::string>{"0/4 AB exact off", "1/4 AB exact on", "2/4 AB truncate off",
                                                  "3/4 AB truncate on"}));
    ASSERT_EQ(result.skipped.size(), 1u);
    EXPECT_EQ(result.skipped[0].entry, "dot3");
    EXPECT_EQ(result.skipped[0].target, "gl11");
    ASSERT_EQ(result.points.size(), 4u);
    // gl11 has one unit: A, then B blended with (DST_COLOR, ZERO). a = round(255·x/15) = 17x,
    // b = 17y, and the undithered blend rounds (or floors) ab/255 once.
    for (const BenchPoint& point : result.points) {
        const bool truncate = point.key.rounding == RoundingModel::Truncate;
        EXPECT_EQ(point.passes, 2);
        EXPECT_TRUE(point.within_bound);
        EXPECT_EQ(point.run_ms.size(), 2u);
        EXPECT_EQ(point.median_ms, median_of(point.run_ms));
        EXPECT_NEAR(point.median_mpix_per_s, 256 / (point.median_ms * 1000), 1e-9);
        if (point.key.dither) continue;
        double max = 0;
        for (int x = 0; x < 16; ++x)
            for (int y = 0; y < 16; ++y) {
                const double value = 17 * x * 17 * y / 255.0;
                const double code = truncate ? std::floor(value) : std::floor(value + 0.5);
                max = std::max(max, std::fabs(code - value));
            }
        EXPECT_NEAR(point.error.max_lsb, max, 1e-9);
        EXPECT_NEAR(point.bound_lsb, truncate ? 254 / 255.0 : 127 / 255.0, 1e-12);
    }
    config.repeat = 0;
    EXPECT_THROW(run_bench(suite, config), InputError);
}

} // namespace
} // namespace passplan::analysis
