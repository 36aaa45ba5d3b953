#include "runtime/image_io.hpp"

#include "runtime/image_codec.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>

namespace passplan::runtime {

namespace {

// Larger images are refused before any allocation (16384 × 16384).
constexpr std::int64_t max_image_pixels = 16384LL * 16384LL;

std::string lower_extension(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return extension;
}

std::string extensions_list() {
    std::string list;
    for (const std::string& extension : writable_image_extensions()) {
        if (!list.empty()) list += ", ";
        list += extension;
    }
    return list;
}

// Texels from `channels` interleaved 8-bit samples per pixel.
Texture texture_from_samples(int width, int height, int channels, const std::vector<std::uint8_t>& samples) {
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.base_format = channels == 1   ? TextureFormat::Luminance
                          : channels == 2 ? TextureFormat::LuminanceAlpha
                          : channels == 3 ? TextureFormat::Rgb
                                          : TextureFormat::Rgba;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (std::size_t i = 0; i < texture.texels.size(); ++i) {
        const std::uint8_t* sample = &samples[i * std::size_t(channels)];
        switch (channels) {
        case 1: texture.texels[i] = {sample[0], sample[0], sample[0], 255}; break;
        case 2: texture.texels[i] = {sample[0], sample[0], sample[0], sample[1]}; break;
        case 3: texture.texels[i] = {sample[0], sample[1], sample[2], 255}; break;
        default: texture.texels[i] = {sample[0], sample[1], sample[2], sample[3]}; break;
        }
    }
    return texture;
}

// Encodes interleaved samples in memory, in the format `extension` names.
std::string encode_samples(const std::string& path, const std::string& extension, int width, int height, int channels,
                           bool float_samples, const void* samples) {
    std::vector<unsigned char> bytes;
    std::string reason;
    if (!image_codec().encode(extension.substr(1).c_str(), path.c_str(), width, height, channels, float_samples, samples,
                              &bytes, &reason))
        throw InputError(path + ": cannot write: " + reason);
    return std::string(bytes.begin(), bytes.end());
}

// Whether `path` is a device or a FIFO, which is written in place (/dev/stdout, a pipe).
bool is_stream(const std::string& path) {
    std::error_code error;
    const auto type = std::filesystem::status(path, error).type();
    return type == std::filesystem::file_type::character || type == std::filesystem::file_type::fifo;
}

std::string checked_extension(const std::string& path) {
    const std::string extension = lower_extension(path);
    if (extension.empty() && is_stream(path)) return ".png"; // -o /dev/stdout, -o /dev/null
    const auto& known = writable_image_extensions();
    if (std::find(known.begin(), known.end(), extension) == known.end()) {
        if (extension.empty())
            throw InputError(path + ": no image format extension (use " + extensions_list() + ")");
        throw InputError(path + ": unknown image format '" + extension + "' (use " + extensions_list() + ")");
    }
    return extension;
}

std::string encode_pixels(const std::string& path, int width, int height, std::span<const Rgba8> pixels, int channels) {
    if (width < 1 || height < 1 || pixels.size() != std::size_t(width) * std::size_t(height))
        throw std::invalid_argument("write_image_file: " + std::to_string(pixels.size()) + " pixels for " +
                                    std::to_string(width) + "x" + std::to_string(height));
    const std::string extension = checked_extension(path);
    if (extension == ".exr") {
        // OpenEXR has no 8-bit samples: store k/255 as float, which reads back as k.
        ImageF image{width, height, {}};
        image.rgba.reserve(pixels.size() * 4);
        for (const Rgba8& pixel : pixels)
            for (std::uint8_t code : pixel) image.rgba.push_back(code / 255.0);
        return encode_exr_image(path, image);
    }
    const bool stores_alpha = image_codec().stores_alpha(extension.substr(1).c_str());
    if (!stores_alpha && channels == 4) channels = 3;
    if (!stores_alpha && channels == 2) channels = 1;
    std::vector<std::uint8_t> samples;
    samples.reserve(pixels.size() * std::size_t(channels));
    for (const Rgba8& pixel : pixels) {
        switch (channels) {
        case 1: samples.push_back(pixel[0]); break;
        case 2: samples.insert(samples.end(), {pixel[0], pixel[3]}); break;
        case 3: samples.insert(samples.end(), {pixel[0], pixel[1], pixel[2]}); break;
        default: samples.insert(samples.end(), pixel.begin(), pixel.end()); break;
        }
    }
    return encode_samples(path, extension, width, height, channels, false, samples.data());
}

// Binary PGM/PPM (P5, P6) whose maxval is not 255 are read here: OpenImageIO 2.4 rescales
// such samples with a rounding error (16-bit 65535 reads as 65534, 10-bit 339 as 84 instead
// of 85 after conversion). Each sample v becomes round(255·v/maxval), half up, in integers.
// Returns nothing for every other file.
[[noreturn]] void fail_size(const std::string& path, long width, long height, const RequiredSize& required) {
    throw InputError(required.context + "image " + path + " is " + std::to_string(width) + "x" + std::to_string(height) +
                     ", but " + required.what + " " + std::to_string(required.width) + "x" + std::to_string(required.height));
}

std::optional<Texture> read_deep_netpbm(const std::string& path, const std::optional<RequiredSize>& required) {
    std::ifstream in(path, std::ios::binary);
    char magic[2] = {0, 0};
    if (!in.read(magic, 2) || magic[0] != 'P' || (magic[1] != '5' && magic[1] != '6')) return std::nullopt;
    auto fail = [&](const std::string& why) -> Texture { throw InputError(path + ": cannot read image: " + why); };
    // Header fields are separated by whitespace; '#' starts a comment up to the end of line.
    auto header_number = [&]() -> long {
        int c = in.get();
        while (c != EOF && (std::isspace(c) || c == '#')) {
            if (c == '#')
                while (c != EOF && c != '\n') c = in.get();
            c = in.get();
        }
        long value = -1;
        while (c != EOF && std::isdigit(c)) {
            value = (value < 0 ? 0 : value) * 10 + (c - '0');
            if (value > 1L << 30) return -1;
            c = in.get();
        }
        if (value >= 0 && !std::isspace(c)) return -1; // exactly one whitespace byte ends the field
        return value;
    };
    const long width = header_number(), height = header_number(), maxval = header_number();
    if (width < 1 || height < 1 || maxval < 1 || maxval > 65535 || width * height > max_image_pixels)
        return fail("malformed PNM header");
    if (required && (width != required->width || height != required->height)) fail_size(path, width, height, *required);
    if (maxval == 255) return std::nullopt; // 8-bit: OpenImageIO reads it as stored
    const int channels = magic[1] == '5' ? 1 : 3;
    const std::size_t bytes_per_sample = maxval > 255 ? 2 : 1;
    const std::size_t sample_count = std::size_t(width) * std::size_t(height) * std::size_t(channels);
    std::vector<unsigned char> bytes(sample_count * bytes_per_sample);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()))) return fail("file is truncated");
    std::vector<std::uint8_t> samples(sample_count);
    for (std::size_t i = 0; i < sample_count; ++i) {
        const long value = bytes_per_sample == 2 ? (long(bytes[2 * i]) << 8) | bytes[2 * i + 1] : long(bytes[i]);
        if (value > maxval) return fail("sample " + std::to_string(value) + " exceeds maxval " + std::to_string(maxval));
        samples[i] = std::uint8_t((2 * 255 * value + maxval) / (2 * maxval));
    }
    return texture_from_samples(int(width), int(height), channels, samples);
}

} // namespace

const std::vector<std::string>& writable_image_extensions() {
    static const std::vector<std::string> extensions = {".png", ".tga", ".ppm", ".bmp",  ".tif",
                                                        ".tiff", ".jpg", ".jpeg", ".exr"};
    return extensions;
}

Texture read_image_file(const std::string& path, const std::optional<RequiredSize>& required) {
    check_input_file(path);
    if (auto deep = read_deep_netpbm(path, required)) return *deep;

    int width = 0, height = 0, channels = 0;
    std::vector<std::uint8_t> samples;
    std::string reason;
    if (!image_codec().read(path.c_str(), max_image_pixels, required ? required->width : 0, required ? required->height : 0,
                            &width, &height, &channels, &samples, &reason)) {
        if (required && reason.empty()) fail_size(path, width, height, *required);
        throw InputError(path + ": cannot read image: " + reason);
    }
    return texture_from_samples(width, height, channels, samples);
}

std::string encode_image(const std::string& path, int width, int height, std::span<const Rgba8> pixels) {
    return encode_pixels(path, width, height, pixels, 4);
}

std::string encode_texture(const std::string& path, const Texture& texture) {
    int channels = 4;
    switch (texture.base_format) {
    case TextureFormat::Luminance: channels = 1; break;
    case TextureFormat::LuminanceAlpha: channels = 2; break;
    case TextureFormat::Rgb: channels = 3; break;
    case TextureFormat::Rgba:
    case TextureFormat::Alpha: channels = 4; break;
    }
    return encode_pixels(path, texture.width, texture.height, texture.texels, channels);
}

std::string encode_exr_image(const std::string& path, const ImageF& image) {
    if (lower_extension(path) != ".exr") throw InputError(path + ": a float image is written as OpenEXR (.exr)");
    const std::size_t pixel_count = std::size_t(image.width) * std::size_t(image.height);
    if (image.width < 1 || image.height < 1 || image.rgba.size() != pixel_count * 4)
        throw std::invalid_argument("encode_exr_image: " + std::to_string(image.rgba.size()) + " values for " +
                                    std::to_string(image.width) + "x" + std::to_string(image.height));
    std::vector<float> samples(image.rgba.begin(), image.rgba.end());
    return encode_samples(path, ".exr", image.width, image.height, 4, true, samples.data());
}

void write_image_file(const std::string& path, int width, int height, std::span<const Rgba8> pixels) {
    write_file_atomically(path, encode_image(path, width, height, pixels));
}

void write_texture_file(const std::string& path, const Texture& texture) {
    write_file_atomically(path, encode_texture(path, texture));
}

void write_exr_file(const std::string& path, const ImageF& image) { write_file_atomically(path, encode_exr_image(path, image)); }

} // namespace passplan::runtime
