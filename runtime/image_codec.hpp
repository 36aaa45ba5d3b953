#pragma once
// The image library behind runtime/image_io.hpp (OpenImageIO) is a module of its own,
// loaded the first time an image is read or written, so that commands which touch no image
// start without loading its few hundred shared libraries. This is the module's interface:
// plain functions that report failure by a reason string, never by exception.

#include <cstdint>
#include <string>
#include <vector>

namespace passplan::runtime {

struct ImageCodec {
    // Reads `path` as width × height pixels of `channels` (1..4: extra channels dropped)
    // 8-bit samples: 8-bit files as stored, other depths as round(clamp(v, 0, 1)·255), NaN 0.
    // The header is checked before any pixel is allocated: more than `max_pixels` pixels is a
    // failure, and so is a size other than required_width × required_height when those are
    // not 0; then `width` and `height` are the header's and `reason` is empty.
    bool (*read)(const char* path, std::int64_t max_pixels, int required_width, int required_height, int* width,
                 int* height, int* channels, std::vector<std::uint8_t>* samples, std::string* reason);

    // Encodes interleaved samples (8-bit, or 32-bit float when `float_samples`) in the format
    // `format` names ("png", "tga", "exr", ...), in memory. `name` is used in messages only.
    bool (*encode)(const char* format, const char* name, int width, int height, int channels, bool float_samples,
                   const void* samples, std::vector<unsigned char>* bytes, std::string* reason);

    // Whether `format` stores an alpha channel.
    bool (*stores_alpha)(const char* format);
};

// The module's one exported symbol.
using ImageCodecEntry = const ImageCodec* (*)();
inline constexpr const char* image_codec_entry_name = "passplan_image_codec";

// The loaded module; the first call loads it. Throws std::runtime_error when it cannot be
// found (an installation problem: exit status 1).
const ImageCodec& image_codec();

} // namespace passplan::runtime
