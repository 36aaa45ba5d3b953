// The N64 RDP combiner, blender and dither arithmetic (runtime/rdp_arithmetic.hpp) over every
// 8-bit input, against the formulas of docs/targets.md written a second way (floor divisions
// on exact integers) and against the real values they stand for.
#include "runtime/rdp_arithmetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

namespace passplan::runtime::rdp {
namespace {

// ⌊x / y⌋ for y > 0, whatever the sign of x.
constexpr long long floor_div(long long x, long long y) { return x >= 0 ? x / y : -((-x + y - 1) / y); }

// The documented cycle: r = ⌊((A − B)·C + 256·D + 128)/256⌋ on the signed inputs, kept to 9
// bits (r mod 512), then the colour it leaves as: 0..255 as it is, 256..383 as 255, and
// 384..511 (−128..−1) as 0.
int documented_colour(int a, int b, int c, int d) {
    const long long r = floor_div((a - b) * (long long)c + 256LL * d + 128, 256);
    const long long kept = ((r % 512) + 512) % 512;
    return kept >= 384 ? 0 : kept >= 256 ? 255 : int(kept);
}

TEST(RdpArithmetic, OneCycleIsTheFlooredSumClampedForEveryColourInput) {
    // A, B and D over every colour and 1.0, C over every colour; D = 0 and D = B (a lerp)
    // cover the two shapes effects use, every D the offset.
    int wrong = 0;
    for (int a = 0; a <= one; ++a)
        for (int b = 0; b <= one; ++b)
            for (int c = 0; c < 256; ++c) {
                wrong += clamp_9(combine(a, b, c, 0)) != documented_colour(a, b, c, 0);
                wrong += clamp_9(combine(a, b, c, b)) != documented_colour(a, b, c, b);
            }
    for (int d = 0; d <= one; ++d)
        for (int a = 0; a <= one; a += 3)
            for (int c = 0; c < 256; c += 5) wrong += clamp_9(combine(a, 0, c, d)) != documented_colour(a, 0, c, d);
    EXPECT_EQ(wrong, 0);
}

TEST(RdpArithmetic, NineBitResultsWrapAndReadBackSigned) {
    // 1.0 − 0 times 255 plus 1.0: 256·255/256 + 256 = 511 wraps to −1 and leaves as 0.
    EXPECT_EQ(combine(one, 0, 255, one), 0x1FF);
    EXPECT_EQ(clamp_9(combine(one, 0, 255, one)), 0);
    // 0 − 1.0 times 255: −255 reads back as −255 + 512 = 257 as A, B or D (top bits 10)...
    EXPECT_EQ(combine(0, one, 255, 0), 257);
    EXPECT_EQ(extend_9(257), 257);
    EXPECT_EQ(clamp_9(257), 255);
    // ... and −128..−1 stay negative: 0 − 100 times 255 is −100 (0x19C).
    EXPECT_EQ(combine(0, 100, 255, 0), 0x19C);
    EXPECT_EQ(extend_9(0x19C), -100);
    EXPECT_EQ(clamp_9(0x19C), 0);
    // As C a value is two's complement: 0x100 is −256.
    EXPECT_EQ(signed_9(0x100), -256);
    EXPECT_EQ(signed_9(255), 255);
    for (int v = 0; v < 256; ++v) {
        ASSERT_EQ(extend_9(v), v);
        ASSERT_EQ(clamp_9(v), v);
    }
}

TEST(RdpArithmetic, TheProductAndTheLerpAreWithin24Over17LsbOfTheRealOnes) {
    // (t − 0)·s + 0 stands for t·s/255 and (a − b)·c + b for b + (a − b)·c/255: the combiner
    // divides by 256. In 255ths of a code the worst misses are 359 (product, at t = 242,
    // s = 247: 233 for 234.41) and 360 (lerp, at a = 0, b = 240, c = 248: 8 for 6.59).
    long long product_worst = 0, lerp_worst = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            product_worst = std::max(product_worst, std::llabs(255LL * clamp_9(combine(a, 0, b, 0)) - a * b));
            for (int c = 0; c < 256; ++c) {
                const long long real = 255LL * b + (a - b) * c;
                lerp_worst = std::max(lerp_worst, std::llabs(255LL * clamp_9(combine(a, b, c, b)) - real));
            }
        }
    EXPECT_EQ(product_worst, 359);
    EXPECT_EQ(clamp_9(combine(242, 0, 247, 0)), 233);
    EXPECT_EQ(lerp_worst, 360); // 24/17 LSB
    EXPECT_EQ(clamp_9(combine(0, 240, 248, 240)), 8);
}

TEST(RdpArithmetic, TheBitSerialDivisionIsTheQuotientWhereItFitsInEightBits) {
    for (int n = 0; n < 2048; ++n) ASSERT_EQ(divide_bit_serially(8, n), n >> 3) << n;
    for (int d = 1; d <= 8; ++d)
        for (int n = 0; n < 256 * d && n < 2048; ++n) ASSERT_EQ(divide_bit_serially(d, n), n / d) << d << " " << n;
    // Beyond, the 3-bit remainder gives something else: 288/1 is not 288 & 255 = 32.
    EXPECT_NE(divide_bit_serially(1, 288), 32);
}

TEST(RdpArithmetic, BlendingWithAnAlphaAndItsComplementWeighsByFiveBitAlphas) {
    // P·a + M·(1 − a), b = 255 − a: the divisor is the 5-bit alphas' sum, 8 (32 in 32nds),
    // for every a, since the top 5 bits of a and 255 − a add up to 31.
    long long worst = 0; // 255·|result − real|
    for (int a = 0; a < 256; ++a) {
        const int b = 255 - a;
        ASSERT_EQ((((a >> 3) & ~3) + ((b >> 3) & ~3) + 4) >> 2, 8) << a;
        for (int p = 0; p < 256; ++p)
            for (int m = 0; m < 256; ++m) {
                const int result = blend(p, a, m, b, false);
                // The documented form: ⌊(p·⌊a/8⌋ + m·(⌊b/8⌋ + 1))/32⌋.
                ASSERT_EQ(result, (p * (a >> 3) + m * ((b >> 3) + 1)) / 32);
                worst = std::max(worst, std::llabs(255LL * result - (p * a + m * b)));
            }
    }
    // The 5-bit alphas cost up to 2200/255 = 8.6 LSB: a = 215 weighs p by 26/32, not 215/255.
    EXPECT_EQ(worst, 2200);
    EXPECT_EQ(blend(251, 215, 0, 40, false), 203); // 251·215/255 = 211.6
}

TEST(RdpArithmetic, ForceBlendDividesByThirtyTwo) {
    for (int p = 0; p < 256; p += 5)
        for (int a = 0; a < 256; ++a)
            for (int m = 0; m < 256; m += 7)
                for (int b : {0, 255 - a, 255}) ASSERT_EQ(blend(p, a, m, b, true), ((p * (a >> 3) + m * ((b >> 3) + 1)) >> 5) & 0xFF);
    // ONE + ONE (a = b = 255) wraps: (255·31 + 255·32)/32 = 502 keeps its low 8 bits.
    EXPECT_EQ(blend(255, 255, 255, 255, true), 502 & 0xFF);
}

TEST(RdpArithmetic, DitherAveragesToTheValueOverEitherMatrix) {
    for (int value = 0; value < 256; ++value) {
        for (int threshold = 0; threshold < 8; ++threshold) {
            const int out = dither(value, threshold);
            if ((value & 7) <= threshold) {
                ASSERT_EQ(out, value);
            } else {
                ASSERT_EQ(out, value > 247 ? 255 : (value | 7) + 1);
            }
        }
        // Each matrix holds every threshold twice, so the 5-bit codes of a 4×4 block average
        // exactly value/8 (up to 247; above, 255 keeps 31).
        if (value > 247) continue;
        for (const auto& matrix : {magic_square, bayer_matrix}) {
            int sum = 0;
            for (int threshold : matrix) sum += dither(value, threshold) >> 3;
            ASSERT_EQ(2 * sum, 4 * value) << value; // 16·value/8
        }
    }
}

} // namespace
} // namespace passplan::runtime::rdp
