#pragma once
// Creating, clearing, copying and reading back a framebuffer (runtime/image.hpp holds the
// container itself).
//
// Clear follows ES 1.1 §4.2.3: the colour is converted like a fragment (per rounding model,
// dithered if asked), depth as window z, stencil masked to s bits. Copies follow §3.7.2
// (docs/precision.md, "Pixel formats"): each channel is read as k/(2^b − 1), a buffer without alpha gives A = 1,
// luminance takes red, and the value is rounded to 8 bits. Read-backs for image files and
// metrics are exact conversions, independent of the rounding model.

#include "compiler/base_format.hpp"
#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"

#include <string_view>

namespace passplan::runtime {

// A framebuffer of width × height with the given colour format, depth bits (0, 16 or 24) and
// stencil bits (0..8), holding GL's cleared state: colour 0, depth 1.0, stencil 0.
// Bad sizes or bit counts are an InputError.
Framebuffer make_framebuffer(int width, int height, PixelFormat format, int depth_bits = 0, int stencil_bits = 0);

// Clears the rectangle [x0, x1) × [y0, y1) (image coordinates, top row 0) of the buffers the
// Clear names. `dither`: whether the colour is dithered (Bayer, at window coordinates).
void clear_rectangle(Framebuffer& framebuffer, const plan::Clear& clear, RoundingModel model, bool dither, int x0,
                     int y0, int x1, int y1);
void clear_framebuffer(Framebuffer& framebuffer, const plan::Clear& clear, RoundingModel model, bool dither);

// The framebuffer as a texture of `format` (CopyTexImage2D). Conversions to 8 bits follow
// the rounding model (read_to_8). An illegal pairing is an InputError naming `temporary`.
Texture copy_to_texture(const Framebuffer& framebuffer, TextureFormat format, RoundingModel model,
                        std::string_view temporary = "");

// Rows [y0, y1) of that copy into `texture`, which has the framebuffer's size and the copy's
// format as its base format (a copy is pixel for pixel, so it can go a tile at a time).
void copy_rows_to_texture(const Framebuffer& framebuffer, Texture& texture, RoundingModel model, int y0, int y1);

// Every pixel as RGBA8 for image files: round(k·255/(2^b − 1)); absent alpha 255,
// luminance as (L, L, L), alpha-only as (0, 0, 0, A); float32 clamped and rounded.
Texture read_rgba8(const Framebuffer& framebuffer);

// Every pixel as real values k/(2^b − 1) for metrics (float32 as stored); absent alpha 1.
ImageF read_normalized(const Framebuffer& framebuffer);

} // namespace passplan::runtime
