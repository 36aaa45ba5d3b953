// The TEV stage arithmetic (runtime/tev_arithmetic.hpp) over every 8-bit input, against the
// formula of docs/targets.md written here a second way: in exact integers without shifts
// (floor division), and against the real lerp it approximates.
#include "runtime/tev_arithmetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

namespace passplan::runtime::tev {
namespace {

// ⌊x / y⌋ for y > 0, whatever the sign of x.
constexpr long long floor_div(long long x, long long y) { return x >= 0 ? x / y : -((-x + y - 1) / y); }

constexpr StageOp plain{};

TEST(TevArithmetic, TheLerpIsWithin240Over255OfTheRealLerpForEveryInput) {
    // |255·t − (255·a + (b − a)·c)| ≤ 240 for every a, b, c: the weight c + (c >> 7) in 256ths
    // stands for c/255. The worst case, (a, b, c) = (0, 240, 135), gives 128 for 127.06.
    long long worst = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b)
            for (int c = 0; c < 256; ++c) {
                const int t = combine(a, b, c, 0, plain, Channel::Colour);
                const long long error = std::llabs(255LL * t - (255LL * a + (b - a) * c));
                worst = std::max(worst, error);
            }
    EXPECT_EQ(worst, 240);
    EXPECT_EQ(combine(0, 240, 135, 0, plain, Channel::Colour), 128);
}

TEST(TevArithmetic, TheEndsOfTheLerpAreExact) {
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            EXPECT_EQ(combine(a, b, 0, 0, plain, Channel::Colour), a);
            EXPECT_EQ(combine(a, b, 255, 0, plain, Channel::Colour), b);
            EXPECT_EQ(combine(a, a, b, 0, plain, Channel::Colour), a); // lerp(a, a, c) = a
        }
}

// The formula of docs/targets.md in floor divisions: t = ⌊(p·s + r)/256⌋, the colour's
// subtraction −t and the alpha's ⌊−(p·s + r)/256⌋, result ⌊((d + bias)·s ± t)/h⌋, clamped.
int documented(int a, int b, int c, int d, const StageOp& op, Channel channel) {
    const long long w = c >= 128 ? c + 1 : c; // 255 → 256
    const long long s = op.scale == Scale::Two ? 2 : op.scale == Scale::Four ? 4 : 1;
    const long long h = op.scale == Scale::Half ? 2 : 1;
    const long long r = op.scale == Scale::Half ? 0 : op.subtract ? 127 : 128;
    const long long bias = op.bias == Bias::AddHalf ? 128 : op.bias == Bias::SubtractHalf ? -128 : 0;
    const long long sum = (a * (256 - w) + b * w) * s + r;
    long long term = floor_div(sum, 256);
    if (op.subtract) term = channel == Channel::Colour ? -term : floor_div(-sum, 256);
    const long long result = floor_div((d + bias) * s + term, h);
    const long long low = op.clamp ? 0 : -1024, high = op.clamp ? 255 : 1023;
    return int(std::min(std::max(result, low), high));
}

TEST(TevArithmetic, EveryOperationMatchesTheDocumentedFormula) {
    // Every a and b, every c that changes the weight's rounding, and d across the signed
    // 11-bit range, for each operation, bias, scale, clamp and channel.
    const int ds[] = {-1024, -600, -129, -128, -127, -1, 0, 1, 127, 128, 129, 255, 256, 600, 1023};
    const int cs[] = {0, 1, 2, 63, 64, 127, 128, 129, 191, 254, 255};
    const int bs[] = {0, 1, 2, 127, 128, 200, 254, 255};
    long long checked = 0;
    for (bool subtract : {false, true})
        for (Bias bias : {Bias::Zero, Bias::AddHalf, Bias::SubtractHalf})
            for (Scale scale : {Scale::One, Scale::Two, Scale::Four, Scale::Half})
                for (bool clamp : {true, false})
                    for (Channel channel : {Channel::Colour, Channel::Alpha}) {
                        const StageOp op{subtract, bias, scale, clamp};
                        for (int a = 0; a < 256; ++a)
                            for (int b : bs)
                                for (int c : cs)
                                    for (int d : ds) {
                                        const int got = combine(a, b, c, d, op, channel);
                                        ASSERT_EQ(got, documented(a, b, c, d, op, channel))
                                            << "a " << a << " b " << b << " c " << c << " d " << d << " subtract "
                                            << subtract << " bias " << int(bias) << " scale " << int(scale)
                                            << " clamp " << clamp << " alpha " << (channel == Channel::Alpha);
                                        ++checked;
                                    }
                    }
    EXPECT_EQ(checked, 2LL * 3 * 4 * 2 * 2 * 256 * 8 * 11 * 15);
}

TEST(TevArithmetic, ColourAndAlphaRoundASubtractionApart) {
    // d − lerp: the colour combiner subtracts ⌊(p + 127)/256⌋, the alpha one adds
    // ⌊−(p + 127)/256⌋, one less unless p + 127 is a multiple of 256.
    const StageOp subtract{true, Bias::Zero, Scale::One, true};
    // a = 1, c = 0: p = 256, p + 127 = 383: colour 255 − 1 = 254, alpha 255 − 2 = 253.
    EXPECT_EQ(combine(1, 0, 0, 255, subtract, Channel::Colour), 254);
    EXPECT_EQ(combine(1, 0, 0, 255, subtract, Channel::Alpha), 253);
    // a = 0: p + 127 = 127, colour 255 − 0, alpha 255 + ⌊−127/256⌋ = 254.
    EXPECT_EQ(combine(0, 0, 0, 255, subtract, Channel::Colour), 255);
    EXPECT_EQ(combine(0, 0, 0, 255, subtract, Channel::Alpha), 254);
    // Over every input, unclamped, they agree exactly where p + 127 is a multiple of 256.
    const StageOp unclamped{true, Bias::Zero, Scale::One, false};
    long long agree = 0, expected = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b)
            for (int c = 0; c < 256; ++c) {
                const int w = weight_256(c);
                expected += (a * (256 - w) + b * w + 127) % 256 == 0;
                agree += combine(a, b, c, 255, unclamped, Channel::Colour) == combine(a, b, c, 255, unclamped, Channel::Alpha);
            }
    EXPECT_EQ(agree, expected);
    EXPECT_GT(agree, 0);
}

TEST(TevArithmetic, ScalesBiasesAndClampsAsDocumented) {
    const StageOp twice{false, Bias::Zero, Scale::Two, true};
    EXPECT_EQ(combine(100, 0, 0, 0, twice, Channel::Colour), 200);
    EXPECT_EQ(combine(200, 0, 0, 0, twice, Channel::Colour), 255); // clamped
    const StageOp twice_unclamped{false, Bias::Zero, Scale::Two, false};
    EXPECT_EQ(combine(200, 0, 0, 0, twice_unclamped, Channel::Colour), 400);
    const StageOp quadruple{false, Bias::Zero, Scale::Four, false};
    EXPECT_EQ(combine(255, 0, 0, 1023, quadruple, Channel::Colour), 1023); // the register's top
    const StageOp half{false, Bias::Zero, Scale::Half, true};
    EXPECT_EQ(combine(255, 0, 0, 0, half, Channel::Colour), 127); // ⌊255/2⌋: no rounding at ½
    EXPECT_EQ(combine(255, 0, 0, 255, half, Channel::Colour), 255);
    // ADD_SIGNED's analogue: a + d − 128 with d = b.
    const StageOp signed_add{false, Bias::SubtractHalf, Scale::One, true};
    EXPECT_EQ(combine(200, 0, 0, 100, signed_add, Channel::Colour), 172);
    EXPECT_EQ(combine(10, 0, 0, 20, signed_add, Channel::Colour), 0);
    const StageOp signed_unclamped{false, Bias::SubtractHalf, Scale::One, false};
    EXPECT_EQ(combine(10, 0, 0, 20, signed_unclamped, Channel::Colour), -98);
}

TEST(TevArithmetic, InputsTakeTheirLowBits) {
    // A register of −98 read as a (8 bits) is 158; as d (11 bits) it stays −98.
    EXPECT_EQ(input_8(-98), 158);
    EXPECT_EQ(input_11(-98), -98);
    EXPECT_EQ(input_11(1023), 1023);
    EXPECT_EQ(input_11(1024), -1024);
    EXPECT_EQ(output_8(-98), 158);
    EXPECT_EQ(output_8(300), 44);
    EXPECT_EQ(combine(-98, 0, 0, 0, plain, Channel::Colour), 158);
    for (int value = -1024; value < 1024; ++value) {
        EXPECT_EQ(input_11(value), value);
        EXPECT_EQ(input_8(value), ((value % 256) + 256) % 256);
    }
}

TEST(TevArithmetic, ComparisonsAddCWhereTheyHold) {
    EXPECT_EQ(compare(5, 4, true, 100, 10, true), 110);
    EXPECT_EQ(compare(4, 4, true, 100, 10, true), 10);
    EXPECT_EQ(compare(4, 4, false, 100, 10, true), 110);
    EXPECT_EQ(compare(0x0102, 0x0101, true, 200, 100, true), 255);   // GR16, clamped
    EXPECT_EQ(compare(0x0102, 0x0101, true, 200, 100, false), 300);
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            EXPECT_EQ(compare(a, b, true, 1, 0, true), a > b ? 1 : 0);
            EXPECT_EQ(compare(a, b, false, 1, 0, true), a == b ? 1 : 0);
        }
}

TEST(TevArithmetic, KonstFractionsAreEighthsOf255WithinHalfAnLsb) {
    // 1, 7/8, …, 1/8 of 255: 1/2 is 127.5, stored as 128; the others round to nearest.
    for (std::size_t k = 0; k < konst_fractions.size(); ++k) {
        const double exact = 255.0 * double(8 - k) / 8.0;
        EXPECT_LE(std::abs(konst_fractions[k] - exact), 0.5) << k;
    }
    EXPECT_EQ(konst_fractions[4], 128);
}

} // namespace
} // namespace passplan::runtime::tev
