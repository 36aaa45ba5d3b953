// The worst-case search: which input channels each output reads, the exhaustive search
// against brute-force loops over all 65,536 pairs, the sampled search staying below the
// static bound and finding the worst case of AB + CD, and determinism for a seed.

#include "analysis/worst_case_search.hpp"

#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/target.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace passplan::analysis {
namespace {

compiler::Compiled compile_for_gles11(const std::string& source) {
    return compiler::compile(source, "<expr>", compiler::builtin_target("gles11"));
}

// The largest |f(a, b) − a·b/255| over all pairs, f in codes: the brute-force answer.
template <class Rounded> double brute_force_product_error(Rounded rounded) {
    double largest = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) largest = std::max(largest, std::abs(rounded(a, b) - a * b / 255.0));
    return largest;
}

TEST(OutputDependencies, FollowChannelsThroughSwizzlesAndDot3) {
    using Channels = std::vector<InputChannel>;
    auto sum = output_dependencies(compile_for_gles11("AB + CD").graph);
    EXPECT_EQ(sum[0], (Channels{{"A", 0}, {"B", 0}, {"C", 0}, {"D", 0}}));
    EXPECT_EQ(sum[3], (Channels{{"A", 3}, {"B", 3}, {"C", 3}, {"D", 3}}));

    auto alpha_scaled = output_dependencies(compile_for_gles11("A.aaa * B").graph);
    EXPECT_EQ(alpha_scaled[1], (Channels{{"A", 3}, {"B", 1}}));

    auto dot = output_dependencies(compile_for_gles11("dot3(A, B)").graph);
    const Channels rgb_of_both{{"A", 0}, {"A", 1}, {"A", 2}, {"B", 0}, {"B", 1}, {"B", 2}};
    for (int c = 0; c < 4; ++c) EXPECT_EQ(dot[std::size_t(c)], rgb_of_both) << "channel " << c;

    auto constant = output_dependencies(compile_for_gles11("0.5").graph);
    for (const auto& reads : constant) EXPECT_TRUE(reads.empty());
}

TEST(WorstCaseSearch, ExhaustiveOnAbFindsTheBruteForceMaximum) {
    auto compiled = compile_for_gles11("AB");
    WorstCase worst = search_worst_case(compiled.plan, compiled.graph);
    const double expected = brute_force_product_error([](int a, int b) { return (a * b + 127) / 255; });
    EXPECT_NEAR(expected, 127.0 / 255.0, 1e-12);
    EXPECT_EQ(worst.method, SearchMethod::Exhaustive);
    EXPECT_STREQ(name_of(worst.method), "exhaustive");
    EXPECT_EQ(worst.samples, 65536u);
    EXPECT_NEAR(worst.max_lsb, expected, 1e-9);
    // The worst input really has that error in the channel named.
    const int a = worst.worst_input.at("A")[std::size_t(worst.channel)];
    const int b = worst.worst_input.at("B")[std::size_t(worst.channel)];
    EXPECT_NEAR(std::abs((a * b + 127) / 255 - a * b / 255.0), expected, 1e-9) << a << "·" << b;
}

TEST(WorstCaseSearch, ExhaustiveUnderTruncateAndThroughAnAlphaSwizzle) {
    auto product = compile_for_gles11("AB");
    WorstCaseOptions truncating;
    truncating.rounding = RoundingModel::Truncate;
    const double floor_error = brute_force_product_error([](int a, int b) { return a * b / 255; });
    EXPECT_NEAR(floor_error, 254.0 / 255.0, 1e-12);
    WorstCase truncated = search_worst_case(product.plan, product.graph, truncating);
    EXPECT_EQ(truncated.method, SearchMethod::Exhaustive);
    EXPECT_NEAR(truncated.max_lsb, floor_error, 1e-9);

    // Every output channel reads A.a and one channel of B: still two groups, all pairs.
    auto swizzled = compile_for_gles11("A.aaa * B");
    WorstCase worst = search_worst_case(swizzled.plan, swizzled.graph);
    EXPECT_EQ(worst.method, SearchMethod::Exhaustive);
    EXPECT_EQ(worst.samples, 65536u);
    EXPECT_NEAR(worst.max_lsb, 127.0 / 255.0, 1e-9);
}

TEST(WorstCaseSearch, ConstantExpressionIsOneSample) {
    auto compiled = compile_for_gles11("0.5");
    WorstCase worst = search_worst_case(compiled.plan, compiled.graph);
    EXPECT_EQ(worst.method, SearchMethod::Exhaustive);
    EXPECT_EQ(worst.samples, 1u);
    EXPECT_NEAR(worst.max_lsb, 0.5, 1e-9); // 0.5 is stored as 128: half an LSB away
    EXPECT_TRUE(worst.worst_input.empty());
}

WorstCaseOptions small_search(std::uint64_t seed) {
    WorstCaseOptions options;
    options.seed = seed;
    options.random_samples = 65536;
    options.climb_rounds = 6;
    return options;
}

TEST(WorstCaseSearch, SampledSearchOnAbPlusCdReachesTheBoundAndNeverExceedsIt) {
    auto compiled = compile_for_gles11("AB + CD");
    const double bound = compiler::bound_plan(compiled.plan, compiler::bound_facts_for(compiled.graph, compiled.meaning)).max_lsb;
    EXPECT_NEAR(bound, 254.0 / 255.0, 1e-9);
    WorstCase worst = search_worst_case(compiled.plan, compiled.graph, small_search(1));
    EXPECT_EQ(worst.method, SearchMethod::Sampled);
    EXPECT_STREQ(name_of(worst.method), "random+climb");
    EXPECT_EQ(worst.samples, 65536u * 7); // one random batch, six climbing rounds
    EXPECT_LE(worst.max_lsb, bound + 1e-9);
    // Both products round by 127/255 the same way: a·b ≡ c·d ≡ 127 (mod 255) with both
    // rounded down, or ≡ 128 with both rounded up.
    EXPECT_NEAR(worst.max_lsb, 254.0 / 255.0, 1e-9);
    const std::size_t c = std::size_t(worst.channel);
    const int ab = worst.worst_input.at("A")[c] * worst.worst_input.at("B")[c];
    const int cd = worst.worst_input.at("C")[c] * worst.worst_input.at("D")[c];
    const double exact = (ab + cd) / 255.0;
    const int pipeline = std::min(255, (ab + 127) / 255 + (cd + 127) / 255);
    EXPECT_NEAR(std::abs(pipeline - std::min(exact, 255.0)), worst.max_lsb, 1e-9);
}

TEST(WorstCaseSearch, SameSeedSameResult) {
    auto compiled = compile_for_gles11("lerp(A, B, C) + D");
    WorstCase first = search_worst_case(compiled.plan, compiled.graph, small_search(7));
    WorstCase second = search_worst_case(compiled.plan, compiled.graph, small_search(7));
    EXPECT_EQ(first.max_lsb, second.max_lsb);
    EXPECT_EQ(first.channel, second.channel);
    EXPECT_EQ(first.worst_input, second.worst_input);
    EXPECT_EQ(first.samples, second.samples);
    const double bound = compiler::bound_plan(compiled.plan, compiler::bound_facts_for(compiled.graph, compiled.meaning)).max_lsb;
    EXPECT_LE(first.max_lsb, bound + 1e-9);
    EXPECT_GT(first.max_lsb, 0.0);
}

} // namespace
} // namespace passplan::analysis
