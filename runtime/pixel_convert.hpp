#pragma once
// Conversions between values and framebuffer codes, per pixel format and rounding model,
// with ordered dithering.
//
// A b-bit code k stands for k/(2^b − 1) (ES 1.1 §2.12.8). Storing a real value f rounds it
// once: k = round(f·(2^b − 1)) under `exact`, floor under `truncate`; with dithering the code
// is floor(c) or floor(c) + 1 chosen by a 4×4 Bayer threshold at the window position
// (§4.1.8 allows exactly that set). docs/precision.md ("Pixel formats", "Dithering") states
// the same rules.

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "runtime/unorm.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace passplan::runtime {

__extension__ using int128 = __int128; // exact products of up to four 16-bit denominators

// The 4×4 Bayer matrix indexed [window_y & 3][window_x & 3]; entry t means the threshold
// (t + ½)/16 on the fractional part of c = f·(2^b − 1).
inline constexpr std::uint8_t bayer4x4[4][4] = {
    {0, 8, 2, 10},
    {12, 4, 14, 6},
    {3, 11, 1, 9},
    {15, 7, 13, 5},
};

constexpr std::uint32_t dither_threshold(int window_x, int window_y) {
    return bayer4x4[window_y & 3][window_x & 3];
}

// How a real value becomes a code.
enum class Quantization : std::uint8_t {
    Nearest, // round to nearest (ties cannot occur: every denominator is odd; half up if one did)
    Floor,   // truncate
    Dither,  // floor(c) + (frac(c) > (t + ½)/16)
};

// What a model does when it stores a value it holds in full precision, with dithering on
// or off. llvmpipe and softpipe ignore dithering.
constexpr Quantization quantization_of(RoundingModel model, bool dither) {
    if (dither && model != RoundingModel::Llvmpipe && model != RoundingModel::Softpipe) return Quantization::Dither;
    return model == RoundingModel::Truncate ? Quantization::Floor : Quantization::Nearest;
}

// numerator/denominator ∈ [0,1] as a code of max_code: c = numerator·max_code/denominator.
std::uint32_t quantize_fraction(int128 numerator, int128 denominator, std::uint32_t max_code,
                                Quantization quantization, std::uint32_t threshold);

// The same for x/255 (x ≥ 0, below 2^26): c = x/255 in codes of a channel, for x = k·M (an
// 8-bit value k stored in M = 2^b − 1 levels) or x = s·d (s/255 times d/M, scaled to M).
constexpr std::uint32_t quantize_over_255(std::uint32_t x, Quantization quantization, std::uint32_t threshold) {
    const std::uint32_t whole = x / 255, remainder = x - whole * 255;
    switch (quantization) {
    case Quantization::Floor: return whole;
    case Quantization::Dither: return whole + (32 * remainder > 255 * (2 * threshold + 1) ? 1u : 0u);
    case Quantization::Nearest: break;
    }
    return whole + (2 * remainder >= 255 ? 1u : 0u);
}

// An 8-bit fragment value stored in a channel of `bits` bits (1..16): exact and truncate
// convert k/255 once (nearest / floor / dither); llvmpipe rounds to 4 bits and drops low
// bits to 5 and 6 (k >> (8 − b)), and to 1;
// swrast drops low bits, or dithers when dithering is on. 8 bits: the code is k under every
// model; 16 bits: k·257 (exact).
// Inline, so that a stage instantiated per model loses the branches on it.
inline std::uint32_t store_from_8(RoundingModel model, std::uint32_t value, int bits, bool dither,
                                  std::uint32_t threshold) {
    if (bits == 8) return value;
    // llvmpipe converts to 4 bits as to 8, by rounding; to 5 and 6 bits it drops bits.
    if (model == RoundingModel::Llvmpipe && bits == 4) return narrow_from_8(value, bits);
    const bool drops_bits = model == RoundingModel::Llvmpipe || (model == RoundingModel::Swrast && !dither);
    if (drops_bits) return narrow_from_8_shift(value, bits);
    return quantize_over_255(value * code_max(bits), quantization_of(model, dither), threshold);
}

// A clear colour stored in `bits` bits: as store_from_8, except that llvmpipe and softpipe
// convert the clear colour's float to the format directly, rounding to nearest.
std::uint32_t clear_from_8(RoundingModel model, std::uint32_t value, int bits, bool dither, std::uint32_t threshold);

// A stored b-bit code read into an 8-bit texture by a copy: as read_to_8, except that llvmpipe
// copies through float and rounds (round(k·255/(2^b − 1))) where its blender replicates bits.
std::uint32_t copy_read_to_8(RoundingModel model, std::uint32_t code, int bits);

// A stored b-bit code read as an 8-bit value (copies to textures, the 8-bit blenders of
// swrast): round(k·255/(2^b − 1)); truncate floors; llvmpipe replicates bits.
std::uint32_t read_to_8(RoundingModel model, std::uint32_t code, int bits);

// The channels a framebuffer format stores: its row of the pixel-format table. Luminance
// (l8) keeps its one value in r, g and b alike; alpha-only (a8) reads colour as 0; a format
// without alpha reads alpha as 1; all_8_bit picks the fast blend path.
using FormatLayout = PixelFormatInfo;

constexpr const FormatLayout& layout_of(PixelFormat format) { return info(format); }

// A stored channel as a fraction code/max_code, with what an absent channel reads as
// (alpha 1 = 1/1, colour 0 = 0/1).
struct ChannelValue {
    std::uint32_t code = 0;
    std::uint32_t max_code = 1;
};

inline ChannelValue channel_value(const FormatLayout& layout, int channel, std::uint32_t stored) {
    const int bits = layout.bits[std::size_t(channel)];
    if (bits == 0) return channel == 3 ? ChannelValue{1, 1} : ChannelValue{0, 1};
    return ChannelValue{stored, code_max(bits)};
}

} // namespace passplan::runtime
