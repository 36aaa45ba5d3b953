#include "runtime/pixel_convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace passplan::runtime {
namespace {

TEST(PixelConvert, BayerMatrixHoldsEveryThresholdOnce) {
    std::set<int> thresholds;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) thresholds.insert(int(dither_threshold(x + 8, y + 4)));
    EXPECT_EQ(thresholds.size(), 16u);
    EXPECT_EQ(dither_threshold(0, 0), 0u);
    EXPECT_EQ(dither_threshold(1, 0), 8u);
    EXPECT_EQ(dither_threshold(0, 1), 12u);
    EXPECT_EQ(dither_threshold(3, 3), 5u);
}

TEST(PixelConvert, QuantizeFraction) {
    EXPECT_EQ(quantize_fraction(1, 2, 255, Quantization::Nearest, 0), 128u); // 127.5: half up
    EXPECT_EQ(quantize_fraction(1, 2, 255, Quantization::Floor, 0), 127u);
    EXPECT_EQ(quantize_fraction(-3, 2, 255, Quantization::Nearest, 0), 0u);
    EXPECT_EQ(quantize_fraction(3, 2, 31, Quantization::Nearest, 0), 31u);
    // 100/255 into 5 bits: c = 12.157; dithered up only where (t + ½)/16 < 0.157, t ≤ 2.
    for (std::uint32_t threshold = 0; threshold < 16; ++threshold)
        EXPECT_EQ(quantize_fraction(100, 255, 31, Quantization::Dither, threshold), threshold <= 2 ? 13u : 12u);
}

TEST(PixelConvert, DitheringAveragesToTheValueOverATile) {
    for (int bits : {4, 5, 6}) {
        const double max = std::pow(2.0, bits) - 1;
        for (std::uint32_t value = 0; value < 256; ++value) {
            const double c = value * max / 255.0;
            double sum = 0;
            for (std::uint32_t threshold = 0; threshold < 16; ++threshold) {
                const std::uint32_t code = store_from_8(RoundingModel::Exact, value, bits, true, threshold);
                ASSERT_TRUE(code == std::floor(c) || code == std::ceil(c)) << value;
                sum += code;
            }
            ASSERT_NEAR(sum / 16, c, 1.0 / 32 + 1e-12) << bits << " " << value;
        }
    }
}

TEST(PixelConvert, StoreFromEightBitsPerModel) {
    for (std::uint32_t value = 0; value < 256; ++value) {
        ASSERT_EQ(store_from_8(RoundingModel::Exact, value, 5, false, 0), std::floor(value * 31 / 255.0 + 0.5));
        ASSERT_EQ(store_from_8(RoundingModel::Truncate, value, 6, false, 0), std::floor(value * 63 / 255.0));
        ASSERT_EQ(store_from_8(RoundingModel::Llvmpipe, value, 5, true, 7), value >> 3); // no dithering
        ASSERT_EQ(store_from_8(RoundingModel::Llvmpipe, value, 6, false, 0), value >> 2);
        ASSERT_EQ(store_from_8(RoundingModel::Swrast, value, 4, false, 0), value >> 4);
        ASSERT_EQ(store_from_8(RoundingModel::Exact, value, 16, true, 3), value * 257);
        for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate,
                                    RoundingModel::Swrast})
            ASSERT_EQ(store_from_8(model, value, 8, true, 15), value);
    }
    // Rounding and truncation disagree on 52 of the 256 inputs narrowed to 5 bits (docs/precision.md, "Pixel formats").
    int disagreements = 0;
    for (std::uint32_t value = 0; value < 256; ++value)
        if (store_from_8(RoundingModel::Exact, value, 5, false, 0) != (value >> 3)) ++disagreements;
    EXPECT_EQ(disagreements, 52);
}

TEST(PixelConvert, ReadToEightBits) {
    EXPECT_EQ(read_to_8(RoundingModel::Exact, 10, 5), 82u);   // 82.26
    EXPECT_EQ(read_to_8(RoundingModel::Exact, 16, 5), 132u);  // 131.6
    EXPECT_EQ(read_to_8(RoundingModel::Truncate, 16, 5), 131u);
    EXPECT_EQ(read_to_8(RoundingModel::Exact, 1, 1), 255u);
    EXPECT_EQ(read_to_8(RoundingModel::Exact, 257 * 77 + 128, 16), 77u); // 77.498
}

TEST(PixelConvert, Layouts) {
    const FormatLayout rgb565 = layout_of(PixelFormat::Rgb565);
    EXPECT_EQ(rgb565.bits, (std::array<int, 4>{5, 6, 5, 0}));
    EXPECT_FALSE(rgb565.all_8_bit);
    EXPECT_TRUE(layout_of(PixelFormat::Rgb888).all_8_bit);
    EXPECT_TRUE(layout_of(PixelFormat::A8).all_8_bit);
    EXPECT_TRUE(layout_of(PixelFormat::L8).luminance);
    EXPECT_TRUE(layout_of(PixelFormat::Float32).is_float);
    EXPECT_FALSE(layout_of(PixelFormat::Float32).all_8_bit);
    EXPECT_EQ(channel_value(rgb565, 3, 0).code, 1u); // absent alpha reads 1/1
    EXPECT_EQ(channel_value(rgb565, 3, 0).max_code, 1u);
    EXPECT_EQ(channel_value(layout_of(PixelFormat::A8), 0, 9).code, 0u);
    EXPECT_EQ(channel_value(rgb565, 1, 9).max_code, 63u);
}

// The runtime reads the compiler's pixel-format table, row for row.
TEST(PixelConvert, LayoutsAreThePixelFormatTable) {
    for (const PixelFormatInfo& row : pixel_formats) {
        EXPECT_EQ(&layout_of(row.format), &row) << row.name;
        EXPECT_EQ(row.luminance, row.format == PixelFormat::L8) << row.name;
    }
    EXPECT_TRUE(layout_of(PixelFormat::Rgba8888).all_8_bit);
    EXPECT_FALSE(layout_of(PixelFormat::Rgba16).all_8_bit);
    EXPECT_FALSE(layout_of(PixelFormat::Rgba5551).all_8_bit);
}

TEST(PixelConvert, QuantizationOfModels) {
    EXPECT_EQ(quantization_of(RoundingModel::Exact, false), Quantization::Nearest);
    EXPECT_EQ(quantization_of(RoundingModel::Exact, true), Quantization::Dither);
    EXPECT_EQ(quantization_of(RoundingModel::Truncate, false), Quantization::Floor);
    EXPECT_EQ(quantization_of(RoundingModel::Llvmpipe, true), Quantization::Nearest);
}

} // namespace
} // namespace passplan::runtime
