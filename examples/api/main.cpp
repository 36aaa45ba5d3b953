// passplan API example: compile `AB + CD` for GL ES 1.1, bind two textures from memory (one
// packed, one the left part of a wider image) and two procedural ones, execute into our own
// buffer, print the error the 8-bit pipeline made, and check every pixel against the
// arithmetic the plan performs. Exits 1 on any mismatch.

#include <passplan/passplan.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace {

constexpr int width = 64;
constexpr int height = 64;
// B is the left 64 columns of a 72-column image: its rows are 72·4 bytes apart.
constexpr std::size_t b_stride = 72 * 4;

// round(a·b/255) for 8-bit codes: what one MODULATE unit computes (a product never ties).
int modulate(int a, int b) { return (a * b + 127) / 255; }

// Texel x of gradient:x at this width: round(255·x/(width − 1)), half up.
int gradient_x(int x) { return (510 * x + (width - 1)) / (2 * (width - 1)); }

// Texel (x, y) of checker:8: 255 where ⌊x/8⌋ + ⌊y/8⌋ is odd.
int checker_8(int x, int y) { return (x / 8 + y / 8) % 2 ? 255 : 0; }

// Our own textures, RGBA8, top row first: A packed, B with rows b_stride bytes apart whose
// last 8 texels (not part of B) are 0xFF.
std::vector<std::uint8_t> texture_a() {
    std::vector<std::uint8_t> texels;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            texels.insert(texels.end(), {std::uint8_t(4 * x), std::uint8_t(255 - 4 * y), std::uint8_t(x * y % 256), 255});
    return texels;
}

std::vector<std::uint8_t> texture_b() {
    std::vector<std::uint8_t> texels(b_stride * height, 0xFF);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            std::uint8_t* texel = &texels[std::size_t(y) * b_stride + std::size_t(x) * 4];
            texel[0] = std::uint8_t(4 * y);
            texel[1] = 128;
            texel[2] = std::uint8_t(255 - 3 * x);
            texel[3] = 255;
        }
    return texels;
}

} // namespace

int main() {
    try {
        // Two passes on gles11: A·B on the two texture units, then C·D added by blending ONE, ONE.
        passplan::api::Program program = passplan::api::compile("AB + CD", "gles11");
        std::printf("passplan %s (headers %s); the plan for %s computes '%s' and reads",
                    std::string(passplan::api::version()).c_str(), PASSPLAN_VERSION_STRING, program.target().c_str(),
                    program.expression().c_str());
        for (const std::string& texture : program.textures()) std::printf(" %s", texture.c_str());
        std::printf("\n");

        const std::vector<std::uint8_t> a = texture_a(), b = texture_b();
        passplan::api::Inputs inputs(width, height);
        inputs.bind("A", a, width, height).bind("B", b, width, height, b_stride);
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
                const std::size_t at_b = std::size_t(y) * b_stride + std::size_t(x) * 4;
                for (int channel = 0; channel < 4; ++channel) {
                    const int ab = modulate(a[at + channel], b[at_b + channel]);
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
