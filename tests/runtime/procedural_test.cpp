#include "runtime/procedural.hpp"

#include "runtime/prng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

namespace passplan::runtime {
namespace {

std::vector<Rgba8> greys(std::initializer_list<int> values) {
    std::vector<Rgba8> texels;
    for (int value : values) texels.push_back({std::uint8_t(value), std::uint8_t(value), std::uint8_t(value), std::uint8_t(value)});
    return texels;
}

TEST(SplitMix64, MatchesThePublishedReferenceOutputs) {
    // Vigna's reference splitmix64.c, seeded with 0 and with 1234567.
    SplitMix64 zero(0);
    EXPECT_EQ(zero.next(), 0xE220A8397B1DCDAFull);
    EXPECT_EQ(zero.next(), 0x6E789E6AA1B965F4ull);
    EXPECT_EQ(zero.next(), 0x06C45D188009454Full);
    EXPECT_EQ(zero.next(), 0xF88BB8A8724C81ECull);
    SplitMix64 other(1234567);
    EXPECT_EQ(other.next(), 6457827717110365317ull);
    EXPECT_EQ(other.next(), 3203168211198807973ull);
    EXPECT_EQ(other.next(), 9817491932198370423ull);
    EXPECT_EQ(other.next(), 4593380528125082431ull);
    EXPECT_EQ(other.next(), 16408922859458223821ull);
}

TEST(SplitMix64, OutputAtEqualsTheSequence) {
    for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xFFFFFFFFFFFFFFFFull}) {
        SplitMix64 generator(seed);
        for (std::uint64_t index = 0; index < 1000; ++index)
            ASSERT_EQ(SplitMix64::output_at(seed, index), generator.next()) << seed << " " << index;
    }
}

TEST(GradientCode, RoundsHalfUpAndIsZeroForOneTexel) {
    EXPECT_EQ(gradient_code(0, 1), 0);
    EXPECT_EQ(gradient_code(0, 2), 0);
    EXPECT_EQ(gradient_code(1, 2), 255);
    EXPECT_EQ(gradient_code(1, 3), 128); // 127.5 rounds up
    EXPECT_EQ(gradient_code(1, 4), 85);
    EXPECT_EQ(gradient_code(2, 4), 170);
    EXPECT_EQ(gradient_code(1, 511), 1); // 255/510 = 0.5 exactly rounds up
}

TEST(GradientCode, EqualsRoundedRealRampForEverySizeUpTo600) {
    for (int count = 2; count <= 600; ++count)
        for (int position = 0; position < count; ++position) {
            // IEEE division is correctly rounded, so exact ties stay exact and lround takes them up.
            const long expected = std::lround(255.0 * position / (count - 1));
            ASSERT_EQ(gradient_code(position, count), expected) << position << " of " << count;
        }
}

TEST(GradientTexture, XRampsAlongRowsInEveryChannel) {
    const Texture texture = gradient_texture(GradientAxis::X, 3, 2);
    EXPECT_EQ(texture.width, 3);
    EXPECT_EQ(texture.height, 2);
    EXPECT_EQ(texture.base_format, TextureFormat::Rgba);
    EXPECT_EQ(texture.texels, greys({0, 128, 255, 0, 128, 255}));
}

TEST(GradientTexture, YRampsDownFromTheTopRow) {
    const Texture texture = gradient_texture(GradientAxis::Y, 2, 4);
    EXPECT_EQ(texture.texels, greys({0, 0, 85, 85, 170, 170, 255, 255}));
}

TEST(GradientTexture, OneTexelWideIsZero) {
    EXPECT_EQ(gradient_texture(GradientAxis::X, 1, 2).texels, greys({0, 0}));
    EXPECT_EQ(gradient_texture(GradientAxis::Y, 2, 1).texels, greys({0, 0}));
}

TEST(GradientTexture, XAndYAt256EnumerateEvery8BitPairOnce) {
    const Texture a = gradient_texture(GradientAxis::X, 256, 256);
    const Texture b = gradient_texture(GradientAxis::Y, 256, 256);
    std::set<std::pair<int, int>> pairs;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            ASSERT_EQ(a.at(x, y)[0], x);
            ASSERT_EQ(b.at(x, y)[0], y);
            pairs.insert({a.at(x, y)[0], b.at(x, y)[0]});
        }
    EXPECT_EQ(pairs.size(), 65536u);
}

TEST(SolidColorTexture, FillsEveryTexel) {
    const Texture texture = solid_color_texture({1, 2, 3, 4}, 2, 2);
    EXPECT_EQ(texture.base_format, TextureFormat::Rgba);
    EXPECT_EQ(texture.texels, std::vector<Rgba8>(4, Rgba8{1, 2, 3, 4}));
}

TEST(CheckerTexture, TopLeftSquareIsBlack) {
    const Texture texture = checker_texture(2, 5, 4);
    EXPECT_EQ(texture.texels, greys({0,   0,   255, 255, 0,   //
                                     0,   0,   255, 255, 0,   //
                                     255, 255, 0,   0,   255, //
                                     255, 255, 0,   0,   255}));
}

TEST(CheckerTexture, SizeOneAlternatesEveryTexel) {
    EXPECT_EQ(checker_texture(1, 3, 2).texels, greys({0, 255, 0, 255, 0, 255}));
}

TEST(CheckerTexture, SquareLargerThanImageIsAllBlack) {
    EXPECT_EQ(checker_texture(8, 3, 3).texels, std::vector<Rgba8>(9, Rgba8{0, 0, 0, 0}));
}

TEST(NoiseTexture, TexelIsTheLowBytesOfOutputNumberItsIndex) {
    const Texture texture = noise_texture(1, 7, 5);
    EXPECT_EQ(texture.base_format, TextureFormat::Rgba);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) {
            const std::uint64_t word = SplitMix64::output_at(1, std::uint64_t(y * 7 + x));
            const Rgba8 expected{std::uint8_t(word), std::uint8_t(word >> 8), std::uint8_t(word >> 16),
                                 std::uint8_t(word >> 24)};
            ASSERT_EQ(texture.at(x, y), expected);
        }
    // Seed 1, first output 0x910a2dec89025cc1: r = 0xc1, g = 0x5c, b = 0x02, a = 0x89.
    EXPECT_EQ(texture.at(0, 0), (Rgba8{0xc1, 0x5c, 0x02, 0x89}));
}

TEST(NoiseTexture, IsDeterministicPerSeedAndDiffersBetweenSeeds) {
    EXPECT_EQ(noise_texture(7, 16, 16).texels, noise_texture(7, 16, 16).texels);
    EXPECT_NE(noise_texture(7, 16, 16).texels, noise_texture(8, 16, 16).texels);
}

// Chi-square statistic of `counts` against a uniform expectation.
double chi_square(const std::vector<int>& counts, double expected) {
    double sum = 0;
    for (int count : counts) sum += (count - expected) * (count - expected) / expected;
    return sum;
}

TEST(NoiseTexture, ChannelsAreUniformAndIndependent) {
    const Texture texture = noise_texture(1, 256, 256);
    // 255 degrees of freedom: the 99.9 % quantile is 330.5.
    for (int channel = 0; channel < 4; ++channel) {
        std::vector<int> counts(256, 0);
        for (const Rgba8& texel : texture.texels) ++counts[texel[std::size_t(channel)]];
        EXPECT_LT(chi_square(counts, 256.0), 330.5) << "channel " << channel;
    }
    // Joint distribution of the high nibbles of each pair of channels: also 256 cells.
    for (int first = 0; first < 4; ++first)
        for (int second = first + 1; second < 4; ++second) {
            std::vector<int> counts(256, 0);
            for (const Rgba8& texel : texture.texels)
                ++counts[(texel[std::size_t(first)] >> 4) * 16 + (texel[std::size_t(second)] >> 4)];
            EXPECT_LT(chi_square(counts, 256.0), 330.5) << "channels " << first << ", " << second;
        }
}

TEST(GenerateProcedural, DispatchesOnTheKind) {
    EXPECT_EQ(generate_procedural(Gradient{GradientAxis::Y}, 3, 3).texels, gradient_texture(GradientAxis::Y, 3, 3).texels);
    EXPECT_EQ(generate_procedural(SolidColor{{9, 8, 7, 6}}, 2, 1).texels, solid_color_texture({9, 8, 7, 6}, 2, 1).texels);
    EXPECT_EQ(generate_procedural(Checker{3}, 7, 7).texels, checker_texture(3, 7, 7).texels);
    EXPECT_EQ(generate_procedural(Noise{99}, 5, 3).texels, noise_texture(99, 5, 3).texels);
}

TEST(GenerateProcedural, RejectsAnEmptySize) {
    EXPECT_THROW(generate_procedural(Checker{1}, 0, 4), std::invalid_argument);
    EXPECT_THROW(generate_procedural(Gradient{}, 4, -1), std::invalid_argument);
    EXPECT_THROW(checker_texture(0, 4, 4), std::invalid_argument);
}

TEST(SpecText, NamesEveryKind) {
    EXPECT_EQ(spec_text(Gradient{GradientAxis::X}), "gradient:x");
    EXPECT_EQ(spec_text(Gradient{GradientAxis::Y}), "gradient:y");
    EXPECT_EQ(spec_text(SolidColor{{255, 0, 16, 171}}), "#ff0010ab");
    EXPECT_EQ(spec_text(Checker{8}), "checker:8");
    EXPECT_EQ(spec_text(Noise{18446744073709551615ull}), "noise:18446744073709551615");
}

} // namespace
} // namespace passplan::runtime
