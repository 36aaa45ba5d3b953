#include "raster/sampler.hpp"

#include "raster/mipmap.hpp"
#include "runtime/prng.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace passplan::raster {
namespace {

double uniform(runtime::SplitMix64& random, double low, double high) {
    return low + (high - low) * double(random.next() >> 11) * 0x1p-53;
}

// A W×H texture whose texel (x, y) has red x, green y and blue/alpha from the generator.
runtime::Texture numbered_texture(int width, int height, std::uint64_t seed = 1) {
    runtime::SplitMix64 random(seed);
    runtime::Texture texture;
    texture.width = width;
    texture.height = height;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            texture.texels.push_back(runtime::Rgba8{std::uint8_t(x), std::uint8_t(y), std::uint8_t(random.next()), std::uint8_t(random.next())});
    return texture;
}

runtime::Texture random_texture(int width, int height, std::uint64_t seed) {
    runtime::SplitMix64 random(seed);
    runtime::Texture texture;
    texture.width = width;
    texture.height = height;
    for (int k = 0; k < width * height; ++k) {
        const std::uint64_t bits = random.next();
        texture.texels.push_back(runtime::Rgba8{std::uint8_t(bits), std::uint8_t(bits >> 8), std::uint8_t(bits >> 16), std::uint8_t(bits >> 24)});
    }
    return texture;
}

const SamplerState nearest_repeat{SampleFilter::Nearest, WrapMode::Repeat, WrapMode::Repeat};
const SamplerState nearest_clamp{SampleFilter::Nearest, WrapMode::ClampToEdge, WrapMode::ClampToEdge};
const SamplerState linear_repeat{SampleFilter::Linear, WrapMode::Repeat, WrapMode::Repeat};
const SamplerState linear_clamp{SampleFilter::Linear, WrapMode::ClampToEdge, WrapMode::ClampToEdge};

const SampleFilter every_filter[] = {SampleFilter::Nearest,
                                     SampleFilter::Linear,
                                     SampleFilter::NearestMipmapNearest,
                                     SampleFilter::LinearMipmapNearest,
                                     SampleFilter::NearestMipmapLinear,
                                     SampleFilter::LinearMipmapLinear};

TEST(SamplerNames, RoundTripAndUnknownNames) {
    for (SampleFilter filter : every_filter) EXPECT_EQ(sample_filter_from_name(name_of(filter)), filter);
    EXPECT_EQ(name_of(SampleFilter::NearestMipmapNearest), "nearest_mipmap_nearest");
    EXPECT_EQ(name_of(SampleFilter::LinearMipmapNearest), "linear_mipmap_nearest");
    EXPECT_EQ(name_of(SampleFilter::NearestMipmapLinear), "nearest_mipmap_linear");
    EXPECT_EQ(name_of(SampleFilter::LinearMipmapLinear), "linear_mipmap_linear");
    EXPECT_EQ(sample_filter_from_name("LINEAR_MIPMAP_LINEAR"), std::nullopt);
    EXPECT_EQ(sample_filter_from_name("trilinear"), std::nullopt);
    // The minification filter follows the magnification filter unless it is given.
    EXPECT_EQ(linear_clamp.min_filter, SampleFilter::Linear);
    EXPECT_EQ((SamplerState{}).min_filter, SampleFilter::Nearest);
    for (WrapMode wrap : {WrapMode::Repeat, WrapMode::ClampToEdge}) EXPECT_EQ(wrap_mode_from_name(name_of(wrap)), wrap);
    EXPECT_EQ(name_of(SampleFilter::Nearest), "nearest");
    EXPECT_EQ(name_of(SampleFilter::Linear), "linear");
    EXPECT_EQ(name_of(WrapMode::Repeat), "repeat");
    EXPECT_EQ(name_of(WrapMode::ClampToEdge), "clamp_to_edge");
    EXPECT_EQ(sample_filter_from_name("LINEAR"), std::nullopt);
    EXPECT_EQ(wrap_mode_from_name("clamp"), std::nullopt);
    EXPECT_EQ(sample_filter_from_name(""), std::nullopt);
    EXPECT_EQ((SamplerState{}), nearest_repeat);
    EXPECT_FALSE((SamplerState{SampleFilter::Nearest, WrapMode::Repeat, WrapMode::ClampToEdge}) == nearest_repeat);
}

TEST(SamplerWrap, IndicesForEveryModeIncludingExtremes) {
    for (int index = -20; index <= 20; ++index) {
        EXPECT_EQ(wrap_index(index, 4, WrapMode::Repeat), ((index % 4) + 4) % 4);
        EXPECT_EQ(wrap_index(index, 4, WrapMode::ClampToEdge), std::clamp(index, 0, 3));
        EXPECT_EQ(wrap_index(index, 1, WrapMode::Repeat), 0);
    }
    EXPECT_EQ(wrap_index(0x1p60 + 3 * 0x1p20, 8, WrapMode::Repeat), 0);
    EXPECT_EQ(wrap_index(-0x1p60 - 8.0 * 7, 8, WrapMode::Repeat), 0);
    EXPECT_EQ(wrap_index(1e300, 16, WrapMode::ClampToEdge), 15);
    EXPECT_EQ(wrap_index(-1e300, 16, WrapMode::ClampToEdge), 0);
    EXPECT_EQ(wrap_index(NAN, 16, WrapMode::ClampToEdge), 0);
    EXPECT_EQ(wrap_index(NAN, 16, WrapMode::Repeat), 0);
    EXPECT_EQ(wrap_index(INFINITY, 16, WrapMode::Repeat), 0);
    EXPECT_EQ(wrap_index(INFINITY, 16, WrapMode::ClampToEdge), 15);
}

TEST(SamplerNearest, SelectsFloorOfUAndWraps) {
    const runtime::Texture texture = numbered_texture(4, 2);
    // u = 4s: s in [k/4, (k+1)/4) selects column k; t = 0 is the first (top) row.
    const std::pair<double, int> repeat_columns[] = {{0.0, 0}, {0.2499, 0}, {0.25, 1}, {0.74, 2}, {0.99, 3},
                                                     {-0.25, 3}, {-0.01, 3}, {1.0, 0}, {1.25, 1}, {-4.5, 2}};
    for (const auto& [s, column] : repeat_columns) {
        EXPECT_EQ(sample(texture, nearest_repeat, s, 0.25)[0], column) << "s " << s;
        EXPECT_EQ(sample(texture, nearest_repeat, s, 0.25)[1], 0) << "s " << s;
    }
    const std::pair<double, int> clamp_columns[] = {{-0.25, 0}, {-100, 0}, {1.0, 3}, {1.25, 3}, {0.5, 2}};
    for (const auto& [s, column] : clamp_columns) EXPECT_EQ(sample(texture, nearest_clamp, s, 0)[0], column) << "s " << s;
    EXPECT_EQ(sample(texture, nearest_repeat, 0.1, 0.5)[1], 1);  // v = 1: the second row
    EXPECT_EQ(sample(texture, nearest_repeat, 0.1, 1.25)[1], 0); // v = 2.5 → 2 mod 2
    EXPECT_EQ(sample(texture, nearest_clamp, 0.1, 1.25)[1], 1);
    EXPECT_EQ(sample(texture, nearest_repeat, 0.1, -0.25)[1], 1);
    EXPECT_EQ(sample(texture, nearest_repeat, 0.6, 0.7), texture.at(2, 1));
    // Coordinates far beyond the integer range still wrap exactly: u = 2^42 + 1.
    EXPECT_EQ(sample(texture, nearest_repeat, 0x1p40 + 0.25, 0)[0], 1);
    EXPECT_EQ(sample(texture, nearest_clamp, 0x1p40 + 0.25, 0)[0], 3);
    EXPECT_EQ(sample(texture, linear_repeat, 0x1p40 + 0.375, 0.25)[0], 1); // u − ½ = 2^42 + 1, α = 0
    EXPECT_EQ(sample(texture, linear_repeat, -0x1p40 + 0.375, 0.25)[0], 1);
    EXPECT_EQ(sample(texture, linear_clamp, -0x1p40, 0.25)[0], 0);
    EXPECT_EQ(sample(texture, linear_clamp, INFINITY, 0.25)[0], 3);
    EXPECT_EQ(sample(texture, nearest_repeat, NAN, 0.25)[0], 0);
    const auto exact = sample_exact(texture, nearest_repeat, 0.6, 0.7);
    for (std::size_t channel = 0; channel < 4; ++channel) EXPECT_EQ(exact[channel], texture.at(2, 1)[channel] / 255.0);
}

// The documented one-axis rule with weight a of the second texel (real arithmetic, half up).
int documented_linear(int first, int second, int a) {
    return int(std::floor(((256.0 - a) * first + double(a) * second) / 256.0 + 0.5));
}

TEST(SamplerLinear, IntegerFormulaEqualsTheDocumentedRuleForEveryWeightAndTexelPair) {
    // A 2×1 (and 1×2) texture: at u − ½ = a/256 + δ the filter mixes texel 0 and texel 1 with
    // weight round(α·256) = a. Every weight a and every texel pair along s at α = a/256; the
    // quantization (δ = ±0.49/256, a = 256 reached from α ≥ 255.5/256) and the t axis on every
    // 17th first texel.
    runtime::Texture across, down;
    across.width = down.height = 2;
    across.height = down.width = 1;
    across.texels.resize(2);
    down.texels.resize(2);
    long mismatches = 0;
    for (int a = 0; a <= 256; ++a) {
        for (double delta : {-0.49, 0.0, 0.49}) {
            const double fraction = (a + delta) / 256.0;
            if (fraction < 0 || fraction >= 1) continue;
            const double coordinate = (0.5 + fraction) / 2; // u = 2s, u − ½ = fraction
            for (int first = 0; first < 256; ++first)
                for (int second = 0; second < 256; ++second) {
                    const bool sampled_pair = first % 17 == 0;
                    if (delta != 0.0 && !sampled_pair) break;
                    const runtime::Rgba8 pair0{std::uint8_t(first), std::uint8_t(second), std::uint8_t(255 - first), std::uint8_t(255 - second)};
                    const runtime::Rgba8 pair1{std::uint8_t(second), std::uint8_t(first), std::uint8_t(255 - second), std::uint8_t(255 - first)};
                    across.texels[0] = down.texels[0] = pair0;
                    across.texels[1] = down.texels[1] = pair1;
                    const runtime::Rgba8 expected{std::uint8_t(documented_linear(first, second, a)), std::uint8_t(documented_linear(second, first, a)),
                                         std::uint8_t(documented_linear(255 - first, 255 - second, a)),
                                         std::uint8_t(documented_linear(255 - second, 255 - first, a))};
                    const bool across_ok = sample(across, linear_clamp, coordinate, 0.3) == expected;
                    const bool down_ok = !sampled_pair || sample(down, linear_repeat, 0.8, coordinate) == expected;
                    if (!across_ok || !down_ok) {
                        if (mismatches++ == 0) ADD_FAILURE() << "first mismatch: a " << a << " texels " << first << ", " << second;
                    }
                }
        }
    }
    EXPECT_EQ(mismatches, 0);
    // a = 256 from the top of the last interval: texel 1 entirely.
    across.texels = {runtime::Rgba8{10, 20, 30, 40}, runtime::Rgba8{200, 100, 50, 0}};
    EXPECT_EQ(sample(across, linear_clamp, (0.5 + 255.6 / 256) / 2, 0), (runtime::Rgba8{200, 100, 50, 0}));
    EXPECT_EQ(sample(across, linear_clamp, (0.5 + 255.4 / 256) / 2, 0), (runtime::Rgba8{199, 100, 50, 0})); // a = 255
}

TEST(SamplerLinear, FourTexelMixRoundsHalfUp) {
    // At the centre of a 2×2 texture a = b = 128: every weight is 16384, the result round(Σ/4).
    runtime::Texture texture;
    texture.width = texture.height = 2;
    texture.texels = {runtime::Rgba8{10, 10, 0, 255}, runtime::Rgba8{20, 20, 0, 255}, runtime::Rgba8{30, 30, 1, 255}, runtime::Rgba8{41, 42, 1, 0}};
    EXPECT_EQ(sample(texture, linear_clamp, 0.5, 0.5), (runtime::Rgba8{25, 26, 1, 191})); // 101/4, 102/4 → 25.5 up, 2/4 → 0.5 up, 765/4
    const auto exact = sample_exact(texture, linear_clamp, 0.5, 0.5);
    EXPECT_DOUBLE_EQ(exact[0], 101.0 / 4 / 255);
    EXPECT_DOUBLE_EQ(exact[3], 765.0 / 4 / 255);
    // s = 3/8, t = 5/8: u − ½ = ¼, v − ½ = ¾: a = 64, b = 192. Red:
    // (192·64·10 + 64·64·20 + 192·192·30 + 64·192·41 + 32768) >> 16 = 28 (27.69 exactly).
    EXPECT_EQ(sample(texture, linear_clamp, 0.375, 0.625)[0], 28);
    EXPECT_DOUBLE_EQ(sample_exact(texture, linear_clamp, 0.375, 0.625)[0],
                     (0.75 * 0.25 * 10 + 0.25 * 0.25 * 20 + 0.75 * 0.75 * 30 + 0.25 * 0.75 * 41) / 255);
}

TEST(SamplerLinear, WrapModesAtTheEdges) {
    const runtime::Texture texture = numbered_texture(4, 4, 9);
    // Red is the column. s = −0.25: u − ½ = −1.5 → columns −2, −1 with α = ½;
    // s = 1.0: 3.5 → columns 3, 4; s = 1.25: 4.5 → columns 4, 5.
    struct Case {
        double s;
        int repeat_first, repeat_second, clamp_first, clamp_second;
    };
    for (const Case& c : {Case{-0.25, 2, 3, 0, 0}, Case{1.0, 3, 0, 3, 3}, Case{1.25, 0, 1, 3, 3}, Case{0.0, 3, 0, 0, 0}}) {
        const int repeat = (128 * c.repeat_first + 128 * c.repeat_second + 128) >> 8;
        const int clamp = (128 * c.clamp_first + 128 * c.clamp_second + 128) >> 8;
        EXPECT_EQ(sample(texture, linear_repeat, c.s, 0.375)[0], repeat) << "s " << c.s;
        EXPECT_EQ(sample(texture, linear_clamp, c.s, 0.375)[0], clamp) << "s " << c.s;
        EXPECT_DOUBLE_EQ(sample_exact(texture, linear_repeat, c.s, 0.375)[0], (c.repeat_first + c.repeat_second) / 2.0 / 255);
        EXPECT_DOUBLE_EQ(sample_exact(texture, linear_clamp, c.s, 0.375)[0], (c.clamp_first + c.clamp_second) / 2.0 / 255);
    }
    // The same along t (green is the row), mixing in s at a texel centre.
    EXPECT_EQ(sample(texture, linear_repeat, 0.375, -0.25)[1], 3); // rows 2 and 3: 2.5 → 3
    EXPECT_EQ(sample(texture, linear_clamp, 0.375, -0.25)[1], 0);
    EXPECT_EQ(sample(texture, linear_repeat, 0.375, 1.0)[1], 2);   // rows 3 and 0: 1.5 → 2
    EXPECT_EQ(sample(texture, linear_clamp, 0.375, 1.25)[1], 3);
    // Mixed wrap modes per axis.
    const SamplerState mixed{SampleFilter::Linear, WrapMode::ClampToEdge, WrapMode::Repeat};
    EXPECT_EQ(sample(texture, mixed, 1.25, 1.0)[0], 3);
    EXPECT_EQ(sample(texture, mixed, 1.25, 1.0)[1], 2);
}

TEST(SamplerExact, TexelCentresGiveTheTexelExactly) {
    const runtime::Texture texture = random_texture(8, 4, 77);
    for (const SamplerState& sampler : {nearest_repeat, nearest_clamp, linear_repeat, linear_clamp})
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 8; ++x) {
                const double s = (x + 0.5) / 8, t = (y + 0.5) / 4;
                const runtime::Rgba8& texel = texture.at(x, y);
                ASSERT_EQ(sample(texture, sampler, s, t), texel);
                ASSERT_EQ(sample(texture, sampler, s + 3, t - 2), sampler.wrap_s == WrapMode::Repeat ? texel : sample(texture, sampler, 1, t - 2));
                const auto exact = sample_exact(texture, sampler, s, t);
                for (std::size_t channel = 0; channel < 4; ++channel) ASSERT_EQ(exact[channel], texel[channel] / 255.0);
            }
}

TEST(SamplerExact, EightBitResultIsWithinHalfAnLsbPlusTheWeightError) {
    // Proven bound: |sample − 255·sample_exact| ≤ ½ + 255·(|a/256 − α| + |b/256 − β|) ≤ ½ + 255/256.
    runtime::SplitMix64 random(31);
    double largest = 0, largest_excess = -1;
    for (int trial = 0; trial < 200000; ++trial) {
        const int width = 1 << (random.next() % 4), height = 1 << (random.next() % 4);
        const runtime::Texture texture = random_texture(width, height, trial);
        const SamplerState sampler = trial % 2 ? linear_repeat : linear_clamp;
        const double s = uniform(random, -1.5, 2.5), t = uniform(random, -1.5, 2.5);
        const runtime::Rgba8 eight_bit = sample(texture, sampler, s, t);
        const auto exact = sample_exact(texture, sampler, s, t);
        const double alpha = s * width - 0.5 - std::floor(s * width - 0.5);
        const double beta = t * height - 0.5 - std::floor(t * height - 0.5);
        const double weight_error = std::abs(std::floor(alpha * 256 + 0.5) / 256 - alpha) + std::abs(std::floor(beta * 256 + 0.5) / 256 - beta);
        for (std::size_t channel = 0; channel < 4; ++channel) {
            const double error = std::abs(eight_bit[channel] - 255 * exact[channel]);
            ASSERT_LE(error, 0.5 + 255 * weight_error + 1e-9) << "trial " << trial;
            ASSERT_LE(error, 0.5 + 255.0 / 256 + 1e-9);
            largest = std::max(largest, error);
            largest_excess = std::max(largest_excess, error - 0.5);
        }
    }
    EXPECT_GT(largest, 0.5); // the weight quantization does show beyond the final rounding
    // Near the bound: texels 0 and 255, α = 129.4999/256 → a = 129: the sum is 128.496 → 128,
    // while the exact value is 128.994.
    runtime::Texture pair;
    pair.width = 2;
    pair.height = 1;
    pair.texels = {runtime::Rgba8{0, 0, 0, 0}, runtime::Rgba8{255, 255, 255, 255}};
    const double s = (0.5 + 129.4999 / 256) / 2;
    EXPECT_EQ(sample(pair, linear_clamp, s, 0)[0], 128);
    EXPECT_NEAR(255 * sample_exact(pair, linear_clamp, s, 0)[0], 255 * 129.4999 / 256, 1e-9);
    EXPECT_GT(255 * sample_exact(pair, linear_clamp, s, 0)[0] - 128, 0.99);
}

TEST(SamplerSpan, LanesEqualSampleAndLanesBeyondCountAreUntouched) {
    const runtime::Texture texture = random_texture(16, 8, 5);
    runtime::SplitMix64 random(8);
    double s[runtime::span_capacity], t[runtime::span_capacity];
    for (int lane = 0; lane < runtime::span_capacity; ++lane) {
        s[lane] = uniform(random, -2, 3);
        t[lane] = uniform(random, -2, 3);
    }
    for (const SamplerState& sampler : {nearest_repeat, nearest_clamp, linear_repeat, linear_clamp})
        for (int count : {runtime::span_capacity, 13, 0}) {
            runtime::Lanes lanes;
            for (auto& channel : lanes.channel) std::fill(std::begin(channel), std::end(channel), std::uint16_t(999));
            sample_span(texture, sampler, s, t, count, lanes);
            for (int lane = 0; lane < runtime::span_capacity; ++lane) {
                const runtime::Rgba8 expected = sample(texture, sampler, s[lane], t[lane]);
                for (std::size_t channel = 0; channel < 4; ++channel)
                    ASSERT_EQ(lanes.channel[channel][lane], lane < count ? expected[channel] : 999) << lane;
            }
        }
}

TEST(SamplerErrors, TextureWithoutMatchingTexelsIsAnInputError) {
    runtime::Texture texture;
    texture.width = 2;
    texture.height = 2;
    texture.texels.resize(3);
    try {
        sample(texture, nearest_repeat, 0, 0);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message, "sampler: the texture's size does not match its texels");
    }
    runtime::Lanes lanes;
    const double zero = 0;
    EXPECT_THROW(sample_span(runtime::Texture{}, linear_clamp, &zero, &zero, 1, lanes), InputError);
    EXPECT_THROW(sample_exact(runtime::Texture{}, linear_clamp, 0, 0), InputError);
}

// --- mipmapping ----------------------------------------------------------------------------

// A 4×4 chain given level by level: level 0 red 10·x + 40·y, level 1 red 200, 210 / 220, 230,
// level 2 red 100 (blue is the level, alpha 255).
std::vector<runtime::Texture> three_levels() {
    std::vector<runtime::Texture> levels(3);
    for (int level = 0; level < 3; ++level) {
        runtime::Texture& texture = levels[std::size_t(level)];
        texture.width = texture.height = 4 >> level;
        for (int y = 0; y < texture.height; ++y)
            for (int x = 0; x < texture.width; ++x) {
                const int red = level == 0 ? 10 * x + 40 * y : level == 1 ? 200 + 10 * (x + 2 * y) : 100;
                texture.texels.push_back(runtime::Rgba8{std::uint8_t(red), 0, std::uint8_t(level), 255});
            }
    }
    return levels;
}

SamplerState clamped(SampleFilter mag, SampleFilter min) {
    return SamplerState{mag, WrapMode::ClampToEdge, WrapMode::ClampToEdge, min};
}

TEST(SamplerMipmap, LevelOfDetailAtKnownTexelToPixelRatios) {
    // A 64×64 base: s changes by k/64 per pixel for k texels a pixel.
    EXPECT_EQ(level_of_detail(64, 64, 1.0 / 64, 0, 0, 1.0 / 64), 0.0);  // 1:1
    EXPECT_EQ(level_of_detail(64, 64, 2.0 / 64, 0, 0, 2.0 / 64), 1.0);  // 2:1
    EXPECT_EQ(level_of_detail(64, 64, 4.0 / 64, 0, 0, 4.0 / 64), 2.0);  // 4:1
    EXPECT_EQ(level_of_detail(64, 64, 0.5 / 64, 0, 0, 0.5 / 64), -1.0); // 1:2, magnified
    // ρ is the longer of the two screen axes' footprints, each the length of (∂u, ∂v).
    EXPECT_EQ(level_of_detail(64, 64, 4.0 / 64, 0, 0, 1.0 / 64), 2.0);
    EXPECT_EQ(level_of_detail(64, 64, 0, 1.0 / 64, 8.0 / 64, 0), 3.0);
    EXPECT_EQ(level_of_detail(64, 64, 1.0 / 64, -1.0 / 64, 1.0 / 64, 1.0 / 64), 0.5); // ρ² = 2: 45° rotated
    EXPECT_EQ(level_of_detail(64, 32, 1.0 / 32, 0, 0, 1.0 / 32), 1.0); // u: 2 a pixel, v: 1 a pixel
    EXPECT_DOUBLE_EQ(level_of_detail(64, 64, 3.0 / 64, 0, 0, 3.0 / 64), std::log2(3.0));
    EXPECT_EQ(level_of_detail(64, 64, 0, 0, 0, 0), -INFINITY);
    EXPECT_TRUE(std::isnan(level_of_detail(64, 64, NAN, 0, 0, 0)));
}

TEST(SamplerMipmap, LevelSelectionFollowsTheSpec) {
    const SamplerState trilinear = clamped(SampleFilter::Linear, SampleFilter::LinearMipmapLinear);
    using L = LevelSelection;
    EXPECT_EQ(select_levels(trilinear, 4, -1), (L{true, SampleFilter::Linear, 0, 0, 0}));
    EXPECT_EQ(select_levels(trilinear, 4, 0), (L{true, SampleFilter::Linear, 0, 0, 0})); // λ ≤ c = 0
    EXPECT_EQ(select_levels(trilinear, 4, NAN), (L{true, SampleFilter::Linear, 0, 0, 0}));
    EXPECT_EQ(select_levels(trilinear, 4, 0.25), (L{false, SampleFilter::Linear, 0, 1, 0.25}));
    EXPECT_EQ(select_levels(trilinear, 4, 1), (L{false, SampleFilter::Linear, 1, 2, 0}));
    EXPECT_EQ(select_levels(trilinear, 4, 2.75), (L{false, SampleFilter::Linear, 2, 3, 0.75}));
    EXPECT_EQ(select_levels(trilinear, 4, 3), (L{false, SampleFilter::Linear, 3, 3, 0}));    // λ ≥ q
    EXPECT_EQ(select_levels(trilinear, 4, 40), (L{false, SampleFilter::Linear, 3, 3, 0}));
    EXPECT_EQ(select_levels(trilinear, 4, INFINITY), (L{false, SampleFilter::Linear, 3, 3, 0}));
    EXPECT_EQ(select_levels(trilinear, 1, 5), (L{false, SampleFilter::Linear, 0, 0, 0}));    // one level
    // *_MIPMAP_NEAREST: d = ⌈λ + ½⌉ − 1, so λ = k + ½ still picks level k.
    const SamplerState nearest = clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapNearest);
    const std::pair<double, int> levels[] = {{0.25, 0}, {0.5, 0}, {0.5000001, 1}, {1, 1}, {1.5, 1}, {1.5000001, 2},
                                             {2.5, 2}, {3.4, 3}, {3.5, 3}, {3.6, 3}, {1e9, 3}};
    for (const auto& [lambda, level] : levels)
        EXPECT_EQ(select_levels(nearest, 4, lambda), (L{false, SampleFilter::Nearest, level, level, 0})) << lambda;
    // Within a level: NEAREST or LINEAR by the first word of the name; NEAREST and LINEAR
    // minify on level 0.
    EXPECT_EQ(select_levels(clamped(SampleFilter::Nearest, SampleFilter::LinearMipmapNearest), 4, 1.2),
              (L{false, SampleFilter::Linear, 1, 1, 0}));
    EXPECT_EQ(select_levels(clamped(SampleFilter::Linear, SampleFilter::NearestMipmapLinear), 4, 1.75),
              (L{false, SampleFilter::Nearest, 1, 2, 0.75}));
    EXPECT_EQ(select_levels(clamped(SampleFilter::Linear, SampleFilter::Nearest), 4, 3), (L{false, SampleFilter::Nearest, 0, 0, 0}));
    EXPECT_EQ(select_levels(clamped(SampleFilter::Nearest, SampleFilter::Linear), 4, 3), (L{false, SampleFilter::Linear, 0, 0, 0}));
}

TEST(SamplerMipmap, MagnificationSwitchesOverAtCHalfOnlyForLinearOverNearestMipmaps) {
    for (SampleFilter min : every_filter) {
        const bool half = min == SampleFilter::NearestMipmapNearest || min == SampleFilter::NearestMipmapLinear;
        EXPECT_EQ(switch_over_point(clamped(SampleFilter::Linear, min)), half ? 0.5 : 0.0) << name_of(min);
        EXPECT_EQ(switch_over_point(clamped(SampleFilter::Nearest, min)), 0.0) << name_of(min);
    }
    using L = LevelSelection;
    const SamplerState half = clamped(SampleFilter::Linear, SampleFilter::NearestMipmapNearest);
    EXPECT_EQ(select_levels(half, 3, 0.5), (L{true, SampleFilter::Linear, 0, 0, 0}));
    EXPECT_EQ(select_levels(half, 3, 0.51), (L{false, SampleFilter::Nearest, 1, 1, 0}));
    const SamplerState zero = clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapNearest);
    EXPECT_EQ(select_levels(zero, 3, 0.5), (L{false, SampleFilter::Nearest, 0, 0, 0}));
    EXPECT_EQ(select_levels(zero, 3, 0.0), (L{true, SampleFilter::Nearest, 0, 0, 0}));
    // Where it shows: LINEAR magnification between the texel centres of level 0 against
    // NEAREST_MIPMAP_LINEAR's minification at λ = 0.4, which c = ½ keeps magnified.
    const std::vector<runtime::Texture> levels = three_levels();
    const SamplerState nml = clamped(SampleFilter::Linear, SampleFilter::NearestMipmapLinear);
    EXPECT_EQ(sample(levels, nml, 0.25, 0.125, 0.4)[0], 5);  // LINEAR on level 0: red 0 and 10 half and half
    EXPECT_EQ(sample(levels, clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapLinear), 0.25, 0.125, 0.4)[0],
              ((154 * 10 + 102 * 200 + 128) >> 8)); // NEAREST on levels 0 and 1, c = round(0.4·256) = 102
}

TEST(SamplerMipmap, EachFilterOnAFourByFourChainByHand) {
    // (s, t) = (3/8, 5/8) at λ = 1.25: on level 0 u = 1.5, v = 2.5, the centre of texel
    // (1, 2), red 90, for both NEAREST and LINEAR. On level 1 (2×2) u = 0.75, v = 1.25:
    // NEAREST reads (0, 1), 220; LINEAR mixes 200, 210, 220, 230 with a = 64, b = 192:
    // (12288·200 + 4096·210 + 36864·220 + 12288·230 + 32768) >> 16 = 218 (217.5 exactly).
    // Level 2 is 100. *_MIPMAP_NEAREST read level ⌈1.25 − ½⌉ = 1; *_MIPMAP_LINEAR levels 1
    // and 2 with frac(λ) = ¼, c = 64: (192·220 + 64·100 + 128) >> 8 = 190 and
    // (192·218 + 64·100 + 128) >> 8 = 189.
    const std::vector<runtime::Texture> levels = three_levels();
    struct Case {
        SampleFilter min;
        int eight_bit;
        double exact; // ×255
        int level;
    };
    const Case cases[] = {{SampleFilter::Nearest, 90, 90, 0},
                          {SampleFilter::Linear, 90, 90, 0},
                          {SampleFilter::NearestMipmapNearest, 220, 220, 1},
                          {SampleFilter::LinearMipmapNearest, 218, 217.5, 1},
                          {SampleFilter::NearestMipmapLinear, 190, 0.75 * 220 + 0.25 * 100, 1},
                          {SampleFilter::LinearMipmapLinear, 189, 0.75 * 217.5 + 0.25 * 100, 1}};
    for (const Case& c : cases) {
        const SamplerState sampler = clamped(SampleFilter::Nearest, c.min);
        const runtime::Rgba8 texel = sample(levels, sampler, 0.375, 0.625, 1.25);
        EXPECT_EQ(texel[0], c.eight_bit) << name_of(c.min);
        EXPECT_EQ(texel[2], c.level) << name_of(c.min); // blue: the level read (1 and 2 blend to round(1.25))
        EXPECT_DOUBLE_EQ(255 * sample_exact(levels, sampler, 0.375, 0.625, 1.25)[0], c.exact) << name_of(c.min);
        // Magnified (λ ≤ 0) every one reads level 0 with the magnification filter.
        EXPECT_EQ(sample(levels, sampler, 0.375, 0.625, -1)[0], 90) << name_of(c.min);
    }
    // λ past the last level: level 2 for every mipmap filter, level 0 for the others.
    for (const Case& c : cases)
        EXPECT_EQ(sample(levels, clamped(SampleFilter::Nearest, c.min), 0.375, 0.625, 9)[0],
                  uses_mipmaps(c.min) ? 100 : 90) << name_of(c.min);
}

TEST(SamplerMipmap, TheLevelBlendIsTheDocumentedIntegerRuleForEveryWeight) {
    // Level 0 (2×1) holds `first`, level 1 (1×1) `second`: NEAREST_MIPMAP_LINEAR at
    // λ = (c + δ)/256 blends them with c = round(frac(λ)·256): ((256 − c)·first + c·second + 128) >> 8.
    std::vector<runtime::Texture> levels(2);
    levels[0].width = 2;
    levels[0].height = 1;
    levels[0].texels.resize(2);
    levels[1].width = levels[1].height = 1;
    levels[1].texels.resize(1);
    const SamplerState sampler = clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapLinear);
    long mismatches = 0;
    for (int c = 1; c <= 256; ++c)
        for (double delta : {-0.49, 0.0, 0.49}) {
            const double lambda = (c + delta) / 256;
            if (lambda >= 1) continue;
            for (int first = 0; first < 256; first += 3)
                for (int second = 0; second < 256; second += 5) {
                    const std::uint8_t a = std::uint8_t(first), b = std::uint8_t(second);
                    levels[0].texels = {runtime::Rgba8{a, b, std::uint8_t(255 - a), 0}, runtime::Rgba8{a, b, std::uint8_t(255 - a), 0}};
                    levels[1].texels = {runtime::Rgba8{b, a, std::uint8_t(255 - b), 255}};
                    const runtime::Rgba8 texel = sample(levels, sampler, 0.25, 0.5, lambda);
                    const auto blend = [c](int x, int y) { return ((256 - c) * x + c * y + 128) >> 8; };
                    const runtime::Rgba8 expected{std::uint8_t(blend(first, second)), std::uint8_t(blend(second, first)),
                                                  std::uint8_t(blend(255 - first, 255 - second)), std::uint8_t(blend(0, 255))};
                    if (texel != expected && mismatches++ == 0)
                        ADD_FAILURE() << "first mismatch: c " << c << " texels " << first << ", " << second;
                }
        }
    EXPECT_EQ(mismatches, 0);
    // Halves go up: 10 and 11 at c = 128 give 10.5 → 11.
    levels[0].texels = {runtime::Rgba8{10, 0, 0, 0}, runtime::Rgba8{10, 0, 0, 0}};
    levels[1].texels = {runtime::Rgba8{11, 0, 0, 0}};
    EXPECT_EQ(sample(levels, sampler, 0.25, 0.5, 0.5)[0], 11);
}

TEST(SamplerMipmap, EightBitResultIsWithinTheDocumentedBound) {
    // |sample − 255·sample_exact| ≤ [blended]·½ + (1 − c/256)·e1 + (c/256)·e2 + 255·|c/256 − f|,
    // e the level filter's bound (0 for NEAREST, ½ + 255·(|Δa| + |Δb|) for LINEAR), and at
    // most sampling_error_bound: ½ + 255/256 for LINEAR, ½ + e + 255/512 for *_MIPMAP_LINEAR.
    EXPECT_EQ(sampling_error_bound(nearest_repeat), 0.0);
    EXPECT_EQ(sampling_error_bound(linear_repeat), 0.5 + 255.0 / 256);
    EXPECT_EQ(sampling_error_bound(clamped(SampleFilter::Nearest, SampleFilter::LinearMipmapNearest)), 0.5 + 255.0 / 256);
    EXPECT_EQ(sampling_error_bound(clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapLinear)), 0.5 + 255.0 / 512);
    EXPECT_EQ(sampling_error_bound(clamped(SampleFilter::Linear, SampleFilter::NearestMipmapNearest)), 0.5 + 255.0 / 256);
    EXPECT_EQ(sampling_error_bound(clamped(SampleFilter::Nearest, SampleFilter::LinearMipmapLinear)), 1 + 765.0 / 512);
    runtime::SplitMix64 random(47);
    double largest = 0;
    for (int trial = 0; trial < 200000; ++trial) {
        const int width = 1 + int(random.next() % 16), height = 1 + int(random.next() % 16);
        const std::vector<runtime::Texture> levels = generate_mipmaps(random_texture(width, height, trial));
        const SamplerState sampler{random.next() % 2 ? SampleFilter::Linear : SampleFilter::Nearest,
                                   random.next() % 2 ? WrapMode::Repeat : WrapMode::ClampToEdge,
                                   random.next() % 2 ? WrapMode::Repeat : WrapMode::ClampToEdge,
                                   every_filter[random.next() % 6]};
        const double s = uniform(random, -1.5, 2.5), t = uniform(random, -1.5, 2.5), lambda = uniform(random, -1, 6);
        const LevelSelection selection = select_levels(sampler, int(levels.size()), lambda);
        const auto level_bound = [&](int level) {
            if (selection.filter == SampleFilter::Nearest) return 0.0;
            const runtime::Texture& texture = levels[std::size_t(level)];
            const double alpha = s * texture.width - 0.5 - std::floor(s * texture.width - 0.5);
            const double beta = t * texture.height - 0.5 - std::floor(t * texture.height - 0.5);
            return 0.5 + 255 * (std::abs(std::floor(alpha * 256 + 0.5) / 256 - alpha) +
                                std::abs(std::floor(beta * 256 + 0.5) / 256 - beta));
        };
        const double f = selection.second_weight, c = std::floor(f * 256 + 0.5) / 256;
        const double bound = (c > 0 && c < 1 ? 0.5 : 0.0) + (1 - c) * level_bound(selection.level) +
                             c * level_bound(selection.second_level) + 255 * std::abs(c - f);
        const runtime::Rgba8 eight_bit = sample(levels, sampler, s, t, lambda);
        const auto exact = sample_exact(levels, sampler, s, t, lambda);
        for (std::size_t channel = 0; channel < 4; ++channel) {
            const double error = std::abs(eight_bit[channel] - 255 * exact[channel]);
            ASSERT_LE(error, bound + 1e-9) << "trial " << trial;
            ASSERT_LE(error, sampling_error_bound(sampler) + 1e-9) << "trial " << trial;
            largest = std::max(largest, error);
        }
    }
    EXPECT_GT(largest, 1.0); // the level blend's rounding shows beyond one level's
}

TEST(SamplerMipmap, SpanLanesEqualSampleWithTheirOwnLevelOfDetail) {
    const std::vector<runtime::Texture> levels = generate_mipmaps(random_texture(16, 8, 3));
    runtime::SplitMix64 random(12);
    double s[runtime::span_capacity], t[runtime::span_capacity], lambda[runtime::span_capacity];
    for (int lane = 0; lane < runtime::span_capacity; ++lane) {
        s[lane] = uniform(random, -2, 3);
        t[lane] = uniform(random, -2, 3);
        lambda[lane] = uniform(random, -1, 5);
    }
    for (SampleFilter min : every_filter)
        for (SampleFilter mag : {SampleFilter::Nearest, SampleFilter::Linear}) {
            const SamplerState sampler{mag, WrapMode::Repeat, WrapMode::ClampToEdge, min};
            runtime::Lanes lanes;
            sample_span(levels, sampler, s, t, lambda, 100, lanes);
            for (int lane = 0; lane < 100; ++lane) {
                const runtime::Rgba8 expected = sample(levels, sampler, s[lane], t[lane], lambda[lane]);
                for (std::size_t channel = 0; channel < 4; ++channel)
                    ASSERT_EQ(lanes.channel[channel][lane], expected[channel]) << name_of(min) << " lane " << lane;
            }
            if (needs_level_of_detail(sampler)) EXPECT_THROW(sample_span(levels, sampler, s, t, nullptr, 1, lanes), std::invalid_argument);
            else EXPECT_NO_THROW(sample_span(levels, sampler, s, t, nullptr, 1, lanes));
        }
    EXPECT_FALSE(needs_level_of_detail(linear_clamp));
    EXPECT_TRUE(needs_level_of_detail(clamped(SampleFilter::Linear, SampleFilter::Nearest)));
    EXPECT_TRUE(needs_level_of_detail(clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapNearest)));
}

TEST(SamplerMipmap, ALevelOfTheWrongSizeIsAnInputError) {
    std::vector<runtime::Texture> levels = three_levels();
    levels[1].width = 1;
    levels[1].height = 4;
    const SamplerState sampler = clamped(SampleFilter::Nearest, SampleFilter::NearestMipmapNearest);
    try {
        sample(levels, sampler, 0, 0, 1);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message, "sampler: mipmap level 1 is 1x4, not 2x2");
    }
    try {
        sample(three_levels(), clamped(SampleFilter::LinearMipmapLinear, SampleFilter::Linear), 0, 0, 1);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message,
                  "sampler: the magnification filter must be nearest or linear, not linear_mipmap_linear");
    }
    EXPECT_THROW(sample(std::span<const runtime::Texture>(), sampler, 0, 0, 1), InputError);
}

} // namespace
} // namespace passplan::raster

