#include "raster/sampler.hpp"

#include "support/diagnostic.hpp"

#include <cmath>
#include <cstdint>

namespace passplan::raster {
namespace {

constexpr std::uint32_t weight_one = 1u << filter_weight_bits;                  // 256
constexpr std::uint32_t weight_product_half = (weight_one * weight_one) / 2;    // 32768
constexpr int weight_product_shift = 2 * filter_weight_bits;                    // 16

void check_texture(const runtime::Texture& texture) {
    if (texture.width <= 0 || texture.height <= 0 ||
        texture.texels.size() != std::size_t(texture.width) * std::size_t(texture.height))
        throw InputError("sampler: the texture's size does not match its texels");
}

// Coordinates whose texel index fits an int take the integer path; others (huge or not
// finite) go through wrap_index on doubles.
constexpr double integer_path_limit = 0x1p30;

// wrap_index for an index that fits an int.
inline int wrap_int(int index, int size, WrapMode wrap) {
    if (wrap == WrapMode::ClampToEdge) return index < 0 ? 0 : index >= size ? size - 1 : index;
    if ((size & (size - 1)) == 0) return index & (size - 1); // powers of two, negatives included
    const int remainder = index % size;
    return remainder < 0 ? remainder + size : remainder;
}

// The texel NEAREST selects along one axis: floor(u), wrapped.
inline int nearest_index(double coordinate, int size, WrapMode wrap) {
    const double lower = std::floor(coordinate * double(size));
    if (std::abs(lower) < integer_path_limit) return wrap_int(int(lower), size, wrap);
    return wrap_index(lower, size, wrap);
}

// LINEAR along one axis (§3.7.7): the two texels i0 = floor(u − ½), i1 = i0 + 1 (wrapped)
// and the weight α = frac(u − ½) of i1.
struct LinearAxis {
    int first = 0, second = 0;
    double fraction = 0;
};

inline LinearAxis linear_axis(double coordinate, int size, WrapMode wrap) {
    const double shifted = coordinate * double(size) - 0.5;
    if (std::abs(shifted) < integer_path_limit) {
        const double lower = std::floor(shifted);
        const int index = int(lower);
        return LinearAxis{wrap_int(index, size, wrap), wrap_int(index + 1, size, wrap), shifted - lower};
    }
    if (!std::isfinite(shifted)) {
        const int edge = wrap_index(shifted, size, wrap);
        return LinearAxis{edge, edge, 0.0};
    }
    const double lower = std::floor(shifted);
    return LinearAxis{wrap_index(lower, size, wrap), wrap_index(lower + 1.0, size, wrap), shifted - lower};
}

// α quantized to filter_weight_bits: round(α·256), half up, in 0..256.
inline std::uint32_t quantized_weight(double fraction) {
    return std::uint32_t(std::floor(fraction * double(weight_one) + 0.5));
}

inline runtime::Rgba8 sample_nearest(const runtime::Texture& texture, const SamplerState& sampler, double s, double t) {
    return texture.at(nearest_index(s, texture.width, sampler.wrap_s), nearest_index(t, texture.height, sampler.wrap_t));
}

// passplan's bilinear rule: Σ weight·texel over the four texels with integer weights
// (256−a)(256−b), a(256−b), (256−a)b, ab (sum 65536), rounded once: (sum + 32768) >> 16.
inline runtime::Rgba8 sample_linear(const runtime::Texture& texture, const SamplerState& sampler, double s, double t) {
    const LinearAxis across = linear_axis(s, texture.width, sampler.wrap_s);
    const LinearAxis down = linear_axis(t, texture.height, sampler.wrap_t);
    const std::uint32_t a = quantized_weight(across.fraction), b = quantized_weight(down.fraction);
    const std::uint32_t w00 = (weight_one - a) * (weight_one - b), w10 = a * (weight_one - b);
    const std::uint32_t w01 = (weight_one - a) * b, w11 = a * b;
    const runtime::Rgba8& t00 = texture.at(across.first, down.first);
    const runtime::Rgba8& t10 = texture.at(across.second, down.first);
    const runtime::Rgba8& t01 = texture.at(across.first, down.second);
    const runtime::Rgba8& t11 = texture.at(across.second, down.second);
    runtime::Rgba8 result{};
    for (std::size_t channel = 0; channel < 4; ++channel) {
        const std::uint32_t sum = w00 * t00[channel] + w10 * t10[channel] + w01 * t01[channel] + w11 * t11[channel];
        result[channel] = std::uint8_t((sum + weight_product_half) >> weight_product_shift);
    }
    return result;
}

} // namespace

std::string_view name_of(SampleFilter filter) {
    switch (filter) {
    case SampleFilter::Nearest: return "nearest";
    case SampleFilter::Linear: return "linear";
    }
    return "nearest";
}

std::string_view name_of(WrapMode wrap) {
    switch (wrap) {
    case WrapMode::Repeat: return "repeat";
    case WrapMode::ClampToEdge: return "clamp_to_edge";
    }
    return "repeat";
}

std::optional<SampleFilter> sample_filter_from_name(std::string_view name) {
    if (name == "nearest") return SampleFilter::Nearest;
    if (name == "linear") return SampleFilter::Linear;
    return std::nullopt;
}

std::optional<WrapMode> wrap_mode_from_name(std::string_view name) {
    if (name == "repeat") return WrapMode::Repeat;
    if (name == "clamp_to_edge") return WrapMode::ClampToEdge;
    return std::nullopt;
}

int wrap_index(double index, int size, WrapMode wrap) {
    if (wrap == WrapMode::Repeat) {
        if (!std::isfinite(index)) return 0;
        double remainder = std::fmod(index, double(size)); // exact for integral doubles
        if (remainder < 0) remainder += double(size);
        return int(remainder);
    }
    if (!(index > 0)) return 0; // NaN too
    if (index >= double(size - 1)) return size - 1;
    return int(index);
}

runtime::Rgba8 sample(const runtime::Texture& texture, const SamplerState& sampler, double s, double t) {
    check_texture(texture);
    return sampler.filter == SampleFilter::Nearest ? sample_nearest(texture, sampler, s, t)
                                                   : sample_linear(texture, sampler, s, t);
}

std::array<double, 4> sample_exact(const runtime::Texture& texture, const SamplerState& sampler, double s, double t) {
    check_texture(texture);
    std::array<double, 4> result{};
    if (sampler.filter == SampleFilter::Nearest) {
        const runtime::Rgba8 texel = sample_nearest(texture, sampler, s, t);
        for (std::size_t channel = 0; channel < 4; ++channel) result[channel] = double(texel[channel]) / 255.0;
        return result;
    }
    const LinearAxis across = linear_axis(s, texture.width, sampler.wrap_s);
    const LinearAxis down = linear_axis(t, texture.height, sampler.wrap_t);
    const double alpha = across.fraction, beta = down.fraction;
    const double w00 = (1 - alpha) * (1 - beta), w10 = alpha * (1 - beta), w01 = (1 - alpha) * beta, w11 = alpha * beta;
    const runtime::Rgba8& t00 = texture.at(across.first, down.first);
    const runtime::Rgba8& t10 = texture.at(across.second, down.first);
    const runtime::Rgba8& t01 = texture.at(across.first, down.second);
    const runtime::Rgba8& t11 = texture.at(across.second, down.second);
    for (std::size_t channel = 0; channel < 4; ++channel)
        result[channel] = w00 * (double(t00[channel]) / 255.0) + w10 * (double(t10[channel]) / 255.0) +
                          w01 * (double(t01[channel]) / 255.0) + w11 * (double(t11[channel]) / 255.0);
    return result;
}

void sample_span(const runtime::Texture& texture, const SamplerState& sampler, const double* s, const double* t, int count,
                 runtime::Lanes& out) {
    check_texture(texture);
    auto store = [&out](int lane, const runtime::Rgba8& texel) {
        for (std::size_t channel = 0; channel < 4; ++channel) out.channel[channel][lane] = texel[channel];
    };
    if (sampler.filter == SampleFilter::Nearest) {
        for (int lane = 0; lane < count; ++lane) store(lane, sample_nearest(texture, sampler, s[lane], t[lane]));
    } else {
        for (int lane = 0; lane < count; ++lane) store(lane, sample_linear(texture, sampler, s[lane], t[lane]));
    }
}

} // namespace passplan::raster
