#include "runtime/framebuffer.hpp"

#include "compiler/base_format.hpp"
#include "runtime/fragment_ops.hpp"
#include "runtime/pixel_convert.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace passplan::runtime {

Framebuffer make_framebuffer(int width, int height, PixelFormat format, int depth_bits, int stencil_bits) {
    constexpr int largest_side = 16384;
    if (width < 1 || height < 1 || width > largest_side || height > largest_side)
        throw InputError("framebuffer size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is not between 1x1 and 16384x16384");
    if (depth_bits != 0 && depth_bits != 16 && depth_bits != 24)
        throw InputError("depth buffer of " + std::to_string(depth_bits) + " bits: use 0, 16 or 24");
    if (stencil_bits < 0 || stencil_bits > 8)
        throw InputError("stencil buffer of " + std::to_string(stencil_bits) + " bits: use 0 to 8");
    Framebuffer framebuffer;
    framebuffer.width = width;
    framebuffer.height = height;
    framebuffer.format = format;
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    if (info(format).is_float) framebuffer.color_float.assign(pixels * 4, 0.0f);
    else framebuffer.color = ColorCodes(pixels * 4, has_wide_codes(format));
    framebuffer.depth_bits = depth_bits;
    if (depth_bits > 0) framebuffer.depth.assign(pixels, code_max(depth_bits));
    framebuffer.stencil_bits = stencil_bits;
    if (stencil_bits > 0) framebuffer.stencil.assign(pixels, 0);
    return framebuffer;
}

void clear_rectangle(Framebuffer& framebuffer, const plan::Clear& clear, RoundingModel model, bool dither, int x0,
                     int y0, int x1, int y1) {
    const FormatLayout layout = layout_of(framebuffer.format);
    const std::uint32_t depth = clear.depth && framebuffer.depth_bits > 0 ? depth_code(*clear.depth, framebuffer.depth_bits) : 0;
    const std::uint32_t stencil =
        clear.stencil && framebuffer.stencil_bits > 0 ? *clear.stencil & code_max(framebuffer.stencil_bits) : 0;
    for (int y = y0; y < y1; ++y) {
        const int window_y = framebuffer.height - 1 - y;
        for (int x = x0; x < x1; ++x) {
            const std::size_t pixel = std::size_t(y) * std::size_t(framebuffer.width) + std::size_t(x);
            if (clear.color) {
                const Rgba8& color = *clear.color;
                if (layout.is_float) {
                    for (int channel = 0; channel < 4; ++channel)
                        framebuffer.color_float[pixel * 4 + std::size_t(channel)] = float(color[std::size_t(channel)] / 255.0);
                } else {
                    const std::uint32_t threshold = dither_threshold(x, window_y);
                    for (int channel = 0; channel < 4; ++channel) {
                        const int bits = layout.bits[std::size_t(channel)];
                        // Luminance keeps red in r, g and b.
                        const std::uint32_t value = color[layout.luminance && channel < 3 ? 0 : std::size_t(channel)];
                        framebuffer.color.set(pixel * 4 + std::size_t(channel),
                                              bits == 0 ? 0 : clear_from_8(model, value, bits, dither, threshold));
                    }
                }
            }
            if (clear.depth && framebuffer.depth_bits > 0) framebuffer.depth[pixel] = depth;
            if (clear.stencil && framebuffer.stencil_bits > 0) framebuffer.stencil[pixel] = std::uint8_t(stencil);
        }
    }
}

void clear_framebuffer(Framebuffer& framebuffer, const plan::Clear& clear, RoundingModel model, bool dither) {
    clear_rectangle(framebuffer, clear, model, dither, 0, 0, framebuffer.width, framebuffer.height);
}


namespace {

std::string legal_copy_formats(PixelFormat framebuffer_format) {
    std::string list;
    for (TextureFormat format : copy_formats(framebuffer_format)) {
        if (!list.empty()) list += ", ";
        list += name_of(format);
    }
    return list;
}

// One pixel as 8-bit RGBA: `exact_rounding` for image files, else the model's copy_read_to_8.
Rgba8 pixel_as_8(const Framebuffer& framebuffer, const FormatLayout& layout, std::size_t pixel, RoundingModel model) {
    Rgba8 result{0, 0, 0, 255};
    for (int channel = 0; channel < 4; ++channel) {
        const int bits = layout.bits[std::size_t(channel)];
        if (bits == 0) continue;
        std::uint32_t value = 0;
        if (layout.is_float) {
            const double f = std::clamp(double(framebuffer.color_float[pixel * 4 + std::size_t(channel)]), 0.0, 1.0);
            value = model == RoundingModel::Truncate ? std::uint32_t(f * 255.0) : std::uint32_t(std::floor(f * 255.0 + 0.5));
        } else {
            value = copy_read_to_8(model, framebuffer.color[pixel * 4 + std::size_t(channel)], bits);
        }
        result[std::size_t(channel)] = std::uint8_t(value);
    }
    return result;
}

} // namespace

Texture copy_to_texture(const Framebuffer& framebuffer, TextureFormat format, RoundingModel model,
                        std::string_view temporary) {
    if (!can_copy(framebuffer.format, format))
        throw InputError("copy to '" + std::string(temporary) + "' as " + std::string(name_of(format)) + ": a " +
                         std::string(info(framebuffer.format).name) + " framebuffer allows only " +
                         legal_copy_formats(framebuffer.format));
    Texture texture;
    texture.width = framebuffer.width;
    texture.height = framebuffer.height;
    texture.base_format = format;
    texture.texels.resize(std::size_t(framebuffer.width) * std::size_t(framebuffer.height));
    copy_rows_to_texture(framebuffer, texture, model, 0, framebuffer.height);
    return texture;
}

void copy_rows_to_texture(const Framebuffer& framebuffer, Texture& texture, RoundingModel model, int y0, int y1) {
    const FormatLayout layout = layout_of(framebuffer.format);
    const std::size_t end = std::size_t(y1) * std::size_t(framebuffer.width);
    for (std::size_t pixel = std::size_t(y0) * std::size_t(framebuffer.width); pixel < end; ++pixel)
        texture.texels[pixel] =
            texel_as_read<std::uint8_t>(texture.base_format, pixel_as_8(framebuffer, layout, pixel, model), 0, 255);
}

Texture read_rgba8(const Framebuffer& framebuffer) {
    const FormatLayout layout = layout_of(framebuffer.format);
    Texture texture;
    texture.width = framebuffer.width;
    texture.height = framebuffer.height;
    texture.base_format = TextureFormat::Rgba;
    texture.texels.resize(std::size_t(framebuffer.width) * std::size_t(framebuffer.height));
    for (std::size_t pixel = 0; pixel < texture.texels.size(); ++pixel)
        texture.texels[pixel] = pixel_as_8(framebuffer, layout, pixel, RoundingModel::Exact);
    return texture;
}

ImageF read_normalized(const Framebuffer& framebuffer) {
    const FormatLayout layout = layout_of(framebuffer.format);
    ImageF image;
    image.width = framebuffer.width;
    image.height = framebuffer.height;
    const std::size_t pixels = std::size_t(framebuffer.width) * std::size_t(framebuffer.height);
    image.rgba.resize(pixels * 4);
    for (std::size_t pixel = 0; pixel < pixels; ++pixel) {
        for (int channel = 0; channel < 4; ++channel) {
            const int bits = layout.bits[std::size_t(channel)];
            double value = channel == 3 ? 1.0 : 0.0;
            if (bits != 0) {
                value = layout.is_float ? double(framebuffer.color_float[pixel * 4 + std::size_t(channel)])
                                        : double(framebuffer.color[pixel * 4 + std::size_t(channel)]) / double(code_max(bits));
            }
            image.rgba[pixel * 4 + std::size_t(channel)] = value;
        }
    }
    return image;
}

} // namespace passplan::runtime
