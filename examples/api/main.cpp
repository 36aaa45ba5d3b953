// passplan API example: compile `AB + CD` for GL ES 1.1, bind two textures from memory and
// two procedural ones, execute into our own buffer, print the error the 8-bit pipeline made,
// and check every pixel against the arithmetic the plan performs. Exits 1 on any mismatch.

#include <passplan/passplan.hpp>

#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

constexpr int width = 64;
constexpr int height = 64;

// round(a·b/255) for 8-bit codes: what one MODULATE unit computes (a product never ties).
int modulate(int a, int b) { return (a * b + 127) / 255; }

// Texel x of gradient:x at this width: round(255·x/(width − 1)), half up.
int gradient_x(int x) { return (510 * x + (width - 1)) / (2 * (width - 1)); }

// Texel (x, y) of checker:8: 255 where ⌊x/8⌋ + ⌊y/8⌋ is odd.
int checker_8(int x, int y) { return (x / 8 + y / 8) % 2 ? 255 : 0; }

// Our own textures, RGBA8, top row first.
std::vector<std::uint8_t> texture_a() {
    std::vector<std::uint8_t> texels;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            texels.insert(texels.end(), {std::uint8_t(4 * x), std::uint8_t(255 - 4 * y), std::uint8_t(x * y % 256), 255});
    return texels;
}

std::vector<std::uint8_t> texture_b() {
    std::vector<std::uint8_t> texels;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            texels.insert(texels.end(), {std::uint8_t(4 * y), 128, std::uint8_t(255 - 3 * x), 255});
    return texels;
}

} // namespace

int main() {
    try {
        // Two passes on gles11: A·B on the two texture units, then C·D added by blending ONE, ONE.
        passplan::api::Program program = passplan::api::compile("AB + CD", "gles11");

        const std::vector<std::uint8_t> a = texture_a(), b = texture_b();
        passplan::api::Inputs inputs(width, height);
        inputs.bind("A", a, width, height).bind("B", b, width, height);
        inputs.bind("C", "checker:8").bind("D", "gradient:x");

        std::vector<std::uint8_t> image(passplan::api::output_bytes(inputs)); // RGBA8, top row first
        passplan::api::RunResult result = passplan::api::execute(program, inputs, image);

        const passplan::api::ErrorMetrics& error = *result.error;
        std::printf("AB + CD on gles11: %d passes, %dx%d, error max %.3f LSB (rounding %.3f, saturation %.3f), "
                    "rms %.3f LSB\n",
                    result.counters.passes_run, width, height, error.max_lsb, error.rounding_max_lsb,
                    error.saturation_max_lsb, error.rms_lsb);

        // Each pass rounds once; the blend adds the two codes and saturates at 255.
        int mismatches = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const std::size_t at = (std::size_t(y) * width + std::size_t(x)) * 4;
                for (int channel = 0; channel < 4; ++channel) {
                    const int ab = modulate(a[at + channel], b[at + channel]);
                    const int cd = modulate(checker_8(x, y), gradient_x(x));
                    const int expected = ab + cd > 255 ? 255 : ab + cd;
                    if (image[at + channel] != expected) {
                        if (++mismatches <= 5)
                            std::printf("pixel (%d, %d) channel %d: %d, expected %d\n", x, y, channel,
                                        image[at + channel], expected);
                    }
                }
            }
        }
        if (mismatches > 0 || error.max_lsb > 1.0) {
            std::printf("%d mismatching samples\n", mismatches);
            return 1;
        }
        std::printf("all %d pixels as expected; pixel (63, 8) = (%d, %d, %d, %d)\n", width * height,
                    image[(8 * width + 63) * 4], image[(8 * width + 63) * 4 + 1], image[(8 * width + 63) * 4 + 2],
                    image[(8 * width + 63) * 4 + 3]);
        return 0;
    } catch (const passplan::InputError& failure) {
        std::fprintf(stderr, "%s", failure.diagnostic().render().c_str());
        return 2;
    }
}
