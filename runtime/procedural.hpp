#pragma once
// Procedural textures: inputs defined by a formula instead of a file, so that a run can be
// reproduced from its command line alone. With A = gradient x and B = gradient y on a
// 256×256 image, pixel (x, y) holds the 8-bit pair (x, y): one frame enumerates all 65,536
// pairs. The spec strings that name them (`gradient:x`, `checker:8`, …) are parsed in
// runtime/binding_spec; docs/bindings.md defines every texel exactly.
//
// Every procedural texture has base format RGBA and sets all four channels, alpha included.

#include "runtime/image.hpp"

#include <cstdint>
#include <string>
#include <variant>

namespace passplan::runtime {

enum class GradientAxis : unsigned char { X, Y };

// Every channel of texel (x, y) is round(255·x/(W−1)) for X (0 when W = 1); likewise y/(H−1)
// for Y, y counted from the top row.
struct Gradient {
    GradientAxis axis = GradientAxis::X;
    friend bool operator==(const Gradient&, const Gradient&) = default;
};

// Every texel is `color` (`const:r,g,b[,a]` and `#rrggbb[aa]`).
struct SolidColor {
    Rgba8 color{0, 0, 0, 255};
    friend bool operator==(const SolidColor&, const SolidColor&) = default;
};

// Squares of square_size × square_size texels; the square that holds the top-left texel is
// 0 in every channel, its neighbours 255: texel (x, y) is 255 when ⌊x/N⌋ + ⌊y/N⌋ is odd.
struct Checker {
    int square_size = 8; // N ≥ 1
    friend bool operator==(const Checker&, const Checker&) = default;
};

// Uniform bytes: texel i = y·W + x takes the four low bytes of SplitMix64 output number i
// (runtime/prng.hpp) as r (bits 0–7), g (8–15), b (16–23), a (24–31).
struct Noise {
    std::uint64_t seed = 0;
    friend bool operator==(const Noise&, const Noise&) = default;
};

using ProceduralTexture = std::variant<Gradient, SolidColor, Checker, Noise>;

// Texels of `texture` at width × height (both ≥ 1).
Texture generate_procedural(const ProceduralTexture& texture, int width, int height);

Texture gradient_texture(GradientAxis axis, int width, int height);
Texture solid_color_texture(Rgba8 color, int width, int height);
Texture checker_texture(int square_size, int width, int height);
Texture noise_texture(std::uint64_t seed, int width, int height);

// The 8-bit code of coordinate `position` on a ramp of `count` texels: round(255·p/(count−1)),
// half up; 0 when count is 1.
std::uint8_t gradient_code(int position, int count);

// The canonical spec text: "gradient:x", "#rrggbbaa" (lower case), "checker:N", "noise:SEED".
std::string spec_text(const ProceduralTexture& texture);

} // namespace passplan::runtime
