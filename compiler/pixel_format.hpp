#pragma once
// Framebuffer and texture storage formats as a table: bits per channel and whether alpha
// is stored. A format without alpha storage reads destination alpha as 1 (ES 1.1 §4.1.7).
// How values convert in and out of each format is the runtime's (runtime/pixel_convert).

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace passplan {

enum class PixelFormat : unsigned char {
    Rgba8888, Rgb888, Rgb565, Rgba4444, Rgba5551, L8, A8, Rgba16, Float32,
};

struct PixelFormatInfo {
    PixelFormat format;
    std::string_view name;
    std::array<int, 4> bits; // r, g, b, a; 0 = not stored
    bool is_float;           // float32: no quantisation at all
};

inline constexpr PixelFormatInfo pixel_formats[] = {
    {PixelFormat::Rgba8888, "rgba8888", {8, 8, 8, 8}, false},
    {PixelFormat::Rgb888, "rgb888", {8, 8, 8, 0}, false},
    {PixelFormat::Rgb565, "rgb565", {5, 6, 5, 0}, false},
    {PixelFormat::Rgba4444, "rgba4444", {4, 4, 4, 4}, false},
    {PixelFormat::Rgba5551, "rgba5551", {5, 5, 5, 1}, false},
    {PixelFormat::L8, "l8", {8, 8, 8, 0}, false}, // luminance: one stored value, read as r=g=b
    {PixelFormat::A8, "a8", {0, 0, 0, 8}, false},
    {PixelFormat::Rgba16, "rgba16", {16, 16, 16, 16}, false},
    {PixelFormat::Float32, "float32", {32, 32, 32, 32}, true},
};

constexpr const PixelFormatInfo& info(PixelFormat format) {
    return pixel_formats[static_cast<int>(format)];
}

constexpr std::optional<PixelFormat> pixel_format_from_name(std::string_view name) {
    for (const auto& entry : pixel_formats)
        if (entry.name == name) return entry.format;
    return std::nullopt;
}

constexpr bool has_alpha(PixelFormat format) { return info(format).bits[3] > 0; }

inline std::string pixel_format_names_list() {
    std::string list;
    for (const auto& entry : pixel_formats) {
        if (!list.empty()) list += ", ";
        list += entry.name;
    }
    return list;
}

} // namespace passplan
