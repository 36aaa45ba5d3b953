#pragma once
// Image files in and out, through OpenImageIO (PNG, TGA, PPM/PGM, BMP, TIFF, JPEG, EXR, …),
// which is loaded on first use (runtime/image_codec.hpp).
//
// Reading makes a Texture whose texels are 8-bit codes (docs/bindings.md, "Image files"):
// 8-bit files are taken as stored, without colour-space or alpha conversion; every other
// depth (16-bit, half, float, …) becomes round(clamp(v, 0, 1)·255), half up, NaN as 0.
// Binary PGM/PPM with a maxval other than 255 are decoded here, exactly (sample s becomes
// round(255·s/maxval)), because OpenImageIO 2.4 rescales them with an error.
// Channels: 1 → LUMINANCE (r = g = b, alpha 255), 2 → LUMINANCE_ALPHA, 3 → RGB (alpha 255),
// 4 or more → RGBA from the first four.
//
// Writing picks the format from the destination's extension; a device or FIFO without one
// (/dev/stdout, a pipe) receives PNG. Images are encoded in memory
// (encode_*), so that a command can write them with its other outputs, all or nothing
// (support/output_files.hpp); write_* encode and write one file so.

#include "runtime/image.hpp"

#include <span>
#include <string>
#include <vector>

namespace passplan::runtime {

// The size an image must have, and how a mismatch is worded: "<context>image <path> is
// 2x3, but <what> 4x4", with `what` "--size is", "'size' is" or "the inputs are".
struct RequiredSize {
    int width = 0;
    int height = 0;
    std::string what;
    std::string context; // "binding 'A': ", or empty
};

// Reads `path`, a regular file (support/input_file.hpp), into an 8-bit texture. Throws
// InputError "<path>: no such file", "<path>: is not a regular file (…)",
// "<path>: cannot read image: <reason>", or, when the header gives another size than
// `required`, "image <path> is 64x64, but --size is 256x256" before any pixel is read.
Texture read_image_file(const std::string& path, const std::optional<RequiredSize>& required = std::nullopt);

// The bytes of an image file of the format `path`'s extension names, as write_image_file,
// write_texture_file and write_exr_file write them.
std::string encode_image(const std::string& path, int width, int height, std::span<const Rgba8> pixels);
std::string encode_texture(const std::string& path, const Texture& texture);
std::string encode_exr_image(const std::string& path, const ImageF& image);

// Writes width × height RGBA8 pixels (top row first) to `path`; formats without alpha
// (.ppm, .jpg, …) receive r, g, b only. Throws InputError for an unknown extension or a
// failed write.
void write_image_file(const std::string& path, int width, int height, std::span<const Rgba8> pixels);

// Writes a texture with the channels its base format has (RGB: 3, LUMINANCE: 1,
// LUMINANCE_ALPHA: 2, RGBA and ALPHA: 4), so that read_image_file gives it back.
void write_texture_file(const std::string& path, const Texture& texture);

// Writes an image of real values as 32-bit float RGBA OpenEXR; `path` must end in .exr.
void write_exr_file(const std::string& path, const ImageF& image);

// The extensions write_image_file accepts, lower case with the dot, in a fixed order.
const std::vector<std::string>& writable_image_extensions();

} // namespace passplan::runtime
