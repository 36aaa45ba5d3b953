// The PNG encoder: CRC-32 and Adler-32 against their published check values, base64 against
// RFC 4648's vectors, and encoded files taken apart again (signature, chunk CRCs, the zlib
// stream's stored blocks and Adler-32) to give back exactly the pixels that went in.

#include "support/png_encode.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace passplan {
namespace {

std::span<const std::uint8_t> bytes_of(const std::string& text) {
    return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

std::uint32_t read_u32(const std::string& data, std::size_t at) {
    return (std::uint32_t(std::uint8_t(data[at])) << 24) | (std::uint32_t(std::uint8_t(data[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(data[at + 2])) << 8) | std::uint32_t(std::uint8_t(data[at + 3]));
}

struct DecodedPng {
    std::uint32_t width = 0, height = 0;
    std::vector<std::string> chunk_types;
    std::vector<std::uint8_t> pixels; // RGBA8, filter bytes removed
};

// A decoder for what the encoder writes (stored blocks, filter 0), checking every checksum.
DecodedPng decode(const std::string& png) {
    DecodedPng decoded;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    std::string zlib;
    for (std::size_t at = 8; at < png.size();) {
        const std::uint32_t length = read_u32(png, at);
        const std::string typed = png.substr(at + 4, 4 + length);
        EXPECT_EQ(read_u32(png, at + 8 + length), crc32(bytes_of(typed))) << typed.substr(0, 4);
        decoded.chunk_types.push_back(typed.substr(0, 4));
        if (typed.substr(0, 4) == "IHDR") {
            decoded.width = read_u32(typed, 4);
            decoded.height = read_u32(typed, 8);
            EXPECT_EQ(typed.substr(12), std::string("\x08\x06\x00\x00\x00", 5));
        }
        if (typed.substr(0, 4) == "IDAT") zlib += typed.substr(4);
        at += 12 + length;
    }
    EXPECT_EQ((std::uint8_t(zlib[0]) * 256 + std::uint8_t(zlib[1])) % 31, 0) << "zlib header check bits";
    std::string raw;
    std::size_t at = 2;
    for (bool last = false; !last;) {
        last = (zlib[at] & 1) != 0;
        EXPECT_EQ(zlib[at] & 6, 0) << "stored block";
        const std::size_t length = std::uint8_t(zlib[at + 1]) | (std::size_t(std::uint8_t(zlib[at + 2])) << 8);
        const std::size_t complement = std::uint8_t(zlib[at + 3]) | (std::size_t(std::uint8_t(zlib[at + 4])) << 8);
        EXPECT_EQ(length ^ complement, 0xFFFFu);
        raw += zlib.substr(at + 5, length);
        at += 5 + length;
    }
    EXPECT_EQ(read_u32(zlib, at), adler32(bytes_of(raw)));
    EXPECT_EQ(at + 4, zlib.size());
    const std::size_t row = std::size_t(decoded.width) * 4 + 1;
    EXPECT_EQ(raw.size(), row * decoded.height);
    for (std::uint32_t y = 0; y < decoded.height; ++y) {
        EXPECT_EQ(raw[y * row], '\0') << "filter of row " << y;
        for (std::size_t k = 1; k < row; ++k) decoded.pixels.push_back(std::uint8_t(raw[y * row + k]));
    }
    return decoded;
}

TEST(PngEncode, ChecksumsMatchTheirCheckValues) {
    EXPECT_EQ(crc32(bytes_of("123456789")), 0xCBF43926u);
    EXPECT_EQ(crc32(bytes_of("")), 0u);
    EXPECT_EQ(crc32(bytes_of("IEND")), 0xAE426082u); // the CRC every PNG ends with
    EXPECT_EQ(adler32(bytes_of("Wikipedia")), 0x11E60398u);
    EXPECT_EQ(adler32(bytes_of("")), 1u);
}

TEST(PngEncode, DataUriIsBase64WithPadding) {
    EXPECT_EQ(png_data_uri(""), "data:image/png;base64,");
    EXPECT_EQ(png_data_uri("f"), "data:image/png;base64,Zg==");
    EXPECT_EQ(png_data_uri("fo"), "data:image/png;base64,Zm8=");
    EXPECT_EQ(png_data_uri("foo"), "data:image/png;base64,Zm9v");
    EXPECT_EQ(png_data_uri("foobar"), "data:image/png;base64,Zm9vYmFy");
    EXPECT_EQ(png_data_uri(std::string("\xff\xfe\x00", 3)), "data:image/png;base64,//4A");
}

TEST(PngEncode, SmallImageDecodesToItsPixels) {
    const std::vector<std::uint8_t> pixels{255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 1, 2, 3, 4, 9, 8, 7, 6, 200, 100, 50, 25};
    const std::string png = encode_png_rgba8(3, 2, pixels);
    DecodedPng decoded = decode(png);
    EXPECT_EQ(decoded.width, 3u);
    EXPECT_EQ(decoded.height, 2u);
    EXPECT_EQ(decoded.chunk_types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
    EXPECT_EQ(decoded.pixels, pixels);
    EXPECT_EQ(png, encode_png_rgba8(3, 2, pixels)) << "deterministic";
}

TEST(PngEncode, ImageLargerThanOneStoredBlockSplitsIntoBlocks) {
    // 256×256 RGBA is 263,168 filtered bytes: five stored blocks.
    std::vector<std::uint8_t> pixels(256 * 256 * 4);
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = std::uint8_t(i * 7 + (i >> 10));
    DecodedPng decoded = decode(encode_png_rgba8(256, 256, pixels));
    EXPECT_EQ(decoded.width, 256u);
    EXPECT_EQ(decoded.height, 256u);
    EXPECT_EQ(decoded.pixels, pixels);
}

TEST(PngEncode, BadSizesAreRejected) {
    const std::vector<std::uint8_t> pixels(16);
    EXPECT_THROW(encode_png_rgba8(0, 4, pixels), std::invalid_argument);
    EXPECT_THROW(encode_png_rgba8(2, 3, pixels), std::invalid_argument);
    EXPECT_NO_THROW(encode_png_rgba8(2, 2, pixels));
}

} // namespace
} // namespace passplan
