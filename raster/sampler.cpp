#include "raster/sampler.hpp"

#include "raster/mipmap.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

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

// Every level valid and of the size the chain gives it (raster/mipmap.hpp).
void check_chain(std::span<const runtime::Texture> levels, const SamplerState& sampler) {
    if (levels.empty()) throw InputError("sampler: a texture needs at least one level");
    if (sampler.mag_filter != SampleFilter::Nearest && sampler.mag_filter != SampleFilter::Linear)
        throw InputError("sampler: the magnification filter must be nearest or linear, not " +
                         std::string(name_of(sampler.mag_filter)));
    check_texture(levels[0]);
    for (std::size_t index = 1; index < levels.size(); ++index) {
        const runtime::Texture& level = levels[index];
        check_texture(level);
        const LevelSize size = mipmap_level_size(levels[0].width, levels[0].height, int(index));
        if (level.width != size.width || level.height != size.height)
            throw InputError("sampler: mipmap level " + std::to_string(index) + " is " + std::to_string(level.width) +
                             "x" + std::to_string(level.height) + ", not " + std::to_string(size.width) + "x" +
                             std::to_string(size.height));
    }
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

// The filter within one level: NEAREST or LINEAR.
inline runtime::Rgba8 sample_level(const runtime::Texture& level, SampleFilter filter, const SamplerState& sampler,
                                   double s, double t) {
    return filter == SampleFilter::Nearest ? sample_nearest(level, sampler, s, t) : sample_linear(level, sampler, s, t);
}

std::array<double, 4> exact_level(const runtime::Texture& level, SampleFilter filter, const SamplerState& sampler,
                                  double s, double t) {
    std::array<double, 4> result{};
    if (filter == SampleFilter::Nearest) {
        const runtime::Rgba8 texel = sample_nearest(level, sampler, s, t);
        for (std::size_t channel = 0; channel < 4; ++channel) result[channel] = double(texel[channel]) / 255.0;
        return result;
    }
    const LinearAxis across = linear_axis(s, level.width, sampler.wrap_s);
    const LinearAxis down = linear_axis(t, level.height, sampler.wrap_t);
    const double alpha = across.fraction, beta = down.fraction;
    const double w00 = (1 - alpha) * (1 - beta), w10 = alpha * (1 - beta), w01 = (1 - alpha) * beta, w11 = alpha * beta;
    const runtime::Rgba8& t00 = level.at(across.first, down.first);
    const runtime::Rgba8& t10 = level.at(across.second, down.first);
    const runtime::Rgba8& t01 = level.at(across.first, down.second);
    const runtime::Rgba8& t11 = level.at(across.second, down.second);
    for (std::size_t channel = 0; channel < 4; ++channel)
        result[channel] = w00 * (double(t00[channel]) / 255.0) + w10 * (double(t10[channel]) / 255.0) +
                          w01 * (double(t01[channel]) / 255.0) + w11 * (double(t11[channel]) / 255.0);
    return result;
}

// passplan's level blend: the two levels' 8-bit results mixed with the weight of the second
// quantized to 8 bits, c = round(f·256), and rounded once: ((256 − c)·τ1 + c·τ2 + 128) >> 8.
inline runtime::Rgba8 sample_selected(std::span<const runtime::Texture> levels, const SamplerState& sampler,
                                      const LevelSelection& selection, double s, double t) {
    const std::uint32_t c = quantized_weight(selection.second_weight);
    if (c == 0) return sample_level(levels[std::size_t(selection.level)], selection.filter, sampler, s, t);
    if (c == weight_one) return sample_level(levels[std::size_t(selection.second_level)], selection.filter, sampler, s, t);
    const runtime::Rgba8 first = sample_level(levels[std::size_t(selection.level)], selection.filter, sampler, s, t);
    const runtime::Rgba8 second = sample_level(levels[std::size_t(selection.second_level)], selection.filter, sampler, s, t);
    runtime::Rgba8 result{};
    for (std::size_t channel = 0; channel < 4; ++channel)
        result[channel] = std::uint8_t(((weight_one - c) * first[channel] + c * second[channel] + weight_one / 2) >>
                                       filter_weight_bits);
    return result;
}

SampleFilter within_level(SampleFilter filter) {
    switch (filter) {
    case SampleFilter::Nearest:
    case SampleFilter::NearestMipmapNearest:
    case SampleFilter::NearestMipmapLinear: return SampleFilter::Nearest;
    case SampleFilter::Linear:
    case SampleFilter::LinearMipmapNearest:
    case SampleFilter::LinearMipmapLinear: return SampleFilter::Linear;
    }
    return SampleFilter::Nearest;
}

inline void store(runtime::Lanes& out, int lane, const runtime::Rgba8& texel) {
    for (std::size_t channel = 0; channel < 4; ++channel) out.channel[channel][lane] = texel[channel];
}

// The magnification filter on one level, chosen once for the span.
void magnified_span(const runtime::Texture& texture, const SamplerState& sampler, const double* s, const double* t,
                    int count, runtime::Lanes& out) {
    if (within_level(sampler.mag_filter) == SampleFilter::Nearest) {
        for (int lane = 0; lane < count; ++lane) store(out, lane, sample_nearest(texture, sampler, s[lane], t[lane]));
    } else {
        for (int lane = 0; lane < count; ++lane) store(out, lane, sample_linear(texture, sampler, s[lane], t[lane]));
    }
}

} // namespace

std::string_view name_of(SampleFilter filter) {
    switch (filter) {
    case SampleFilter::Nearest: return "nearest";
    case SampleFilter::Linear: return "linear";
    case SampleFilter::NearestMipmapNearest: return "nearest_mipmap_nearest";
    case SampleFilter::LinearMipmapNearest: return "linear_mipmap_nearest";
    case SampleFilter::NearestMipmapLinear: return "nearest_mipmap_linear";
    case SampleFilter::LinearMipmapLinear: return "linear_mipmap_linear";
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
    for (SampleFilter filter : {SampleFilter::Nearest, SampleFilter::Linear, SampleFilter::NearestMipmapNearest,
                                SampleFilter::LinearMipmapNearest, SampleFilter::NearestMipmapLinear,
                                SampleFilter::LinearMipmapLinear})
        if (name == name_of(filter)) return filter;
    return std::nullopt;
}

std::optional<WrapMode> wrap_mode_from_name(std::string_view name) {
    if (name == "repeat") return WrapMode::Repeat;
    if (name == "clamp_to_edge") return WrapMode::ClampToEdge;
    return std::nullopt;
}

bool uses_mipmaps(SampleFilter filter) { return filter != SampleFilter::Nearest && filter != SampleFilter::Linear; }

bool needs_level_of_detail(const SamplerState& sampler) {
    return uses_mipmaps(sampler.min_filter) || sampler.min_filter != sampler.mag_filter;
}

double switch_over_point(const SamplerState& sampler) {
    const bool nearest_mipmap = sampler.min_filter == SampleFilter::NearestMipmapNearest ||
                                sampler.min_filter == SampleFilter::NearestMipmapLinear;
    return sampler.mag_filter == SampleFilter::Linear && nearest_mipmap ? 0.5 : 0.0;
}

double level_of_detail(int width, int height, double ds_dx, double ds_dy, double dt_dx, double dt_dy) {
    const double ux = double(width) * ds_dx, vx = double(height) * dt_dx;
    const double uy = double(width) * ds_dy, vy = double(height) * dt_dy;
    const double across = ux * ux + vx * vx, down = uy * uy + vy * vy;
    // A NaN on either side gives NaN, which select_levels treats as magnified.
    const double rho_squared = std::isnan(across) || std::isnan(down) ? across + down : std::max(across, down);
    return 0.5 * std::log2(rho_squared);
}

LevelSelection select_levels(const SamplerState& sampler, int level_count, double lambda) {
    LevelSelection selection;
    const int last = std::max(level_count, 1) - 1; // q
    if (!(lambda > switch_over_point(sampler))) {
        selection.filter = within_level(sampler.mag_filter);
        return selection;
    }
    selection.magnified = false;
    selection.filter = within_level(sampler.min_filter);
    switch (sampler.min_filter) {
    case SampleFilter::Nearest:
    case SampleFilter::Linear: break;
    case SampleFilter::NearestMipmapNearest:
    case SampleFilter::LinearMipmapNearest:
        // ⌈λ + ½⌉ − 1 = ⌈λ − ½⌉; λ − ½ is exact in double for λ ≥ ½, λ + ½ need not be.
        if (lambda <= 0.5) selection.level = 0;
        else if (lambda > double(last) + 0.5) selection.level = last;
        else selection.level = int(std::ceil(lambda - 0.5));
        selection.second_level = selection.level;
        break;
    case SampleFilter::NearestMipmapLinear:
    case SampleFilter::LinearMipmapLinear:
        if (lambda >= double(last)) {
            selection.level = selection.second_level = last;
        } else {
            const double whole = std::floor(lambda);
            selection.level = int(whole);
            selection.second_level = selection.level + 1;
            selection.second_weight = lambda - whole;
        }
        break;
    }
    return selection;
}

double sampling_error_bound(const SamplerState& sampler) {
    const auto bound = [](SampleFilter filter) {
        const double level = within_level(filter) == SampleFilter::Linear ? 0.5 + 255.0 / 256 : 0.0;
        const bool blends = filter == SampleFilter::NearestMipmapLinear || filter == SampleFilter::LinearMipmapLinear;
        return blends ? 0.5 + level + 255.0 / 512 : level;
    };
    return std::max(bound(sampler.mag_filter), bound(sampler.min_filter));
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

runtime::Rgba8 sample(std::span<const runtime::Texture> levels, const SamplerState& sampler, double s, double t,
                      double lambda) {
    check_chain(levels, sampler);
    return sample_selected(levels, sampler, select_levels(sampler, int(levels.size()), lambda), s, t);
}

runtime::Rgba8 sample(const runtime::Texture& texture, const SamplerState& sampler, double s, double t) {
    const std::span<const runtime::Texture> levels(&texture, 1);
    check_chain(levels, sampler);
    return sample_level(texture, within_level(sampler.mag_filter), sampler, s, t);
}

std::array<double, 4> sample_exact(std::span<const runtime::Texture> levels, const SamplerState& sampler, double s,
                                   double t, double lambda) {
    check_chain(levels, sampler);
    const LevelSelection selection = select_levels(sampler, int(levels.size()), lambda);
    std::array<double, 4> result = exact_level(levels[std::size_t(selection.level)], selection.filter, sampler, s, t);
    if (selection.second_weight == 0) return result;
    const std::array<double, 4> second =
        exact_level(levels[std::size_t(selection.second_level)], selection.filter, sampler, s, t);
    const double f = selection.second_weight;
    for (std::size_t channel = 0; channel < 4; ++channel) result[channel] = (1 - f) * result[channel] + f * second[channel];
    return result;
}

std::array<double, 4> sample_exact(const runtime::Texture& texture, const SamplerState& sampler, double s, double t) {
    const std::span<const runtime::Texture> levels(&texture, 1);
    check_chain(levels, sampler);
    return exact_level(texture, within_level(sampler.mag_filter), sampler, s, t);
}

void sample_span(std::span<const runtime::Texture> levels, const SamplerState& sampler, const double* s, const double* t,
                 const double* lambda, int count, runtime::Lanes& out) {
    check_chain(levels, sampler);
    if (!needs_level_of_detail(sampler)) {
        magnified_span(levels[0], sampler, s, t, count, out);
        return;
    }
    if (!lambda) throw std::invalid_argument("sample_span: this sampler needs the level of detail");
    const int level_count = int(levels.size());
    for (int lane = 0; lane < count; ++lane)
        store(out, lane, sample_selected(levels, sampler, select_levels(sampler, level_count, lambda[lane]), s[lane], t[lane]));
}

void sample_span(const runtime::Texture& texture, const SamplerState& sampler, const double* s, const double* t, int count,
                 runtime::Lanes& out) {
    check_chain(std::span<const runtime::Texture>(&texture, 1), sampler);
    magnified_span(texture, sampler, s, t, count, out);
}

} // namespace passplan::raster
