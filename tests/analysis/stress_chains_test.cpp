// stress_chains: the pass counts, exact codes of each chain computed by hand from the blend
// formula (fixed points included), stuck pixels, zero error where the arithmetic is whole,
// bound ≥ measured at every N, and an injected violation being caught.

#include "analysis/stress_chains.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace passplan::analysis {
namespace {

// The red code of pixel (x, y) in a framebuffer of `width` columns.
int red(const std::vector<std::uint16_t>& codes, int width, int x, int y) {
    return codes[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
}

runtime::Texture solid(std::uint8_t code, int width = 1, int height = 1) {
    runtime::Texture texture;
    texture.width = width;
    texture.height = height;
    texture.texels.assign(std::size_t(width) * std::size_t(height), {code, code, code, code});
    return texture;
}

TEST(StressPassCounts, AreOneTwoFiveStepsEndingAtTheMaximum) {
    EXPECT_EQ(stress_pass_counts(1000), (std::vector<int>{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000}));
    EXPECT_EQ(stress_pass_counts(7), (std::vector<int>{1, 2, 5, 7}));
    EXPECT_EQ(stress_pass_counts(1), (std::vector<int>{1}));
    EXPECT_THROW(stress_pass_counts(0), std::invalid_argument);
}

TEST(StressInputs, HoldEveryCodeAndTheExtremes) {
    const runtime::Texture codes = every_code_texture();
    ASSERT_EQ(codes.width, 256);
    for (int x = 0; x < 256; ++x) EXPECT_EQ(codes.at(x, 3)[0], x);
    const runtime::Texture extremes = extreme_rows_texture();
    EXPECT_EQ(extremes.at(7, 0)[0], 0);
    EXPECT_EQ(extremes.at(7, 1)[0], 1);
    EXPECT_EQ(extremes.at(7, 2)[0], 254);
    EXPECT_EQ(extremes.at(7, 3)[0], 255);
}

TEST(AccumulationChain, AddsSmallTermsExactlyUpToSaturation) {
    // Terms 1/255 in rows 0 and 1, 2/255 in rows 2 and 3, onto every start code.
    runtime::Texture terms = solid(1, 256, 4);
    for (int x = 0; x < 256; ++x) terms.at(x, 2) = terms.at(x, 3) = {2, 2, 2, 2};
    const StressCase chain = accumulation_case(every_code_texture(), terms);
    const std::vector<int> counts{1, 2, 100, 254, 255, 256, 1000};
    const auto codes = chain_codes(chain, counts);
    for (std::size_t i = 0; i < counts.size(); ++i) {
        EXPECT_EQ(red(codes[i], 256, 0, 0), std::min(counts[i], 255)) << counts[i];
        EXPECT_EQ(red(codes[i], 256, 200, 2), std::min(200 + 2 * counts[i], 255)) << counts[i];
    }
    // Whole codes add exactly, with and without dithering: zero error at every N.
    StressOptions options;
    options.max_passes = 1000;
    std::vector<BoundViolation> violations;
    const StressCaseResult result = measure_stress_case(chain, options, violations);
    ASSERT_EQ(result.rows.size(), 10u);
    for (const StressRow& row : result.rows) {
        EXPECT_EQ(row.max_lsb, 0) << row.passes;
        EXPECT_EQ(row.drift_lsb, 0) << row.passes;
        EXPECT_EQ(row.dithered_max_lsb, 0) << row.passes;
        EXPECT_EQ(row.stuck_pixels, 0u) << row.passes;
        EXPECT_GE(row.bound_lsb, 0);
    }
    EXPECT_TRUE(violations.empty());
}

TEST(FeedbackChain, GetsStuckAtTheRoundToNearestFixedPoint) {
    // fb ← round(fb·229/255 + 26·A/255) in codes (α = 26/255). With A = 255 from 0 it climbs
    // to the first x with round(x·229/255 + 26) = x: 26x/255 ≥ 26 − ½ gives x ≥ 250.1, so 251
    // (250 → 250.51 → 251; 251 → 251.40 → 251). From 255 with A = 0 it falls to the largest x
    // with x·26/255 < ½, x ≤ 4 (5 → 4.49 → 4; 4 → 3.59 → 4). The exact values go on to 255
    // and 0.
    const StressCase chain = feedback_case(extreme_rows_texture(), every_code_texture(), 26);
    const auto codes = chain_codes(chain, {1, 100, 1000});
    EXPECT_EQ(red(codes[0], 256, 255, 0), 26); // round(26)
    EXPECT_EQ(red(codes[1], 256, 255, 0), 251);
    EXPECT_EQ(red(codes[2], 256, 255, 0), 251);
    EXPECT_EQ(red(codes[2], 256, 0, 3), 4);
    EXPECT_EQ(red(codes[0], 256, 0, 3), 229); // round(255·229/255)
    // Alpha is not written: it keeps the loaded start value.
    EXPECT_EQ(codes[2][(3 * 256 + 0) * 4 + 3], 255);
}

TEST(EqualMixChain, OfFourLayersAddsRoundedQuarters) {
    // n = 4: α = round(255/4)/255 = 64/255; each pass adds A·64/255 to a whole code and the
    // blend rounds once: A = 100 adds 25.098 → 25, 50, 75, 100 (exact 100.39); A = 42 adds
    // 10.541 → 11, 22, 33, 44 (exact 42.16); A = 255 adds 64 → 256, clamped to 255.
    const StressCase chain = equal_mix_case(every_code_texture());
    const auto codes = chain_codes(chain, {4, 2});
    EXPECT_EQ(red(codes[0], 256, 100, 0), 100);
    EXPECT_EQ(red(codes[0], 256, 42, 1), 44);
    EXPECT_EQ(red(codes[0], 256, 255, 2), 255);
    // n = 2: α = 128/255; 42·128/255 = 21.08 → 21, then 42.16 → 42.
    EXPECT_EQ(red(codes[1], 256, 42, 0), 42);
    EXPECT_EQ(red(codes[1], 256, 255, 0), 255);
}

TEST(ModulationChain, StuckPixelsAreFixedPointsWhileTheReferenceMoves) {
    // fb ← round(fb·254/255) from 255: one code down per pass while fb/255 > ½, so 127 after
    // 128 passes, where 127·254/255 = 126.50 rounds back to 127. The exact value
    // 255·(254/255)^N moves by more than ½ LSB over 10 passes until N ≈ 840.
    const StressCase chain = modulation_case(solid(255), solid(254));
    const auto codes = chain_codes(chain, {100, 128, 200, 1000});
    EXPECT_EQ(red(codes[0], 1, 0, 0), 155);
    EXPECT_EQ(red(codes[1], 1, 0, 0), 127);
    EXPECT_EQ(red(codes[3], 1, 0, 0), 127);

    StressOptions options;
    std::vector<BoundViolation> violations;
    const StressCaseResult result = measure_stress_case(chain, options, violations);
    std::vector<std::uint64_t> stuck;
    for (const StressRow& row : result.rows) stuck.push_back(row.stuck_pixels);
    // N = 200: moved 255·(254/255)^190·(1 − (254/255)^10) = 4.7 LSB; N = 500: 1.4; N = 1000: 0.2.
    EXPECT_EQ(stuck, (std::vector<std::uint64_t>{0, 0, 0, 0, 0, 0, 0, 1, 1, 0}));
    // After 1000 passes: 127 against 255·(254/255)^1000.
    const double exact = 255 * std::pow(254.0 / 255.0, 1000);
    EXPECT_NEAR(result.rows.back().max_lsb, 127 - exact, 1e-6);
    EXPECT_NEAR(result.rows.back().drift_lsb, 127 - exact, 1e-6);
    EXPECT_TRUE(violations.empty());
}

TEST(StressSuite, TheBoundHoldsAtEveryPassCount) {
    StressOptions options;
    options.max_passes = 200;
    const StressResult result = run_stress(default_stress_cases(7), options);
    ASSERT_EQ(result.cases.size(), 6u);
    for (const auto& stress_case : result.cases) {
        ASSERT_EQ(stress_case.rows.size(), 8u) << stress_case.name;
        for (const StressRow& row : stress_case.rows) {
            EXPECT_LE(row.max_lsb, row.bound_lsb + 1e-6) << stress_case.name << " N=" << row.passes;
            EXPECT_LE(row.dithered_max_lsb, row.dithered_bound_lsb + 1e-6) << stress_case.name << " N=" << row.passes;
            EXPECT_TRUE(row.within_bound);
        }
    }
    EXPECT_TRUE(result.violations.empty());
}

TEST(StressSuite, AnInjectedBoundTooSmallIsReportedWithItsCaseAndN) {
    StressOptions options;
    options.max_passes = 5;
    options.bound_scale = 0.25;
    std::vector<BoundViolation> violations;
    const StressCaseResult result =
        measure_stress_case(feedback_case(extreme_rows_texture(), every_code_texture(), 26), options, violations);
    ASSERT_FALSE(violations.empty());
    EXPECT_EQ(violations[0].case_name, "feedback");
    EXPECT_EQ(violations[0].passes, 1);
    EXPECT_FALSE(violations[0].dithered);
    EXPECT_GT(violations[0].measured_lsb, violations[0].bound_lsb);
    EXPECT_FALSE(result.rows[0].within_bound);
}

TEST(RandomChain, IsTheSamePlanForTheSameSeedAndPrefixesAgree) {
    const StressCase first = random_case(3);
    const StressCase again = random_case(3);
    EXPECT_EQ(first.build(20), again.build(20));
    plan::Plan longer = first.build(50);
    longer.steps.resize(21);
    EXPECT_EQ(longer, first.build(20));
    EXPECT_NE(random_case(4).build(20), first.build(20));
}

} // namespace
} // namespace passplan::analysis
