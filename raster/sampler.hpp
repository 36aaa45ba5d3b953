#pragma once
// Texture sampling (GL ES 1.1 §3.7.6 wrap modes, §3.7.7 minification with mipmaps, §3.7.8
// magnification): the texel an 8-bit pipeline reads at a texture coordinate and level of
// detail, and the same filter in real arithmetic for the exact reference.
//
// NEAREST takes one texel. LINEAR mixes four with weights quantized to 8 fractional bits and
// one rounding at the end (passplan's bilinear rule, docs/rasterizer.md), so the 8-bit result
// is a documented integer function of the texels and the coordinate. The *_MIPMAP_LINEAR
// filters blend two levels' 8-bit results with a weight quantized the same way and one more
// rounding. The level of detail λ comes from the exact partial derivatives of (s, t) at the
// fragment (level_of_detail). The texel is returned as stored; what the base format makes of
// it (Table 3.14) is the texture environment's concern.

#include "runtime/image.hpp"
#include "runtime/span.hpp"

#include <array>
#include <optional>
#include <span>
#include <string_view>

namespace passplan::raster {

// TEXTURE_MIN_FILTER takes all six; TEXTURE_MAG_FILTER only Nearest and Linear.
enum class SampleFilter : unsigned char {
    Nearest,
    Linear,
    NearestMipmapNearest,
    LinearMipmapNearest,
    NearestMipmapLinear,
    LinearMipmapLinear,
};
enum class WrapMode : unsigned char { Repeat, ClampToEdge };

struct SamplerState {
    SampleFilter mag_filter = SampleFilter::Nearest; // Nearest or Linear
    WrapMode wrap_s = WrapMode::Repeat, wrap_t = WrapMode::Repeat;
    SampleFilter min_filter = mag_filter;            // any of the six; by default the magnification filter
    friend bool operator==(const SamplerState&, const SamplerState&) = default;
};

// "nearest", "linear", "nearest_mipmap_nearest", "linear_mipmap_nearest",
// "nearest_mipmap_linear", "linear_mipmap_linear"; "repeat", "clamp_to_edge".
std::string_view name_of(SampleFilter filter);
std::string_view name_of(WrapMode wrap);
std::optional<SampleFilter> sample_filter_from_name(std::string_view name);
std::optional<WrapMode> wrap_mode_from_name(std::string_view name);

// Whether a minification filter reads mipmap levels (the four *_MIPMAP_* filters).
bool uses_mipmaps(SampleFilter filter);

// Whether the result depends on λ: the minification filter reads mipmaps or differs from the
// magnification filter. When it does not, any λ gives the same texel.
bool needs_level_of_detail(const SamplerState& sampler);

// The switch-over point c of §3.7.8: the texture is magnified when λ ≤ c. c = ½ when the
// magnification filter is LINEAR and the minification filter NEAREST_MIPMAP_NEAREST or
// NEAREST_MIPMAP_LINEAR, 0 otherwise.
double switch_over_point(const SamplerState& sampler);

// λ = log2 ρ for a base level of width × height texels at a fragment where s and t change by
// ds_dx, dt_dx per pixel to the right and ds_dy, dt_dy per pixel down: equation 3.17,
// ρ = max(√((W·∂s/∂x)² + (H·∂t/∂x)²), √((W·∂s/∂y)² + (H·∂t/∂y)²)), computed as
// ½·log2(ρ²) in double (exact when ρ² is a power of two). ρ = 0 gives −∞.
double level_of_detail(int width, int height, double ds_dx, double ds_dy, double dt_dx, double dt_dy);

// Bits of the fractional weights of the 8-bit LINEAR filter: a = round(α·256) in 0..256, and
// of the weight of the second level of *_MIPMAP_LINEAR.
inline constexpr int filter_weight_bits = 8;

// Which levels a fragment reads at λ from a chain of `level_count` levels (q = level_count − 1)
// and how: the filter within a level (Nearest or Linear), the first level, and with
// *_MIPMAP_LINEAR the second level and its weight frac(λ) (0 otherwise).
//   magnified (λ ≤ c, or λ is NaN): the magnification filter on level 0;
//   NEAREST, LINEAR: that filter on level 0;
//   *_MIPMAP_NEAREST: level d = 0 for λ ≤ ½, ⌈λ + ½⌉ − 1 for ½ < λ ≤ q + ½, q beyond;
//   *_MIPMAP_LINEAR: levels ⌊λ⌋ and ⌊λ⌋ + 1 with weight frac(λ) for λ < q, level q alone beyond.
struct LevelSelection {
    bool magnified = true;
    SampleFilter filter = SampleFilter::Nearest;
    int level = 0, second_level = 0;
    double second_weight = 0;
    friend bool operator==(const LevelSelection&, const LevelSelection&) = default;
};
LevelSelection select_levels(const SamplerState& sampler, int level_count, double lambda);

// The largest |sample − 255·sample_exact| the filters of `sampler` can give, in LSB of the
// 8-bit texel (docs/rasterizer.md proves it): 0 for NEAREST, e = ½ + 255/256 for LINEAR and
// the *_MIPMAP_NEAREST filters by their level filter, ½ + e + 255/512 for *_MIPMAP_LINEAR
// (e of the level filter: 0.998 LSB with NEAREST, 2.494 with LINEAR); the larger of the
// magnification and minification filters'.
double sampling_error_bound(const SamplerState& sampler);

// The texel column (or row) a wrap mode makes of an integer index (given as an integral
// double, so that any coordinate is safe): Repeat: index mod size, in 0..size−1;
// ClampToEdge: clamped to [0, size−1]. A non-finite index gives 0 (Repeat) or the clamped edge.
int wrap_index(double index, int size, WrapMode wrap);

// The 8-bit pipeline's texel at (s, t) and λ from the mipmap chain `levels` (level 0 first,
// raster/mipmap.hpp; one level is a texture without mipmaps, and a filter that asks for a
// level past the last reads the last): s across the width and t down the rows (t = 0 is the
// texture's first, top row, as GL sees an image uploaded without flipping); u = s·W, v = t·H
// of the level read. Throws InputError for an empty chain, a level whose texels do not match
// its size, or a level read that is not the chain's size for it.
runtime::Rgba8 sample(std::span<const runtime::Texture> levels, const SamplerState& sampler, double s, double t,
                      double lambda);

// One level, magnified (λ ≤ c): the magnification filter on `texture`.
runtime::Rgba8 sample(const runtime::Texture& texture, const SamplerState& sampler, double s, double t);

// The same selection with real weights and no rounding: the exact reference's texel (each
// channel k/255 mixed in double; two levels mixed with weight frac(λ)).
std::array<double, 4> sample_exact(std::span<const runtime::Texture> levels, const SamplerState& sampler, double s,
                                   double t, double lambda);
std::array<double, 4> sample_exact(const runtime::Texture& texture, const SamplerState& sampler, double s, double t);

// Fills lanes 0..count−1 of `out` (8-bit values in uint16 lanes) with sample() at (s[i], t[i])
// and λ = lambda[i]. `lambda` may be null when !needs_level_of_detail(sampler).
void sample_span(std::span<const runtime::Texture> levels, const SamplerState& sampler, const double* s, const double* t,
                 const double* lambda, int count, runtime::Lanes& out);
void sample_span(const runtime::Texture& texture, const SamplerState& sampler, const double* s, const double* t, int count,
                 runtime::Lanes& out);

} // namespace passplan::raster
