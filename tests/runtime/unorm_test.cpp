#include "runtime/unorm.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passplan::runtime {
namespace {

TEST(Unorm, Div255RoundIsRoundToNearestOverItsRange) {
    for (std::uint32_t x = 0; x <= 65662; ++x)
        ASSERT_EQ(div255_round(x), std::uint32_t(std::floor(x / 255.0 + 0.5))) << x;
    EXPECT_NE(div255_round(65663), std::uint32_t(std::floor(65663 / 255.0 + 0.5)));
}

TEST(Unorm, Div255FloorIsFloorOverItsRange) {
    for (std::uint32_t x = 0; x <= 65789; ++x) ASSERT_EQ(div255_floor(x), x / 255) << x;
}

TEST(Unorm, MulNormDiffersFromRoundedProductOnExactly24Pairs) {
    int differences = 0;
    for (std::uint32_t a = 0; a < 256; ++a)
        for (std::uint32_t b = 0; b < 256; ++b) {
            const double product = double(a) * double(b);
            const auto reference = std::uint32_t(std::floor((product + std::floor(product / 256.0) + 128.0) / 256.0));
            ASSERT_EQ(mul_norm(a, b), reference);
            if (mul_norm(a, b) != std::uint32_t(std::floor(product / 255.0 + 0.5))) ++differences;
        }
    EXPECT_EQ(differences, 24);
    EXPECT_EQ(mul_norm(152, 229), 136u); // 152·229/255 = 136.502 rounds to 137
}

TEST(Unorm, SwrastProductIsExactAtTheEnds) {
    for (std::uint32_t a = 0; a < 256; ++a) {
        EXPECT_EQ(swrast_product(a, 255), a);
        EXPECT_EQ(swrast_product(a, 0), 0u);
        for (std::uint32_t b = 0; b < 256; ++b)
            ASSERT_EQ(swrast_product(a, b), std::uint32_t(std::floor(a * (b + 1.0) / 256.0)));
    }
}

TEST(Unorm, WideningAndNarrowingMatchRealArithmetic) {
    for (int bits : {1, 2, 4, 5, 6, 8, 16}) {
        const double max = std::pow(2.0, bits) - 1;
        for (std::uint32_t code = 0; code <= std::uint32_t(max); ++code) {
            ASSERT_EQ(widen_to_8(code, bits), std::uint32_t(std::floor(code * 255.0 / max + 0.5))) << bits;
            ASSERT_EQ(widen_to_8_floor(code, bits), std::uint32_t(std::floor(code * 255.0 / max))) << bits;
        }
        for (std::uint32_t value = 0; value < 256; ++value) {
            ASSERT_EQ(narrow_from_8(value, bits), std::uint32_t(std::floor(value * max / 255.0 + 0.5))) << bits;
            ASSERT_EQ(narrow_from_8_floor(value, bits), std::uint32_t(std::floor(value * max / 255.0))) << bits;
        }
    }
    EXPECT_EQ(narrow_from_8_shift(255, 5), 31u);
    EXPECT_EQ(narrow_from_8_shift(7, 5), 0u);
    EXPECT_EQ(narrow_from_8_shift(200, 6), 50u);
    EXPECT_EQ(narrow_from_8_shift(3, 16), 771u);
    // Widening 5 bits by rounding differs from bit replication at k = 3, 7, 24, 28 (docs/precision.md, "Pixel formats").
    int replication_differences = 0;
    for (std::uint32_t k = 0; k < 32; ++k)
        if (widen_to_8(k, 5) != ((k << 3) | (k >> 2))) ++replication_differences;
    EXPECT_EQ(replication_differences, 4);
}

} // namespace
} // namespace passplan::runtime
