#include "runtime/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace passplan::runtime {

namespace {

// Reads the pipeline's samples in LSB of their channel.
class SampleReader {
public:
    explicit SampleReader(const MeasuredColors& colors) : colors_(colors) {
        for (int channel = 0; channel < 4; ++channel) {
            const int bits = colors.bits[std::size_t(channel)];
            const bool eight_bit_unit = !colors.values.empty() || bits <= 0 || bits > 16;
            scale_[std::size_t(channel)] = eight_bit_unit ? 255.0 : double((1u << bits) - 1u);
        }
    }

    // 1 LSB of `channel` is 1/scale.
    double scale(int channel) const { return scale_[std::size_t(channel)]; }

    double lsb(std::size_t pixel, int channel) const {
        const std::size_t index = pixel * 4 + std::size_t(channel);
        if (!colors_.values.empty()) return double(colors_.values[index]) * 255.0;
        if (colors_.bits[std::size_t(channel)] <= 0) return channel == 3 ? 255.0 : 0.0; // not stored
        return double(colors_.byte_codes.empty() ? colors_.codes[index] : colors_.byte_codes[index]);
    }

private:
    const MeasuredColors& colors_;
    std::array<double, 4> scale_{};
};

// Snaps to the 1e-9 LSB grid, so that the reference's floating-point noise neither makes
// an exact result look wrong nor moves an error across a histogram edge.
// Dividing by the exact 1e9 (not multiplying by the inexact 1e-9) gives the double nearest
// to the decimal, e.g. exactly 0.5.
double denoised(double error_lsb) {
    constexpr double steps_per_lsb = 1e9;
    static_assert(steps_per_lsb * error_resolution_lsb == 1.0);
    return std::round(error_lsb * steps_per_lsb) / steps_per_lsb;
}

std::size_t pixel_count(const MeasuredColors& colors) {
    return std::size_t(colors.width) * std::size_t(colors.height);
}

void check_sizes(const MeasuredColors& pipeline, const ImageF& image, const char* what) {
    const std::size_t pixels = pixel_count(pipeline);
    const std::size_t stored = !pipeline.values.empty()     ? pipeline.values.size()
                               : !pipeline.byte_codes.empty() ? pipeline.byte_codes.size()
                                                              : pipeline.codes.size();
    const bool pipeline_ok = stored == pixels * 4;
    if (!pipeline_ok) throw std::invalid_argument("measure_error: pipeline colours do not match its size");
    if (image.width != pipeline.width || image.height != pipeline.height || image.rgba.size() != pixels * 4)
        throw std::invalid_argument(std::string("measure_error: ") + what + " image is " +
                                    std::to_string(image.width) + "x" + std::to_string(image.height) +
                                    ", pipeline output is " + std::to_string(pipeline.width) + "x" +
                                    std::to_string(pipeline.height));
}

ChannelMask measured_channels(const MeasuredColors& pipeline, std::optional<ChannelMask> requested) {
    const ChannelMask channels = requested.value_or(pipeline.stored);
    if (!channels[0] && !channels[1] && !channels[2] && !channels[3])
        throw std::invalid_argument("measure_error: no channel to measure");
    return channels;
}

void add_to_histogram(std::vector<HistogramBin>& histogram, double error_lsb) {
    for (HistogramBin& bin : histogram) {
        if (error_lsb <= bin.upper_lsb) {
            ++bin.samples;
            return;
        }
    }
}

} // namespace

MeasuredColors measured_colors(const Framebuffer& framebuffer) {
    const PixelFormatInfo& format = info(framebuffer.format);
    MeasuredColors colors;
    colors.width = framebuffer.width;
    colors.height = framebuffer.height;
    colors.bits = format.bits;
    for (int channel = 0; channel < 4; ++channel) colors.stored[std::size_t(channel)] = format.bits[std::size_t(channel)] > 0;
    if (format.is_float) colors.values = framebuffer.color_float;
    else if (framebuffer.color.wide()) colors.codes = {framebuffer.color.words(), framebuffer.color.size()};
    else colors.byte_codes = {framebuffer.color.bytes(), framebuffer.color.size()};
    return colors;
}

MeasuredColors measured_colors(std::span<const std::uint16_t> codes, std::array<int, 4> bits, int width,
                               int height) {
    MeasuredColors colors;
    colors.width = width;
    colors.height = height;
    colors.bits = bits;
    colors.codes = codes;
    for (int channel = 0; channel < 4; ++channel) colors.stored[std::size_t(channel)] = bits[std::size_t(channel)] > 0;
    return colors;
}

std::vector<HistogramBin> empty_error_histogram() {
    std::vector<HistogramBin> histogram{{0.0, 0.0, 0}, {0.0, 0.5, 0}};
    for (double upper = 1.0; upper <= 128.0; upper *= 2) histogram.push_back({upper / 2, upper, 0});
    histogram.push_back({128.0, std::numeric_limits<double>::infinity(), 0});
    return histogram;
}

ErrorAccumulator::ErrorAccumulator(const MeasuredColors& pipeline, std::optional<ChannelMask> channels, bool with_split)
    : pipeline_(pipeline) {
    metrics_.channels = measured_channels(pipeline, channels);
    metrics_.histogram = empty_error_histogram();
    metrics_.has_split = with_split;
    metrics_.pixels = pixel_count(pipeline);
}

void ErrorAccumulator::add_rows(int row_begin, const ImageF& exact, const ImageF* clamped) {
    if (row_begin != next_row_ || exact.width != pipeline_.width || row_begin + exact.height > pipeline_.height ||
        exact.rgba.size() != std::size_t(exact.width) * std::size_t(exact.height) * 4 ||
        (clamped == nullptr) == metrics_.has_split ||
        (clamped && (clamped->width != exact.width || clamped->height != exact.height || clamped->rgba.size() != exact.rgba.size())))
        throw std::invalid_argument("ErrorAccumulator::add_rows: a band of " + std::to_string(exact.width) + "x" +
                                    std::to_string(exact.height) + " at row " + std::to_string(row_begin) +
                                    " does not continue a " + std::to_string(pipeline_.width) + "x" +
                                    std::to_string(pipeline_.height) + " measure at row " + std::to_string(next_row_));
    next_row_ += exact.height;
    const SampleReader reader(pipeline_);
    const std::size_t first_pixel = std::size_t(row_begin) * std::size_t(pipeline_.width);
    const std::size_t pixels = std::size_t(exact.width) * std::size_t(exact.height);
    for (std::size_t local = 0; local < pixels; ++local) {
        const std::size_t pixel = first_pixel + local;
        bool saturated = false;
        for (int channel = 0; channel < 4; ++channel) {
            if (!metrics_.channels[std::size_t(channel)]) continue;
            const std::size_t index = local * 4 + std::size_t(channel);
            const double scale = reader.scale(channel);
            const double measured_lsb = reader.lsb(pixel, channel);
            const double error_lsb = denoised(std::abs(measured_lsb - exact.rgba[index] * scale));
            ++metrics_.samples;
            error_sum_ += error_lsb;
            squared_lsb_sum_ += error_lsb * error_lsb;
            squared_value_sum_ += (error_lsb / scale) * (error_lsb / scale);
            metrics_.max_lsb = std::max(metrics_.max_lsb, error_lsb);
            add_to_histogram(metrics_.histogram, error_lsb);
            if (!clamped) continue;

            const double clamped_value = clamped->rgba[index];
            saturated = saturated || std::abs(clamped_value - exact.rgba[index]) > saturation_threshold;
            const double rounding_lsb = denoised(std::abs(measured_lsb - clamped_value * scale));
            const double saturation_lsb = denoised(std::abs(clamped_value - exact.rgba[index]) * scale);
            rounding_sum_ += rounding_lsb;
            saturation_sum_ += saturation_lsb;
            metrics_.rounding_max_lsb = std::max(metrics_.rounding_max_lsb, rounding_lsb);
            metrics_.saturation_max_lsb = std::max(metrics_.saturation_max_lsb, saturation_lsb);
        }
        if (saturated) ++metrics_.saturated_pixels;
    }
}

ErrorMetrics ErrorAccumulator::finish() const {
    if (next_row_ != pipeline_.height)
        throw std::invalid_argument("ErrorAccumulator::finish: rows " + std::to_string(next_row_) + " to " +
                                    std::to_string(pipeline_.height) + " were not measured");
    ErrorMetrics metrics = metrics_;
    if (metrics.samples > 0) {
        const double samples = double(metrics.samples);
        metrics.mean_lsb = error_sum_ / samples;
        metrics.rms_lsb = std::sqrt(squared_lsb_sum_ / samples);
        metrics.rounding_mean_lsb = rounding_sum_ / samples;
        metrics.saturation_mean_lsb = saturation_sum_ / samples;
        const double mean_squared_value = squared_value_sum_ / samples;
        if (mean_squared_value > 0) metrics.psnr_db = 10.0 * std::log10(1.0 / mean_squared_value);
    }
    return metrics;
}

ErrorMetrics measure_error(const MeasuredColors& pipeline, const ImageF& exact, const MetricsOptions& options) {
    check_sizes(pipeline, exact, "exact");
    const ImageF* clamped = options.clamped_reference;
    if (clamped) check_sizes(pipeline, *clamped, "clamped reference");
    ErrorAccumulator accumulator(pipeline, options.channels, clamped != nullptr);
    accumulator.add_rows(0, exact, clamped);
    return accumulator.finish();
}

ErrorMetrics measure_error(const Framebuffer& pipeline, const ImageF& exact, const MetricsOptions& options) {
    return measure_error(measured_colors(pipeline), exact, options);
}

ImageF error_image_lsb(const MeasuredColors& pipeline, const ImageF& exact, std::optional<ChannelMask> channels) {
    check_sizes(pipeline, exact, "exact");
    const ChannelMask measured = measured_channels(pipeline, channels);
    const SampleReader reader(pipeline);
    ImageF errors{pipeline.width, pipeline.height, std::vector<double>(exact.rgba.size(), 0.0)};
    for (std::size_t pixel = 0; pixel < pixel_count(pipeline); ++pixel)
        for (int channel = 0; channel < 4; ++channel) {
            if (!measured[std::size_t(channel)]) continue;
            const std::size_t index = pixel * 4 + std::size_t(channel);
            errors.rgba[index] = denoised(std::abs(reader.lsb(pixel, channel) - exact.rgba[index] * reader.scale(channel)));
        }
    return errors;
}

ImageF error_image_lsb(const Framebuffer& pipeline, const ImageF& exact, std::optional<ChannelMask> channels) {
    return error_image_lsb(measured_colors(pipeline), exact, channels);
}

} // namespace passplan::runtime
