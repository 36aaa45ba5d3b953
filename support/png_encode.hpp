#pragma once
// A minimal, deterministic PNG encoder for images that must travel inside another file (the
// heat map embedded in an HTML report as a data: URI), where the image libraries, which
// write only to files, do not help. The image data is stored uncompressed: zlib "stored"
// deflate blocks with their Adler-32, every chunk with its CRC-32 (ISO 3309, as PNG
// specifies), filter type 0 on every row. The same pixels always give the same bytes.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace passplan {

// CRC-32 of PNG chunks and zip (polynomial 0xEDB88320, reflected, initial and final xor ~0).
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

// Adler-32 of zlib streams.
std::uint32_t adler32(std::span<const std::uint8_t> bytes);

// The PNG file of width × height RGBA8 pixels (4 bytes each, top row first, rows packed).
// Throws std::invalid_argument when the size is not positive or `rgba` has another length.
std::string encode_png_rgba8(int width, int height, std::span<const std::uint8_t> rgba);

// "data:image/png;base64,…" for an <img src>: `png` in standard base64 with padding.
std::string png_data_uri(std::string_view png);

} // namespace passplan
