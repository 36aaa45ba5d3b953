#pragma once
// What a texture unit reads of a texel of each base format (docs/bindings.md, "Base
// formats"): ALPHA reads (0, 0, 0, A); LUMINANCE (L, L, L, 1); LUMINANCE_ALPHA (L, L, L, A);
// RGB (R, G, B, 1); RGBA as stored. A luminance texel keeps L in its red channel. Every
// consumer (the pipeline, the references, the bound, copies to temporaries, bound textures)
// goes through this one table; the pipeline's sampler specialises it per format at compile
// time (runtime/combine.cpp).

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"

#include <array>
#include <vector>

namespace passplan {

// `texel` as the units read it in `format`; `zero` and `one` are the type's 0 and 1
// (0 and 255 for codes, 0.0 and 1.0 for reals, exact values for the bound).
template <class T>
constexpr std::array<T, 4> texel_as_read(TextureFormat format, const std::array<T, 4>& texel, const T& zero,
                                         const T& one) {
    switch (format) {
    case TextureFormat::Alpha: return {zero, zero, zero, texel[3]};
    case TextureFormat::Luminance: return {texel[0], texel[0], texel[0], one};
    case TextureFormat::LuminanceAlpha: return {texel[0], texel[0], texel[0], texel[3]};
    case TextureFormat::Rgb: return {texel[0], texel[1], texel[2], one};
    case TextureFormat::Rgba: break;
    }
    return texel;
}

// Whether the base format supplies alpha from the texel (RGBA, ALPHA, LUMINANCE_ALPHA)
// rather than 1.
constexpr bool reads_texel_alpha(TextureFormat format) {
    return format == TextureFormat::Rgba || format == TextureFormat::Alpha || format == TextureFormat::LuminanceAlpha;
}

// Whether a copy from a colour buffer of `framebuffer` (CopyTexImage2D) may make `format`:
// a copy may drop components of the buffer, never add them. l8 gives LUMINANCE, a8 ALPHA,
// a buffer without alpha LUMINANCE or RGB, one with alpha every base format.
constexpr bool can_copy(PixelFormat framebuffer, TextureFormat format) {
    if (framebuffer == PixelFormat::L8) return format == TextureFormat::Luminance;
    if (framebuffer == PixelFormat::A8) return format == TextureFormat::Alpha;
    if (!has_alpha(framebuffer)) return !reads_texel_alpha(format);
    return true;
}

// The base formats can_copy allows, in the order messages list them.
inline std::vector<TextureFormat> copy_formats(PixelFormat framebuffer) {
    std::vector<TextureFormat> formats;
    for (TextureFormat format : {TextureFormat::Luminance, TextureFormat::Rgb, TextureFormat::Alpha,
                                 TextureFormat::LuminanceAlpha, TextureFormat::Rgba})
        if (can_copy(framebuffer, format)) formats.push_back(format);
    return formats;
}

} // namespace passplan
