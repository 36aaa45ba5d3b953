#include "runtime/image_io.hpp"

#include "runtime/procedural.hpp"
#include "support/diagnostic.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace passplan::runtime {
namespace {

using passplan::testing::files_in;

template <class Action> std::string error_message(Action action) {
    try {
        action();
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "";
}


// Every (colour, alpha) pair once: r = x, g = y, b = x xor y, a = y. Alpha 0 with a non-zero
// colour shows that nothing is premultiplied on the way.
Texture all_pairs_texture() {
    Texture texture = solid_color_texture({0, 0, 0, 0}, 256, 256);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x)
            texture.at(x, y) = {std::uint8_t(x), std::uint8_t(y), std::uint8_t(x ^ y), std::uint8_t(y)};
    return texture;
}

void write_binary(const std::string& path, const std::string& header, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << header;
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

class ImageIo : public ::testing::Test {
protected:
    std::string folder = passplan::testing::scratch_directory(
        std::string("image_io_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(ImageIo, RgbaRoundTripsExactlyThroughPngTgaTiffBmpAndExr) {
    const Texture texture = all_pairs_texture();
    for (const char* extension : {".png", ".tga", ".tif", ".bmp", ".exr"}) {
        const std::string path = folder + "/pairs" + extension;
        write_image_file(path, texture.width, texture.height, texture.texels);
        const Texture read = read_image_file(path);
        EXPECT_EQ(read.width, 256) << extension;
        EXPECT_EQ(read.height, 256) << extension;
        EXPECT_EQ(read.base_format, TextureFormat::Rgba) << extension;
        EXPECT_TRUE(read.texels == texture.texels) << extension;
    }
    // Only the finished files remain: no temporaries beside them.
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"pairs.bmp", "pairs.exr", "pairs.png", "pairs.tga", "pairs.tif"}));
}

TEST_F(ImageIo, FormatsWithoutAlphaKeepRgbAndReadAlphaAsOne) {
    const Texture texture = all_pairs_texture();
    write_image_file(folder + "/pairs.ppm", texture.width, texture.height, texture.texels);
    const Texture read = read_image_file(folder + "/pairs.ppm");
    EXPECT_EQ(read.base_format, TextureFormat::Rgb);
    std::vector<Rgba8> expected = texture.texels;
    for (Rgba8& texel : expected) texel[3] = 255;
    EXPECT_TRUE(read.texels == expected);
}

TEST_F(ImageIo, TexturesKeepTheirChannelsThroughPng) {
    Texture luminance = gradient_texture(GradientAxis::X, 256, 1);
    luminance.base_format = TextureFormat::Luminance;
    for (Rgba8& texel : luminance.texels) texel[3] = 255;
    write_texture_file(folder + "/luminance.png", luminance);
    const Texture read_luminance = read_image_file(folder + "/luminance.png");
    EXPECT_EQ(read_luminance.base_format, TextureFormat::Luminance);
    EXPECT_EQ(read_luminance.texels, luminance.texels);

    Texture luminance_alpha = gradient_texture(GradientAxis::X, 256, 1);
    luminance_alpha.base_format = TextureFormat::LuminanceAlpha;
    for (Rgba8& texel : luminance_alpha.texels) texel[3] = std::uint8_t(255 - texel[0]);
    write_texture_file(folder + "/luminance_alpha.png", luminance_alpha);
    const Texture read_luminance_alpha = read_image_file(folder + "/luminance_alpha.png");
    EXPECT_EQ(read_luminance_alpha.base_format, TextureFormat::LuminanceAlpha);
    EXPECT_EQ(read_luminance_alpha.texels, luminance_alpha.texels);

    Texture rgb = noise_texture(5, 9, 7);
    rgb.base_format = TextureFormat::Rgb;
    for (Rgba8& texel : rgb.texels) texel[3] = 255;
    write_texture_file(folder + "/rgb.png", rgb);
    const Texture read_rgb = read_image_file(folder + "/rgb.png");
    EXPECT_EQ(read_rgb.base_format, TextureFormat::Rgb);
    EXPECT_EQ(read_rgb.texels, rgb.texels);
}

TEST_F(ImageIo, EightBitGreyscaleIsTakenAsStored) {
    std::vector<std::uint8_t> bytes(256);
    for (int value = 0; value < 256; ++value) bytes[std::size_t(value)] = std::uint8_t(value);
    write_binary(folder + "/grey.pgm", "P5\n16 16\n255\n", bytes);
    const Texture read = read_image_file(folder + "/grey.pgm");
    EXPECT_EQ(read.base_format, TextureFormat::Luminance);
    ASSERT_EQ(read.texels.size(), 256u);
    for (int value = 0; value < 256; ++value)
        ASSERT_EQ(read.texels[std::size_t(value)], (Rgba8{std::uint8_t(value), std::uint8_t(value), std::uint8_t(value), 255}));
}

TEST_F(ImageIo, SixteenBitSamplesRoundToNearestForEveryValue) {
    // All 65,536 values in a 16-bit PGM (big-endian samples).
    std::vector<std::uint8_t> bytes;
    for (int value = 0; value < 65536; ++value) {
        bytes.push_back(std::uint8_t(value >> 8));
        bytes.push_back(std::uint8_t(value));
    }
    write_binary(folder + "/deep.pgm", "P5\n256 256\n65535\n", bytes);
    const Texture read = read_image_file(folder + "/deep.pgm");
    EXPECT_EQ(read.base_format, TextureFormat::Luminance);
    for (int value = 0; value < 65536; ++value) {
        // round(v·255/65535) in integers; v·255/65535 = v/257 is never a tie.
        const int expected = (value * 255 + 32767) / 65535;
        ASSERT_EQ(read.texels[std::size_t(value)][0], expected) << value;
    }
    EXPECT_EQ(read.texels[128][0], 0);   // 0.498 LSB
    EXPECT_EQ(read.texels[129][0], 1);   // 0.502 LSB
    EXPECT_EQ(read.texels[33025][0], 129); // 128.502
    EXPECT_EQ(read.texels[65535][0], 255);
}

TEST_F(ImageIo, NetpbmWithAnyMaxvalRoundsHalfUp) {
    // 10-bit colour (P6, 2 bytes per sample): r = v, g = 1023 − v, b = v / 2.
    std::vector<std::uint8_t> bytes;
    for (int value = 0; value < 1024; ++value)
        for (int sample : {value, 1023 - value, value / 2}) {
            bytes.push_back(std::uint8_t(sample >> 8));
            bytes.push_back(std::uint8_t(sample));
        }
    write_binary(folder + "/ten_bit.ppm", "P6\n# ten bits\n1024 1\n1023\n", bytes);
    const Texture read = read_image_file(folder + "/ten_bit.ppm");
    EXPECT_EQ(read.base_format, TextureFormat::Rgb);
    auto expected = [](int value) { return (2 * 255 * value + 1023) / (2 * 1023); };
    for (int value = 0; value < 1024; ++value) {
        const Rgba8 want{std::uint8_t(expected(value)), std::uint8_t(expected(1023 - value)),
                         std::uint8_t(expected(value / 2)), 255};
        ASSERT_EQ(read.texels[std::size_t(value)], want) << value;
    }
    EXPECT_EQ(read.texels[339][0], 85); // 84.501

    // maxval 2 (one byte per sample): 1 is 127.5 and rounds up.
    write_binary(folder + "/three_level.pgm", "P5 3 1 2\n", {0, 1, 2});
    const Texture three = read_image_file(folder + "/three_level.pgm");
    EXPECT_EQ(three.texels, (std::vector<Rgba8>{{0, 0, 0, 255}, {128, 128, 128, 255}, {255, 255, 255, 255}}));
}

TEST_F(ImageIo, NetpbmErrorsNameTheFile) {
    write_binary(folder + "/short.pgm", "P5\n4 4\n1023\n", {0, 1, 2});
    EXPECT_EQ(error_message([&] { read_image_file(folder + "/short.pgm"); }),
              folder + "/short.pgm: cannot read image: file is truncated");
    write_binary(folder + "/over.pgm", "P5\n1 1\n1000\n", {0x03, 0xE9});
    EXPECT_EQ(error_message([&] { read_image_file(folder + "/over.pgm"); }),
              folder + "/over.pgm: cannot read image: sample 1001 exceeds maxval 1000");
    write_binary(folder + "/header.pgm", "P5\n4 x\n1023\n", {});
    EXPECT_EQ(error_message([&] { read_image_file(folder + "/header.pgm"); }),
              folder + "/header.pgm: cannot read image: malformed PNM header");
}

TEST_F(ImageIo, FloatSamplesAreClampedAndRoundedHalfUp) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double infinity = std::numeric_limits<double>::infinity();
    const std::vector<double> red{-0.5, 0.0, 0.25, 0.5, 1.5, 100 / 255.0, nan, infinity};
    ImageF pixels{8, 1, std::vector<double>(32, 1.0)};
    for (std::size_t i = 0; i < red.size(); ++i) pixels.rgba[i * 4] = red[i];
    write_exr_file(folder + "/values.exr", pixels);
    const Texture read = read_image_file(folder + "/values.exr");
    EXPECT_EQ(read.base_format, TextureFormat::Rgba);
    const std::vector<int> expected_red{0, 0, 64, 128, 255, 100, 0, 255};
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(read.texels[std::size_t(i)][0], expected_red[std::size_t(i)]) << "pixel " << i;
        EXPECT_EQ(read.texels[std::size_t(i)][3], 255) << "pixel " << i;
    }
}

TEST_F(ImageIo, ExtensionsAreCaseInsensitive) {
    const Texture texture = noise_texture(2, 3, 3);
    write_image_file(folder + "/upper.PNG", 3, 3, texture.texels);
    EXPECT_EQ(read_image_file(folder + "/upper.PNG").texels, texture.texels);
}

TEST_F(ImageIo, UnknownExtensionIsAnInputErrorAndWritesNothing) {
    const std::vector<Rgba8> pixels(4, Rgba8{1, 2, 3, 4});
    EXPECT_EQ(error_message([&] { write_image_file(folder + "/out.xyz", 2, 2, pixels); }),
              folder + "/out.xyz: unknown image format '.xyz' (use .png, .tga, .ppm, .bmp, .tif, .tiff, .jpg, .jpeg, .exr)");
    EXPECT_EQ(error_message([&] { write_image_file(folder + "/out", 2, 2, pixels); }),
              folder + "/out: no image format extension (use .png, .tga, .ppm, .bmp, .tif, .tiff, .jpg, .jpeg, .exr)");
    EXPECT_EQ(error_message([&] { write_exr_file(folder + "/heat.png", ImageF{1, 1, {0, 0, 0, 0}}); }),
              folder + "/heat.png: a float image is written as OpenEXR (.exr)");
    EXPECT_TRUE(files_in(folder).empty());
}

TEST_F(ImageIo, FailedWriteLeavesNoFile) {
    // The destination is a folder: the image is encoded, but cannot replace it.
    std::filesystem::create_directory(folder + "/taken.png");
    const std::vector<Rgba8> pixels(4, Rgba8{1, 2, 3, 4});
    EXPECT_EQ(error_message([&] { write_image_file(folder + "/taken.png", 2, 2, pixels); }),
              folder + "/taken.png: is a directory");
    EXPECT_EQ(files_in(folder), std::set<std::string>{"taken.png"});

    const std::string missing_folder = folder + "/no/such/folder/out.png";
    EXPECT_EQ(error_message([&] { write_image_file(missing_folder, 2, 2, pixels); }),
              missing_folder + ": no such folder '" + folder + "/no/such/folder'");
    EXPECT_EQ(files_in(folder), std::set<std::string>{"taken.png"});
}

TEST_F(ImageIo, ReadErrorsNameTheFile) {
    EXPECT_EQ(error_message([&] { read_image_file(folder + "/missing.png"); }), folder + "/missing.png: no such file");
    EXPECT_EQ(error_message([&] { read_image_file(folder); }), folder + ": is a directory");
    std::ofstream(folder + "/text.png") << "not an image\n";
    const std::string message = error_message([&] { read_image_file(folder + "/text.png"); });
    const std::string prefix = folder + "/text.png: cannot read image: ";
    EXPECT_EQ(message.substr(0, prefix.size()), prefix);
    EXPECT_GT(message.size(), prefix.size());
}

TEST_F(ImageIo, JpegOfAFlatColourReadsBackAsRgb) {
    const Texture texture = solid_color_texture({128, 64, 200, 255}, 16, 16);
    write_image_file(folder + "/flat.jpg", 16, 16, texture.texels);
    const Texture read = read_image_file(folder + "/flat.jpg");
    EXPECT_EQ(read.base_format, TextureFormat::Rgb);
    ASSERT_EQ(read.texels.size(), 256u);
    // JPEG is lossy (YCbCr at quality 100): within 2 codes of the flat colour.
    for (const Rgba8& texel : read.texels) {
        for (int channel = 0; channel < 3; ++channel)
            ASSERT_LE(std::abs(int(texel[std::size_t(channel)]) - int(texture.texels[0][std::size_t(channel)])), 2);
        ASSERT_EQ(texel[3], 255);
    }
}

TEST_F(ImageIo, WritableExtensionsAreListedInOrder) {
    EXPECT_EQ(writable_image_extensions(),
              (std::vector<std::string>{".png", ".tga", ".ppm", ".bmp", ".tif", ".tiff", ".jpg", ".jpeg", ".exr"}));
}

} // namespace
} // namespace passplan::runtime
