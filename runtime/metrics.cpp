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
        return double(colors_.codes[index]);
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
    const bool pipeline_ok = pipeline.values.empty() ? pipeline.codes.size() == pixels * 4
                                                     : pipeline.values.size() == pixels * 4;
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
    else colors.codes = framebuffer.color;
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

ErrorMetrics measure_error(const MeasuredColors& pipeline, const ImageF& exact, const MetricsOptions& options) {
    check_sizes(pipeline, exact, "exact");
    const ImageF* clamped = options.clamped_reference;
    if (clamped) check_sizes(pipeline, *clamped, "clamped reference");

    ErrorMetrics metrics;
    metrics.channels = measured_channels(pipeline, options.channels);
    metrics.histogram = empty_error_histogram();
    metrics.has_split = clamped != nullptr;
    const SampleReader reader(pipeline);
    const std::size_t pixels = pixel_count(pipeline);
    metrics.pixels = pixels;

    double error_sum = 0, squared_lsb_sum = 0, squared_value_sum = 0, rounding_sum = 0, saturation_sum = 0;
    for (std::size_t pixel = 0; pixel < pixels; ++pixel) {
        bool saturated = false;
        for (int channel = 0; channel < 4; ++channel) {
            if (!metrics.channels[std::size_t(channel)]) continue;
            const std::size_t index = pixel * 4 + std::size_t(channel);
            const double scale = reader.scale(channel);
            const double measured_lsb = reader.lsb(pixel, channel);
            const double error_lsb = denoised(std::abs(measured_lsb - exact.rgba[index] * scale));
            ++metrics.samples;
            error_sum += error_lsb;
            squared_lsb_sum += error_lsb * error_lsb;
            squared_value_sum += (error_lsb / scale) * (error_lsb / scale);
            metrics.max_lsb = std::max(metrics.max_lsb, error_lsb);
            add_to_histogram(metrics.histogram, error_lsb);
            if (!clamped) continue;

            const double clamped_value = clamped->rgba[index];
            saturated = saturated || std::abs(clamped_value - exact.rgba[index]) > saturation_threshold;
            const double rounding_lsb = denoised(std::abs(measured_lsb - clamped_value * scale));
            const double saturation_lsb = denoised(std::abs(clamped_value - exact.rgba[index]) * scale);
            rounding_sum += rounding_lsb;
            saturation_sum += saturation_lsb;
            metrics.rounding_max_lsb = std::max(metrics.rounding_max_lsb, rounding_lsb);
            metrics.saturation_max_lsb = std::max(metrics.saturation_max_lsb, saturation_lsb);
        }
        if (saturated) ++metrics.saturated_pixels;
    }

    if (metrics.samples > 0) {
        const double samples = double(metrics.samples);
        metrics.mean_lsb = error_sum / samples;
        metrics.rms_lsb = std::sqrt(squared_lsb_sum / samples);
        metrics.rounding_mean_lsb = rounding_sum / samples;
        metrics.saturation_mean_lsb = saturation_sum / samples;
        const double mean_squared_value = squared_value_sum / samples;
        if (mean_squared_value > 0) metrics.psnr_db = 10.0 * std::log10(1.0 / mean_squared_value);
    }
    return metrics;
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
