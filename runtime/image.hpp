#pragma once
// The pixel containers the runtime passes around.
//
// Every image is stored top row first, as image files are: element (x, y) is column x of
// row y counted from the top. Window coordinates (scissor, polygon offset slopes) count y
// from the bottom; the executor converts (window_y = height − 1 − y).

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "compiler/plan.hpp"
#include "runtime/color_codes.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace passplan::runtime {

using plan::Rgba8;

// An 8-bit texture (k means k/255) with its GL base format, which decides what the classic
// texture environments read (ES 1.1 Table 3.14): RGB and LUMINANCE read alpha as 1,
// ALPHA reads colour as 0. Texels are stored as RGBA8 whatever the base format.
struct Texture {
    int width = 0;
    int height = 0;
    TextureFormat base_format = TextureFormat::Rgba;
    std::vector<Rgba8> texels; // width·height, top row first

    const Rgba8& at(int x, int y) const { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    Rgba8& at(int x, int y) { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// What a plan reads: textures by name and the primary (vertex) colour, which may vary per
// pixel (a full-screen pass interpolates it like any varying) and so is an image too; and
// for passes with fog the fog coordinate c, whose red channel k gives c = k/255 (the eye
// distance of a full-screen pass's fragments, in the units of the fog's start and end).
struct Bindings {
    std::map<std::string, Texture> textures;
    std::optional<Texture> primary_color;
    std::optional<Texture> fog_coordinate;
};

// The colour buffer, depth and stencil of one framebuffer. Colour is stored as integer codes
// in the format's own bits per channel (rgb565 red holds 0..31), four channels per pixel,
// one byte per code (two for rgba16: color_codes.hpp); a channel the format does not store
// holds 0 and reads back as 1 for alpha (§4.1.7). float32 keeps floats in `color_float`.
struct Framebuffer {
    int width = 0;
    int height = 0;
    PixelFormat format = PixelFormat::Rgba8888;
    ColorCodes color;                   // 4·width·height codes (integer formats)
    std::vector<float> color_float;     // 4·width·height values (float32 only)
    int depth_bits = 0;                 // 0: no depth buffer
    std::vector<std::uint32_t> depth;   // codes of depth_bits bits, when present
    int stencil_bits = 0;               // 0: no stencil buffer
    std::vector<std::uint8_t> stencil;  // when present
};

// Whether a format's codes need 16 bits (rgba16); every other integer format's fit a byte.
constexpr bool has_wide_codes(PixelFormat format) {
    const PixelFormatInfo& layout = info(format);
    if (layout.is_float) return false;
    for (int bits : layout.bits)
        if (bits > 8) return true;
    return false;
}

// An image of real values, such as the exact reference: 4 doubles per pixel, top row first.
struct ImageF {
    int width = 0;
    int height = 0;
    std::vector<double> rgba;

    double at(int x, int y, int channel) const {
        return rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4 + std::size_t(channel)];
    }
};

} // namespace passplan::runtime
