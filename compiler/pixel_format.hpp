#pragma once
// Framebuffer and texture storage formats as one table: bits per channel, luminance, float
// and whether every channel is 8 bits. The compiler's static bound and the runtime's
// conversions read the same rows. A format without alpha storage reads destination alpha
// as 1 (ES 1.1 §4.1.7). How values convert in and out of each format is the runtime's
// (runtime/pixel_convert).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace passplan {

enum class PixelFormat : unsigned char {
    Rgba8888, Rgb888, Rgb565, Rgba4444, Rgba5551, L8, A8, Rgba16, Float32,
};

// A b-bit code widened by bit replication, as llvmpipe reads narrow formats: k repeated
// from the top bit down (k << 3 | k >> 2 for 5 bits). Equals round(k·255/(2^b − 1)) for
// 1, 2, 4 and 8 bits, not for 5 and 6.
constexpr std::uint32_t widen_to_8_replicated(std::uint32_t code, int bits) {
    if (bits >= 8) return code; // callers widen only narrower codes
    std::uint32_t value = 0;
    for (int filled = 0; filled < 8; filled += bits) value |= filled + bits <= 8 ? code << (8 - bits - filled) : code >> (filled + bits - 8);
    return value;
}

struct PixelFormatInfo {
    PixelFormat format = PixelFormat::Rgba8888;
    std::string_view name;
    std::array<int, 4> bits{}; // r, g, b, a; 0 = not stored
    bool luminance = false;    // one stored value, read as r = g = b (kept in r, g and b alike)
    bool is_float = false;     // float32: no quantisation at all
    bool all_8_bit = false;    // every stored channel has 8 bits: the 8-bit blenders run
};

inline constexpr PixelFormatInfo pixel_formats[] = {
    // format, name, bits, luminance, is_float, all_8_bit
    {PixelFormat::Rgba8888, "rgba8888", {8, 8, 8, 8}, false, false, true},
    {PixelFormat::Rgb888, "rgb888", {8, 8, 8, 0}, false, false, true},
    {PixelFormat::Rgb565, "rgb565", {5, 6, 5, 0}, false, false, false},
    {PixelFormat::Rgba4444, "rgba4444", {4, 4, 4, 4}, false, false, false},
    {PixelFormat::Rgba5551, "rgba5551", {5, 5, 5, 1}, false, false, false},
    {PixelFormat::L8, "l8", {8, 8, 8, 0}, true, false, true},
    {PixelFormat::A8, "a8", {0, 0, 0, 8}, false, false, true},
    {PixelFormat::Rgba16, "rgba16", {16, 16, 16, 16}, false, false, false},
    {PixelFormat::Float32, "float32", {32, 32, 32, 32}, false, true, false},
};

// The table is indexed by format, and all_8_bit says what the bits say.
constexpr bool pixel_format_table_consistent() {
    int index = 0;
    for (const auto& entry : pixel_formats) {
        if (static_cast<int>(entry.format) != index++) return false;
        bool all_8_bit = !entry.is_float;
        for (int bits : entry.bits)
            if (bits != 0 && bits != 8) all_8_bit = false;
        if (entry.all_8_bit != all_8_bit) return false;
    }
    return true;
}
static_assert(pixel_format_table_consistent());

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
