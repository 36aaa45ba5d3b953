#pragma once
// Measured error of a pipeline's output against the exact evaluation, in LSB of the output
// format: 1 LSB of a channel stored in b bits is 1/(2^b − 1) (1/255 for 8 bits, 1/31 for
// rgb565 red). float32 output has no LSB of its own and is measured in 8-bit LSB (1/255).
//
// Three images take part (docs/bindings.md, "Metrics"):
//   pipeline — what the fixed-function units produced (codes of the framebuffer format);
//   exact    — the expression's real value, clamped once at the output;
//   clamped  — optional: clamped wherever the plan's units clamp, but never rounded.
// error = |pipeline − exact|, split into rounding error = |pipeline − clamped| and
// saturation error = |clamped − exact|. docs/bindings.md, "Metrics", gives every formula.

#include "runtime/image.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace passplan::runtime {

// Which of r, g, b, a are measured.
using ChannelMask = std::array<bool, 4>;

// Every error is rounded to a multiple of this many LSB: finer differences are the
// floating-point noise of the reference (k/255·255 need not be exactly k).
inline constexpr double error_resolution_lsb = 1e-9;
// A pixel is saturated where clamped and exact differ by more than this (in value units).
inline constexpr double saturation_threshold = 1e-9;

// What the pipeline produced: 4 integer codes per pixel with their bits per channel, or
// (float formats) 4 floats per pixel. A channel of 0 bits is not stored and reads back as
// it does from a framebuffer: alpha as 1, colour as 0, measured in 8-bit LSB.
struct MeasuredColors {
    int width = 0;
    int height = 0;
    std::array<int, 4> bits{8, 8, 8, 8};
    std::span<const std::uint16_t> codes; // 4·width·height, integer formats
    std::span<const std::uint8_t> byte_codes; // the same as a framebuffer's bytes, used instead when not empty
    std::span<const float> values;        // 4·width·height, used instead when not empty
    ChannelMask stored{true, true, true, true}; // the channels the format stores
};

// A view of a framebuffer's colour (its codes, or color_float for float32).
MeasuredColors measured_colors(const Framebuffer& framebuffer);
// A view of RGBA codes in `bits` per channel (a channel of 0 bits is not stored).
MeasuredColors measured_colors(std::span<const std::uint16_t> codes, std::array<int, 4> bits, int width,
                               int height);

// One histogram bin: samples whose |error| lies in (lower_lsb, upper_lsb]; the first bin
// holds exactly 0 (lower = upper = 0) and the last bin's upper bound is infinity.
struct HistogramBin {
    double lower_lsb = 0;
    double upper_lsb = 0;
    std::uint64_t samples = 0;
};

// The bin edges: 0 | (0, 0.5] | (0.5, 1] | (1, 2] | (2, 4] | … | (64, 128] | (128, ∞).
std::vector<HistogramBin> empty_error_histogram();

struct ErrorMetrics {
    ChannelMask channels{};         // the channels measured
    std::uint64_t pixels = 0;
    std::uint64_t samples = 0;      // pixels × measured channels
    double max_lsb = 0;
    double mean_lsb = 0;
    double rms_lsb = 0;
    // 10·log10(1 / MSE), MSE of the errors in value units (error_lsb / (2^b − 1)); absent
    // when every error is 0 (infinite PSNR; reports print null).
    std::optional<double> psnr_db;
    std::vector<HistogramBin> histogram; // of |error| per sample
    // Filled only when a clamped reference was given:
    bool has_split = false;
    std::uint64_t saturated_pixels = 0; // pixels where clamped ≠ exact in a measured channel
    double rounding_max_lsb = 0;        // max |pipeline − clamped|
    double rounding_mean_lsb = 0;
    double saturation_max_lsb = 0;      // max |clamped − exact|
    double saturation_mean_lsb = 0;
};

struct MetricsOptions {
    const ImageF* clamped_reference = nullptr; // enables the rounding/saturation split
    std::optional<ChannelMask> channels;       // default: the channels the format stores
};

// The metrics gathered band by band of rows, so that the references need not be held whole:
// add_rows(y, exact, clamped) takes the references of rows y … y + exact.height − 1, bands
// in order from the top. The result is the same, bit for bit, as one measure_error.
class ErrorAccumulator {
public:
    // `with_split`: every band brings a clamped reference too.
    ErrorAccumulator(const MeasuredColors& pipeline, std::optional<ChannelMask> channels, bool with_split);
    void add_rows(int row_begin, const ImageF& exact, const ImageF* clamped);
    ErrorMetrics finish() const;

private:
    MeasuredColors pipeline_;
    ErrorMetrics metrics_;
    int next_row_ = 0;
    double error_sum_ = 0, squared_lsb_sum_ = 0, squared_value_sum_ = 0, rounding_sum_ = 0, saturation_sum_ = 0;
};

// Throws std::invalid_argument when the images differ in size or no channel is measured.
ErrorMetrics measure_error(const MeasuredColors& pipeline, const ImageF& exact, const MetricsOptions& options = {});
ErrorMetrics measure_error(const Framebuffer& pipeline, const ImageF& exact, const MetricsOptions& options = {});

// |pipeline − exact| in LSB per pixel and channel, for a heat map; channels not measured
// hold 0.
ImageF error_image_lsb(const MeasuredColors& pipeline, const ImageF& exact,
                       std::optional<ChannelMask> channels = std::nullopt);
ImageF error_image_lsb(const Framebuffer& pipeline, const ImageF& exact,
                       std::optional<ChannelMask> channels = std::nullopt);

} // namespace passplan::runtime
