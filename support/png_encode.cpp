#include "support/png_encode.hpp"

#include <array>
#include <stdexcept>
#include <vector>

namespace passplan {

namespace {

std::array<std::uint32_t, 256> make_crc_table() {
    std::array<std::uint32_t, 256> table{};
    for (std::uint32_t n = 0; n < 256; ++n) {
        std::uint32_t c = n;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        table[n] = c;
    }
    return table;
}

void put_u32(std::string& out, std::uint32_t value) {
    out += char((value >> 24) & 0xFF);
    out += char((value >> 16) & 0xFF);
    out += char((value >> 8) & 0xFF);
    out += char(value & 0xFF);
}

std::span<const std::uint8_t> bytes_of(std::string_view text) {
    return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

// length, type, data, CRC of type and data.
void put_chunk(std::string& out, std::string_view type, std::string_view data) {
    put_u32(out, std::uint32_t(data.size()));
    std::string typed(type);
    typed += data;
    out += typed;
    put_u32(out, crc32(bytes_of(typed)));
}

} // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    static const std::array<std::uint32_t, 256> table = make_crc_table();
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::uint8_t byte : bytes) c = table[(c ^ byte) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

std::uint32_t adler32(std::span<const std::uint8_t> bytes) {
    constexpr std::uint32_t modulus = 65521;
    std::uint32_t a = 1, b = 0;
    for (std::uint8_t byte : bytes) {
        a = (a + byte) % modulus;
        b = (b + a) % modulus;
    }
    return (b << 16) | a;
}

std::string encode_png_rgba8(int width, int height, std::span<const std::uint8_t> rgba) {
    if (width <= 0 || height <= 0) throw std::invalid_argument("encode_png_rgba8: the size must be positive");
    const std::size_t row_bytes = std::size_t(width) * 4;
    if (rgba.size() != row_bytes * std::size_t(height))
        throw std::invalid_argument("encode_png_rgba8: expected width·height·4 bytes");

    // The filtered image: each row is filter type 0 (None) and its bytes.
    std::string raw;
    raw.reserve((row_bytes + 1) * std::size_t(height));
    for (int y = 0; y < height; ++y) {
        raw += '\0';
        raw.append(reinterpret_cast<const char*>(rgba.data()) + std::size_t(y) * row_bytes, row_bytes);
    }

    // zlib: CMF 0x78 (deflate, 32 KiB window), FLG 0x01 (check bits, no dictionary, fastest),
    // then stored blocks of at most 65,535 bytes, then the Adler-32 of the raw data.
    std::string zlib = "\x78\x01";
    constexpr std::size_t max_block = 65535;
    std::size_t offset = 0;
    do {
        const std::size_t length = std::min(max_block, raw.size() - offset);
        const bool last = offset + length == raw.size();
        zlib += char(last ? 1 : 0); // BFINAL, BTYPE = 00 (stored)
        zlib += char(length & 0xFF);
        zlib += char(length >> 8);
        zlib += char(~length & 0xFF);
        zlib += char((~length >> 8) & 0xFF);
        zlib.append(raw, offset, length);
        offset += length;
    } while (offset < raw.size());
    put_u32(zlib, adler32(bytes_of(raw)));

    std::string header;
    put_u32(header, std::uint32_t(width));
    put_u32(header, std::uint32_t(height));
    header += char(8); // bit depth
    header += char(6); // colour type: RGBA
    header += char(0); // compression: deflate
    header += char(0); // filter method 0
    header += char(0); // no interlace

    std::string png = "\x89PNG\r\n\x1a\n";
    put_chunk(png, "IHDR", header);
    put_chunk(png, "IDAT", zlib);
    put_chunk(png, "IEND", "");
    return png;
}

std::string png_data_uri(std::string_view png) {
    static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out = "data:image/png;base64,";
    out.reserve(out.size() + (png.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < png.size(); i += 3) {
        const std::uint32_t b0 = std::uint8_t(png[i]);
        const std::uint32_t b1 = i + 1 < png.size() ? std::uint8_t(png[i + 1]) : 0;
        const std::uint32_t b2 = i + 2 < png.size() ? std::uint8_t(png[i + 2]) : 0;
        const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
        out += alphabet[(triple >> 18) & 63];
        out += alphabet[(triple >> 12) & 63];
        out += i + 1 < png.size() ? alphabet[(triple >> 6) & 63] : '=';
        out += i + 2 < png.size() ? alphabet[triple & 63] : '=';
    }
    return out;
}

} // namespace passplan
