#pragma once
// Texture sampling (GL ES 1.1 §3.7.6 wrap modes, §3.7.7 minification and magnification, one
// level, no mipmaps): the texel an 8-bit pipeline reads at a texture coordinate, and the same
// filter in real arithmetic for the exact reference.
//
// NEAREST takes one texel. LINEAR mixes four with weights quantized to 8 fractional bits and
// one rounding at the end (passplan's bilinear rule, docs/rasterizer.md), so the 8-bit result
// is a documented integer function of the texels and the coordinate. The texel is returned as
// stored; what the base format makes of it (Table 3.14) is the texture environment's concern.

#include "runtime/image.hpp"
#include "runtime/span.hpp"

#include <array>
#include <optional>
#include <string_view>

namespace passplan::raster {

enum class SampleFilter : unsigned char { Nearest, Linear };
enum class WrapMode : unsigned char { Repeat, ClampToEdge };

struct SamplerState {
    SampleFilter filter = SampleFilter::Nearest;
    WrapMode wrap_s = WrapMode::Repeat, wrap_t = WrapMode::Repeat;
    friend bool operator==(const SamplerState&, const SamplerState&) = default;
};

// "nearest", "linear", "repeat", "clamp_to_edge".
std::string_view name_of(SampleFilter filter);
std::string_view name_of(WrapMode wrap);
std::optional<SampleFilter> sample_filter_from_name(std::string_view name);
std::optional<WrapMode> wrap_mode_from_name(std::string_view name);

// Bits of the fractional weights of the 8-bit LINEAR filter: a = round(α·256) in 0..256.
inline constexpr int filter_weight_bits = 8;

// The texel column (or row) a wrap mode makes of an integer index (given as an integral
// double, so that any coordinate is safe): Repeat: index mod size, in 0..size−1;
// ClampToEdge: clamped to [0, size−1]. A non-finite index gives 0 (Repeat) or the clamped edge.
int wrap_index(double index, int size, WrapMode wrap);

// The 8-bit pipeline's texel at (s, t): s across the width, t down the rows (t = 0 is the
// texture's first, top row, as GL sees an image uploaded without flipping). u = s·W, v = t·H.
runtime::Rgba8 sample(const runtime::Texture& texture, const SamplerState& sampler, double s, double t);

// The same selection with real weights and no rounding: the exact reference's texel (each
// channel k/255 mixed in double).
std::array<double, 4> sample_exact(const runtime::Texture& texture, const SamplerState& sampler, double s, double t);

// Fills lanes 0..count−1 of `out` (8-bit values in uint16 lanes) with sample() at (s[i], t[i]).
void sample_span(const runtime::Texture& texture, const SamplerState& sampler, const double* s, const double* t, int count,
                 runtime::Lanes& out);

} // namespace passplan::raster
