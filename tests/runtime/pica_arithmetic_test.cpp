// The PICA200 combiner and blender arithmetic (runtime/pica_arithmetic.hpp) over every 8-bit
// input, against the formulas of docs/targets.md written a second way: each quotient as the
// one integer between its bounds, and each result against the real value it stands for.
#include "runtime/pica_arithmetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

namespace passplan::runtime::pica {
namespace {

// Whether q is ⌊x/255⌋ for x ≥ 0: 255·q ≤ x < 255·(q + 1).
constexpr bool is_floor_over_255(long long q, long long x) { return 255 * q <= x && x < 255 * (q + 1); }

TEST(PicaArithmetic, ProductsAndInterpolationsDropTheRemainderOfEveryInput) {
    int wrong = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            wrong += !is_floor_over_255(combine(Operation::Modulate, a, b, 0), a * b);
            for (int c = 0; c < 256; ++c) {
                wrong += !is_floor_over_255(combine(Operation::Interpolate, a, b, c), a * c + b * (255 - c));
                wrong += !is_floor_over_255(combine(Operation::AddMultiply, a, b, c), std::min(255, a + b) * c);
                // a·b + c: the product's quotient plus c, at most 255.
                const int sum = combine(Operation::MultiplyAdd, a, b, c);
                wrong += sum == 255 ? a * b + 255 * c < 255 * 255 : !is_floor_over_255(sum - c, a * b);
            }
        }
    EXPECT_EQ(wrong, 0);
}

TEST(PicaArithmetic, SumsAndDifferencesAreTheRealOnesClamped) {
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            ASSERT_EQ(combine(Operation::Replace, a, b, 0), a);
            ASSERT_EQ(combine(Operation::Add, a, b, 0), std::min(a + b, 255));
            ASSERT_EQ(combine(Operation::Subtract, a, b, 0), a > b ? a - b : 0);
            // a + b − ½ is a + b − 127.5 codes: ADD_SIGNED takes 128, half a code under it.
            const int signed_sum = combine(Operation::AddSigned, a, b, 0);
            if (a + b >= 128 && a + b <= 383) ASSERT_EQ(2 * signed_sum, 2 * (a + b) - 256) << a << " " << b;
            else ASSERT_EQ(signed_sum, a + b < 128 ? 0 : 255);
        }
}

TEST(PicaArithmetic, TheProductIsWithin254Over255OfTheRealProductAndNeverOverIt) {
    long long worst = 0; // 255·(real − result), in 255ths of a code
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            const long long error = a * b - 255LL * combine(Operation::Modulate, a, b, 0);
            ASSERT_GE(error, 0);
            worst = std::max(worst, error);
        }
    EXPECT_EQ(worst, 254);
}

TEST(PicaArithmetic, ADot3TermRoundsTowardZeroAndMissesTheRealTermByAtMost122Over51) {
    // The real term is (2a − 255)(2b − 255)/255 codes; the PICA divides by 256, after adding
    // 128, rounding toward zero. In 255·256ths of a code, the worst miss is 122/51 = 15616/6528.
    long long worst = 0;
    int worst_a = -1, worst_b = -1;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            const long long x = (2 * a - 255) * (2 * b - 255);
            const long long miss = std::llabs(255LL * 256 * dot3_term(a, b) - 256 * x); // 255·256·|term − x/255|
            if (miss > worst) {
                worst = miss;
                worst_a = a;
                worst_b = b;
            }
        }
    EXPECT_EQ(worst * 51, 122LL * 255 * 256);
    EXPECT_EQ(worst_a, 5);
    EXPECT_EQ(worst_b, 250);
    EXPECT_EQ(dot3_term(5, 250), -233); // (−60025 + 128)/256 = −233.97, not the floor −234
    EXPECT_EQ(dot3_term(255, 255), 254); // (65025 + 128)/256 = 254.5
}

TEST(PicaArithmetic, Dot3SumsItsThreeTermsAndClamps) {
    for (int a = 0; a < 256; a += 3)
        for (int b = 0; b < 256; b += 5) {
            const int term = dot3_term(a, b);
            ASSERT_EQ(dot3({a, a, a}, {b, b, b}), std::clamp(3 * term, 0, 255));
            ASSERT_EQ(dot3({a, 128, 127}, {b, 0, 255}), std::clamp(term + dot3_term(128, 0) + dot3_term(127, 255), 0, 255));
        }
    EXPECT_EQ(dot3({255, 255, 255}, {255, 255, 255}), 255);
    EXPECT_EQ(dot3({0, 0, 0}, {255, 255, 255}), 0);
    EXPECT_EQ(dot3({128, 128, 128}, {128, 128, 128}), 0); // (1·1 + 128)/256 = 0 per term
}

TEST(PicaArithmetic, TheScaleMultipliesTheResultAndSaturates) {
    for (int value = 0; value < 256; ++value)
        for (int scale : {1, 2, 4}) ASSERT_EQ(scaled(value, scale), std::min(255, value * scale));
    // The scale multiplies what the operation rounded: 2·⌊200·2/255⌋ = 2, where scaling before
    // the division would give ⌊2·200·2/255⌋ = 3.
    EXPECT_EQ(scaled(combine(Operation::Modulate, 200, 2, 0), 2), 2);
}

TEST(PicaArithmetic, TheBlenderDividesTheCombinedProductsAndClamps) {
    int wrong = 0;
    for (int s = 0; s < 256; ++s)
        for (int source_factor = 0; source_factor < 256; ++source_factor)
            for (int d = 0; d < 256; d += 17)
                for (int destination_factor = 0; destination_factor < 256; destination_factor += 15) {
                    const long long source = s * source_factor, destination = d * destination_factor;
                    auto expect = [&](Equation equation, long long x) {
                        const int result = blend(equation, s, source_factor, d, destination_factor);
                        const bool right = x <= 0 ? result == 0 : x >= 255 * 255 ? result == 255 : is_floor_over_255(result, x);
                        wrong += !right;
                    };
                    expect(Equation::Add, source + destination);
                    expect(Equation::Subtract, source - destination);
                    expect(Equation::ReverseSubtract, destination - source);
                    expect(Equation::Min, std::min(source, destination));
                    expect(Equation::Max, std::max(source, destination));
                }
    EXPECT_EQ(wrong, 0);
}

TEST(PicaArithmetic, TheCombinerBufferLagsAStageBehindItsUpdates) {
    CombinerBuffer buffer({9, 9, 9, 9});
    using Rgba = CombinerBuffer::Rgba;
    EXPECT_EQ(buffer.read(), (Rgba{0, 0, 0, 0})); // stage 0
    buffer.after_stage({10, 10, 10, 10}, true, false);
    EXPECT_EQ(buffer.read(), (Rgba{9, 9, 9, 9})); // stage 1: the initial colour
    buffer.after_stage({20, 20, 20, 20}, false, true);
    EXPECT_EQ(buffer.read(), (Rgba{10, 10, 10, 9})); // stage 2: stage 0's colour
    buffer.after_stage({30, 30, 30, 30}, false, false);
    EXPECT_EQ(buffer.read(), (Rgba{10, 10, 10, 20})); // stage 3: and stage 1's alpha
    buffer.after_stage({40, 40, 40, 40}, true, true);
    EXPECT_EQ(buffer.read(), (Rgba{10, 10, 10, 20})); // stage 4: stage 2 updated nothing
    buffer.after_stage({50, 50, 50, 50}, false, false);
    EXPECT_EQ(buffer.read(), (Rgba{40, 40, 40, 40})); // stage 5: stage 3's
}

} // namespace
} // namespace passplan::runtime::pica
