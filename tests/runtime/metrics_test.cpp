#include "runtime/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace passplan::runtime {
namespace {

// An exact image from values given in 8-bit LSB (k means k/255).
ImageF image_in_lsb(int width, int height, std::vector<double> lsb, double scale = 255.0) {
    for (double& value : lsb) value /= scale;
    return ImageF{width, height, std::move(lsb)};
}

std::vector<std::uint64_t> bin_counts(const ErrorMetrics& metrics) {
    std::vector<std::uint64_t> counts;
    for (const HistogramBin& bin : metrics.histogram) counts.push_back(bin.samples);
    return counts;
}

Framebuffer framebuffer_of(PixelFormat format, int width, int height, std::vector<std::uint16_t> codes) {
    Framebuffer framebuffer;
    framebuffer.width = width;
    framebuffer.height = height;
    framebuffer.format = format;
    framebuffer.color = ColorCodes(codes.size(), has_wide_codes(format));
    framebuffer.color.assign(codes);
    return framebuffer;
}

TEST(ErrorHistogram, BinsDoubleFromHalfAnLsb) {
    const std::vector<HistogramBin> histogram = empty_error_histogram();
    const std::vector<std::pair<double, double>> expected{{0, 0},   {0, 0.5},  {0.5, 1},  {1, 2},    {2, 4},
                                                          {4, 8},   {8, 16},   {16, 32},  {32, 64},  {64, 128},
                                                          {128, std::numeric_limits<double>::infinity()}};
    ASSERT_EQ(histogram.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(histogram[i].lower_lsb, expected[i].first) << i;
        EXPECT_EQ(histogram[i].upper_lsb, expected[i].second) << i;
        EXPECT_EQ(histogram[i].samples, 0u) << i;
    }
}

// Two RGBA8 pixels; errors 0, 0.5, 1, 0 and 0, 0, 3, 0 LSB.
const std::vector<std::uint16_t> two_pixels{10, 20, 30, 255, 0, 255, 100, 0};
const ImageF two_pixels_exact = image_in_lsb(2, 1, {10, 20.5, 29, 255, 0, 255, 103, 0});

TEST(MeasureError, SummarisesErrorsInLsb) {
    const Framebuffer framebuffer = framebuffer_of(PixelFormat::Rgba8888, 2, 1, two_pixels);
    const ErrorMetrics metrics = measure_error(framebuffer, two_pixels_exact);
    EXPECT_EQ(metrics.channels, (ChannelMask{true, true, true, true}));
    EXPECT_EQ(metrics.pixels, 2u);
    EXPECT_EQ(metrics.samples, 8u);
    EXPECT_EQ(metrics.max_lsb, 3.0);
    EXPECT_DOUBLE_EQ(metrics.mean_lsb, 4.5 / 8);
    EXPECT_DOUBLE_EQ(metrics.rms_lsb, std::sqrt(10.25 / 8));
    ASSERT_TRUE(metrics.psnr_db.has_value());
    // MSE in value units: (0.25 + 1 + 9) / 8 / 255².
    EXPECT_DOUBLE_EQ(*metrics.psnr_db, 10 * std::log10(8 * 65025.0 / 10.25));
    EXPECT_EQ(bin_counts(metrics), (std::vector<std::uint64_t>{5, 1, 1, 0, 1, 0, 0, 0, 0, 0, 0}));
    EXPECT_FALSE(metrics.has_split);
    EXPECT_EQ(metrics.saturated_pixels, 0u);
}

TEST(MeasureError, SplitsRoundingFromSaturation) {
    // The units clamped blue of pixel 1 to 101 where the exact value is 103: 2 LSB of
    // saturation; the pipeline then rounded to 100, 1 LSB from the clamped value.
    const ImageF clamped = image_in_lsb(2, 1, {10, 20.5, 29, 255, 0, 255, 101, 0});
    const MeasuredColors colors = measured_colors(two_pixels, {8, 8, 8, 8}, 2, 1);
    const ErrorMetrics metrics = measure_error(colors, two_pixels_exact, {&clamped, std::nullopt});
    EXPECT_TRUE(metrics.has_split);
    EXPECT_EQ(metrics.saturated_pixels, 1u);
    EXPECT_EQ(metrics.rounding_max_lsb, 1.0);
    EXPECT_DOUBLE_EQ(metrics.rounding_mean_lsb, 2.5 / 8);
    EXPECT_EQ(metrics.saturation_max_lsb, 2.0);
    EXPECT_DOUBLE_EQ(metrics.saturation_mean_lsb, 2.0 / 8);
    EXPECT_EQ(metrics.max_lsb, 3.0); // the total is unchanged by the split
}

TEST(MeasureError, SaturationBelowTheThresholdIsNotCounted) {
    ImageF exact = image_in_lsb(1, 1, {10, 20, 30, 40});
    ImageF clamped = exact;
    clamped.rgba[0] += 0.5e-9;
    const std::vector<std::uint16_t> codes{10, 20, 30, 40};
    const MeasuredColors colors = measured_colors(codes, {8, 8, 8, 8}, 1, 1);
    EXPECT_EQ(measure_error(colors, exact, {&clamped, std::nullopt}).saturated_pixels, 0u);
    clamped.rgba[0] += 1e-9;
    EXPECT_EQ(measure_error(colors, exact, {&clamped, std::nullopt}).saturated_pixels, 1u);
}

TEST(MeasureError, IdenticalImagesHaveNoPsnr) {
    std::vector<std::uint16_t> codes(4 * 256);
    std::vector<double> lsb(4 * 256);
    for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = std::uint16_t(i / 4), lsb[i] = double(i / 4);
    const ErrorMetrics metrics = measure_error(measured_colors(codes, {8, 8, 8, 8}, 16, 16), image_in_lsb(16, 16, lsb));
    EXPECT_EQ(metrics.max_lsb, 0.0); // k/255·255 is not always k in doubles: the noise is snapped away
    EXPECT_EQ(metrics.mean_lsb, 0.0);
    EXPECT_EQ(metrics.rms_lsb, 0.0);
    EXPECT_FALSE(metrics.psnr_db.has_value());
    EXPECT_EQ(bin_counts(metrics), (std::vector<std::uint64_t>{1024, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(MeasureError, Rgb565MeasuresEachChannelInItsOwnLsb) {
    // Red 31 of 31 is exact; green 32 against 32.5/63 is 0.5 LSB; blue 0 against 1/31 is 1 LSB.
    // Alpha is not stored: not measured.
    const Framebuffer framebuffer = framebuffer_of(PixelFormat::Rgb565, 1, 1, {31, 32, 0, 0});
    const ImageF exact{1, 1, {1.0, 32.5 / 63, 1.0 / 31, 0.25}};
    const ErrorMetrics metrics = measure_error(framebuffer, exact);
    EXPECT_EQ(metrics.channels, (ChannelMask{true, true, true, false}));
    EXPECT_EQ(metrics.samples, 3u);
    EXPECT_EQ(metrics.max_lsb, 1.0);
    EXPECT_DOUBLE_EQ(metrics.mean_lsb, 1.5 / 3);
    EXPECT_DOUBLE_EQ(metrics.rms_lsb, std::sqrt(1.25 / 3));
    const double mse = ((0.5 / 63) * (0.5 / 63) + (1.0 / 31) * (1.0 / 31)) / 3;
    EXPECT_DOUBLE_EQ(*metrics.psnr_db, 10 * std::log10(1 / mse));
    EXPECT_EQ(bin_counts(metrics), (std::vector<std::uint64_t>{1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(MeasureError, ChannelMaskSelectsChannels) {
    const Framebuffer framebuffer = framebuffer_of(PixelFormat::Rgba8888, 2, 1, two_pixels);
    MetricsOptions options;
    options.channels = ChannelMask{false, false, true, false};
    const ErrorMetrics blue = measure_error(framebuffer, two_pixels_exact, options);
    EXPECT_EQ(blue.samples, 2u);
    EXPECT_EQ(blue.max_lsb, 3.0);
    EXPECT_DOUBLE_EQ(blue.mean_lsb, 2.0);
    options.channels = ChannelMask{true, false, false, true};
    const ErrorMetrics red_alpha = measure_error(framebuffer, two_pixels_exact, options);
    EXPECT_EQ(red_alpha.max_lsb, 0.0);
    EXPECT_FALSE(red_alpha.psnr_db.has_value());
}

TEST(MeasureError, AlphaThatIsNotStoredReadsAsOne) {
    const Framebuffer framebuffer = framebuffer_of(PixelFormat::Rgb888, 1, 1, {0, 0, 0, 0});
    MetricsOptions options;
    options.channels = ChannelMask{false, false, false, true};
    EXPECT_EQ(measure_error(framebuffer, ImageF{1, 1, {0, 0, 0, 0.5}}, options).max_lsb, 127.5);
}

TEST(MeasureError, Float32IsMeasuredInEightBitLsb) {
    Framebuffer framebuffer;
    framebuffer.width = 2;
    framebuffer.height = 1;
    framebuffer.format = PixelFormat::Float32;
    framebuffer.color_float = {0.5f, 0.25f, 1.0f, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    const ImageF exact{2, 1, {0.5 + 2.0 / 255, 0.25, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0}};
    const ErrorMetrics metrics = measure_error(framebuffer, exact);
    EXPECT_EQ(metrics.samples, 8u);
    EXPECT_EQ(metrics.max_lsb, 2.0);
    EXPECT_EQ(bin_counts(metrics), (std::vector<std::uint64_t>{7, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(MeasureError, SixteenBitCodesUseTheirOwnLsb) {
    const std::vector<std::uint16_t> codes{65535, 0, 1000, 300};
    const MeasuredColors colors = measured_colors(codes, {16, 16, 16, 16}, 1, 1);
    const ImageF exact = image_in_lsb(1, 1, {65535, 200, 1000, 0}, 65535.0);
    const ErrorMetrics metrics = measure_error(colors, exact);
    EXPECT_EQ(metrics.max_lsb, 300.0);
    EXPECT_EQ(bin_counts(metrics), (std::vector<std::uint64_t>{2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2}));
}

TEST(MeasureError, RejectsMismatchedImages) {
    const Framebuffer framebuffer = framebuffer_of(PixelFormat::Rgba8888, 2, 1, two_pixels);
    EXPECT_THROW(measure_error(framebuffer, image_in_lsb(1, 2, {0, 0, 0, 0, 0, 0, 0, 0})), std::invalid_argument);
    const ImageF small{1, 1, {0, 0, 0, 0}};
    EXPECT_THROW(measure_error(framebuffer, two_pixels_exact, {&small, std::nullopt}), std::invalid_argument);
    const Framebuffer short_buffer = framebuffer_of(PixelFormat::Rgba8888, 2, 1, {1, 2, 3});
    EXPECT_THROW(measure_error(short_buffer, two_pixels_exact), std::invalid_argument);
    EXPECT_THROW(measure_error(framebuffer, two_pixels_exact, {nullptr, ChannelMask{false, false, false, false}}),
                 std::invalid_argument);
}

TEST(ErrorImage, HoldsTheErrorOfEverySampleInLsb) {
    const MeasuredColors colors = measured_colors(two_pixels, {8, 8, 8, 0}, 2, 1);
    const ImageF errors = error_image_lsb(colors, two_pixels_exact);
    EXPECT_EQ(errors.width, 2);
    EXPECT_EQ(errors.height, 1);
    // Alpha is not stored (0 bits): not measured, so 0.
    EXPECT_EQ(errors.rgba, (std::vector<double>{0, 0.5, 1, 0, 0, 0, 3, 0}));
    const ImageF green = error_image_lsb(colors, two_pixels_exact, ChannelMask{false, true, false, false});
    EXPECT_EQ(green.rgba, (std::vector<double>{0, 0.5, 0, 0, 0, 0, 0, 0}));
    // A framebuffer's view measures the channels its format stores.
    const Framebuffer rgb565 = framebuffer_of(PixelFormat::Rgb565, 1, 1, {31, 32, 0, 0});
    EXPECT_EQ(error_image_lsb(rgb565, ImageF{1, 1, {1.0, 32.5 / 63, 1.0 / 31, 0.25}}).rgba,
              (std::vector<double>{0, 0.5, 1, 0}));
}

} // namespace
} // namespace passplan::runtime

namespace passplan::runtime {
namespace {

// Bands of rows measure the same, bit for bit, as the whole image, whatever the band size,
// and refuse bands out of order.
TEST(ErrorAccumulator, BandsGiveTheWholeImagesMetrics) {
    const int width = 7, height = 10;
    std::vector<std::uint16_t> codes;
    std::vector<double> exact_lsb, clamped_lsb;
    for (int i = 0; i < width * height * 4; ++i) {
        codes.push_back(std::uint16_t((i * 37) % 256));
        exact_lsb.push_back(((i * 37) % 256) + ((i * 13) % 17) / 8.0 - 1.0);
        clamped_lsb.push_back(std::clamp(exact_lsb.back(), 0.0, 255.0));
    }
    const Framebuffer framebuffer = framebuffer_of(PixelFormat::Rgba8888, width, height, codes);
    const ImageF exact = image_in_lsb(width, height, exact_lsb), clamped = image_in_lsb(width, height, clamped_lsb);
    MetricsOptions options;
    options.clamped_reference = &clamped;
    const ErrorMetrics whole = measure_error(framebuffer, exact, options);
    auto rows_of = [&](const ImageF& image, int begin, int end) {
        return ImageF{width, end - begin,
                      std::vector<double>(image.rgba.begin() + std::ptrdiff_t(begin) * width * 4,
                                          image.rgba.begin() + std::ptrdiff_t(end) * width * 4)};
    };
    for (int band = 1; band <= height; ++band) {
        ErrorAccumulator accumulator(measured_colors(framebuffer), std::nullopt, true);
        for (int row = 0; row < height; row += band) {
            const int end = std::min(height, row + band);
            const ImageF clamped_rows = rows_of(clamped, row, end);
            accumulator.add_rows(row, rows_of(exact, row, end), &clamped_rows);
        }
        const ErrorMetrics banded = accumulator.finish();
        EXPECT_EQ(banded.max_lsb, whole.max_lsb) << band;
        EXPECT_EQ(banded.mean_lsb, whole.mean_lsb) << band;
        EXPECT_EQ(banded.rms_lsb, whole.rms_lsb) << band;
        EXPECT_EQ(banded.psnr_db, whole.psnr_db) << band;
        EXPECT_EQ(bin_counts(banded), bin_counts(whole)) << band;
        EXPECT_EQ(banded.saturated_pixels, whole.saturated_pixels) << band;
        EXPECT_EQ(banded.rounding_mean_lsb, whole.rounding_mean_lsb) << band;
        EXPECT_EQ(banded.saturation_max_lsb, whole.saturation_max_lsb) << band;
        EXPECT_EQ(banded.samples, whole.samples) << band;
    }
    EXPECT_GT(whole.saturated_pixels, 0u);

    ErrorAccumulator skipping(measured_colors(framebuffer), std::nullopt, false);
    EXPECT_THROW(skipping.add_rows(2, rows_of(exact, 2, 4), nullptr), std::invalid_argument);
    skipping.add_rows(0, rows_of(exact, 0, 4), nullptr);
    EXPECT_THROW(skipping.finish(), std::invalid_argument);
}

} // namespace
} // namespace passplan::runtime
