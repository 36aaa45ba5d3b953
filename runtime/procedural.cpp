#include "runtime/procedural.hpp"

#include "runtime/prng.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace passplan::runtime {

namespace {

Texture blank_texture(int width, int height) {
    if (width < 1 || height < 1)
        throw std::invalid_argument("procedural texture size must be positive, got " + std::to_string(width) +
                                    "x" + std::to_string(height));
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.base_format = TextureFormat::Rgba;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    return texture;
}

Rgba8 grey(std::uint8_t value) { return {value, value, value, value}; }

} // namespace

std::uint8_t gradient_code(int position, int count) {
    if (count <= 1) return 0;
    // round(255·p/(c−1)) half up, in integers: ⌊(2·255·p + (c−1)) / (2·(c−1))⌋.
    const long long denominator = 2LL * (count - 1);
    return std::uint8_t((2LL * 255 * position + (count - 1)) / denominator);
}

Texture gradient_texture(GradientAxis axis, int width, int height) {
    Texture texture = blank_texture(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            texture.at(x, y) = grey(axis == GradientAxis::X ? gradient_code(x, width) : gradient_code(y, height));
    return texture;
}

Texture solid_color_texture(Rgba8 color, int width, int height) {
    Texture texture = blank_texture(width, height);
    std::fill(texture.texels.begin(), texture.texels.end(), color);
    return texture;
}

Texture checker_texture(int square_size, int width, int height) {
    if (square_size < 1) throw std::invalid_argument("checker square size must be positive");
    Texture texture = blank_texture(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            texture.at(x, y) = grey(((x / square_size + y / square_size) % 2 == 1) ? 255 : 0);
    return texture;
}

Texture noise_texture(std::uint64_t seed, int width, int height) {
    Texture texture = blank_texture(width, height);
    SplitMix64 generator(seed);
    for (Rgba8& texel : texture.texels) {
        const std::uint64_t word = generator.next();
        texel = {std::uint8_t(word), std::uint8_t(word >> 8), std::uint8_t(word >> 16), std::uint8_t(word >> 24)};
    }
    return texture;
}

Texture generate_procedural(const ProceduralTexture& texture, int width, int height) {
    struct Generate {
        int width, height;
        Texture operator()(const Gradient& g) const { return gradient_texture(g.axis, width, height); }
        Texture operator()(const SolidColor& c) const { return solid_color_texture(c.color, width, height); }
        Texture operator()(const Checker& c) const { return checker_texture(c.square_size, width, height); }
        Texture operator()(const Noise& n) const { return noise_texture(n.seed, width, height); }
    };
    return std::visit(Generate{width, height}, texture);
}

std::string spec_text(const ProceduralTexture& texture) {
    struct Describe {
        std::string operator()(const Gradient& g) const {
            return g.axis == GradientAxis::X ? "gradient:x" : "gradient:y";
        }
        std::string operator()(const SolidColor& c) const {
            char text[10];
            std::snprintf(text, sizeof text, "#%02x%02x%02x%02x", c.color[0], c.color[1], c.color[2], c.color[3]);
            return text;
        }
        std::string operator()(const Checker& c) const { return "checker:" + std::to_string(c.square_size); }
        std::string operator()(const Noise& n) const { return "noise:" + std::to_string(n.seed); }
    };
    return std::visit(Describe{}, texture);
}

} // namespace passplan::runtime
