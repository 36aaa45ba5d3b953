#include "runtime/blend.hpp"

#include "runtime/fragment_ops.hpp"
#include "runtime/pixel_convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

namespace passplan::runtime {
namespace {

constexpr BlendFactor all_factors[] = {
    BlendFactor::Zero, BlendFactor::One, BlendFactor::SrcColor, BlendFactor::OneMinusSrcColor,
    BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendFactor::DstAlpha, BlendFactor::OneMinusDstAlpha,
    BlendFactor::DstColor, BlendFactor::OneMinusDstColor, BlendFactor::SrcAlphaSaturate,
    BlendFactor::ConstantColor, BlendFactor::OneMinusConstantColor, BlendFactor::ConstantAlpha,
    BlendFactor::OneMinusConstantAlpha};
constexpr BlendEquation all_equations[] = {BlendEquation::Add, BlendEquation::Subtract,
                                           BlendEquation::ReverseSubtract, BlendEquation::Min, BlendEquation::Max};

TEST(Blend, EveryFactorForEightBitValues) {
    const std::array<std::uint32_t, 4> s{200, 100, 50, 128};
    const std::array<std::uint32_t, 4> d{60, 70, 80, 90};
    const Rgba8 k{10, 20, 30, 40};
    const std::pair<BlendFactor, std::array<std::uint32_t, 2>> expected[] = {
        // {factor, {red channel, alpha channel}}
        {BlendFactor::Zero, {0, 0}},
        {BlendFactor::One, {255, 255}},
        {BlendFactor::SrcColor, {200, 128}},
        {BlendFactor::OneMinusSrcColor, {55, 127}},
        {BlendFactor::SrcAlpha, {128, 128}},
        {BlendFactor::OneMinusSrcAlpha, {127, 127}},
        {BlendFactor::DstAlpha, {90, 90}},
        {BlendFactor::OneMinusDstAlpha, {165, 165}},
        {BlendFactor::DstColor, {60, 90}},
        {BlendFactor::OneMinusDstColor, {195, 165}},
        {BlendFactor::SrcAlphaSaturate, {128, 255}}, // min(128, 255 − 90); alpha 1
        {BlendFactor::ConstantColor, {10, 40}},
        {BlendFactor::OneMinusConstantColor, {245, 215}},
        {BlendFactor::ConstantAlpha, {40, 40}},
        {BlendFactor::OneMinusConstantAlpha, {215, 215}},
    };
    for (const auto& [factor, values] : expected) {
        EXPECT_EQ(blend_factor_8(factor, 0, s, d, k), values[0]) << name_of(factor);
        EXPECT_EQ(blend_factor_8(factor, 3, s, d, k), values[1]) << name_of(factor);
    }
    const std::array<std::uint32_t, 4> bright_destination{0, 0, 0, 250};
    EXPECT_EQ(blend_factor_8(BlendFactor::SrcAlphaSaturate, 1, s, bright_destination, k), 5u);
}

TEST(Blend, EightBitLanesEqualExactRationalsForEveryFactorAndEquation) {
    std::mt19937 random(12345);
    auto span = std::make_unique<SpanState>();
    span->count = span_capacity;
    span->x = 3;
    span->window_y = 6;
    load_dither_thresholds(*span, nullptr);
    auto reference = std::make_unique<SpanState>();
    int checked = 0;
    for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate})
        for (bool dither : {false, true})
            for (BlendFactor source : all_factors)
                for (BlendFactor destination : all_factors)
                    for (BlendEquation equation : all_equations) {
                        plan::BlendState state;
                        state.enabled = true;
                        state.source_rgb = source;
                        state.destination_rgb = destination;
                        state.equation_rgb = equation;
                        // Alpha gets an independent random choice.
                        state.source_alpha = all_factors[random() % 15];
                        state.destination_alpha = all_factors[random() % 15];
                        state.equation_alpha = all_equations[random() % 5];
                        state.constant = {std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random()),
                                          std::uint8_t(random())};
                        for (int channel = 0; channel < 4; ++channel)
                            for (int i = 0; i < span_capacity; ++i) {
                                span->previous.channel[channel][i] = std::uint16_t(random() & 255);
                                span->destination.channel[channel][i] = std::uint16_t(random() & 255);
                            }
                        std::memcpy(reference.get(), span.get(), sizeof(SpanState));
                        const BlendContext context = make_blend_context(state, true, dither, model, PixelFormat::Rgba8888);
                        BlendContext rational = context;
                        rational.integer_shortcuts = false;
                        blend_stage(context)(*span, &context);
                        rational_blend_stage()(*reference, &rational);
                        for (int channel = 0; channel < 4; ++channel)
                            for (int i = 0; i < span_capacity; ++i)
                                ASSERT_EQ(span->output.channel[channel][i], reference->output.channel[channel][i])
                                    << name_of(source) << " " << name_of(destination) << " " << name_of(equation)
                                    << " channel " << channel << " dither " << dither;
                        ++checked;
                    }
    EXPECT_EQ(checked, 2 * 2 * 15 * 15 * 5);
}

// ONE + ONE and DST_COLOR·s + ZERO (and ZERO + SRC_COLOR·d) in integers into formats that
// are not 8 bits, against the exact rationals: every source code with every destination code
// (a sample of them at 16 bits), every model that quantises exactly, with and without
// dithering at every threshold.
TEST(Blend, IntegerShortcutsEqualExactRationals) {
    auto span = std::make_unique<SpanState>();
    auto reference = std::make_unique<SpanState>();
    int checked = 0;
    for (PixelFormat format : {PixelFormat::Rgb565, PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::Rgba16})
        for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate})
            for (bool dither : {false, true})
                for (int shape = 0; shape < 3; ++shape) {
                    plan::BlendState state;
                    state.enabled = true;
                    const BlendFactor sources[] = {BlendFactor::One, BlendFactor::DstColor, BlendFactor::Zero};
                    const BlendFactor destinations[] = {BlendFactor::One, BlendFactor::Zero, BlendFactor::SrcColor};
                    state.source_rgb = state.source_alpha = sources[shape];
                    state.destination_rgb = state.destination_alpha = destinations[shape];
                    const BlendContext context = make_blend_context(state, true, dither, model, format);
                    BlendContext rational = context;
                    rational.integer_shortcuts = false;
                    const auto& bits = info(format).bits;
                    const std::uint32_t max_code = code_max(bits[0]);
                    const std::uint32_t step = max_code > 255 ? 257 : 1;
                    for (std::uint32_t source = 0; source < 256; ++source)
                        for (std::uint32_t first = 0; first <= max_code; first += step * span_capacity) {
                            span->count = span_capacity;
                            span->x = int(source % 4);
                            span->window_y = int(source / 4 % 4);
                            load_dither_thresholds(*span, nullptr);
                            for (int channel = 0; channel < 4; ++channel)
                                for (int i = 0; i < span_capacity; ++i) {
                                    span->previous.channel[channel][i] = std::uint16_t(source);
                                    span->destination.channel[channel][i] = std::uint16_t(
                                        std::min(first + std::uint32_t(i) * step, code_max(std::max(bits[std::size_t(channel)], 1))));
                                }
                            std::memcpy(reference.get(), span.get(), sizeof(SpanState));
                            blend_stage(context)(*span, &context);
                            rational_blend_stage()(*reference, &rational);
                            for (int channel = 0; channel < 4; ++channel)
                                for (int i = 0; i < span_capacity; ++i)
                                    ASSERT_EQ(span->output.channel[channel][i], reference->output.channel[channel][i])
                                        << info(format).name << " " << name_of(model) << " shape " << shape << " dither "
                                        << dither << " s " << source << " d "
                                        << span->destination.channel[channel][i];
                            ++checked;
                        }
                }
    EXPECT_GT(checked, 10000);
}

// The ADD and OVER fast paths over every pair / triple.
TEST(Blend, FastPathsOverEveryInput) {
    auto span = std::make_unique<SpanState>();
    span->count = 256; // one lane per alpha code
    plan::BlendState over;
    over.enabled = true;
    over.source_rgb = over.source_alpha = BlendFactor::SrcAlpha;
    over.destination_rgb = over.destination_alpha = BlendFactor::OneMinusSrcAlpha;
    const BlendContext over_context = make_blend_context(over, true, false, RoundingModel::Exact, PixelFormat::Rgba8888);
    plan::BlendState add = over;
    add.source_rgb = add.source_alpha = add.destination_rgb = add.destination_alpha = BlendFactor::One;
    const BlendContext add_context = make_blend_context(add, true, false, RoundingModel::Exact, PixelFormat::Rgba8888);
    for (int s = 0; s < 256; ++s)
        for (int d = 0; d < 256; ++d)
            {
                for (int i = 0; i < 256; ++i) {
                    for (int channel = 0; channel < 3; ++channel) {
                        span->previous.channel[channel][i] = std::uint16_t(s);
                        span->destination.channel[channel][i] = std::uint16_t(d);
                    }
                    span->previous.channel[3][i] = std::uint16_t(i);
                    span->destination.channel[3][i] = std::uint16_t(d);
                }
                blend_stage(over_context)(*span, &over_context);
                for (int i = 0; i < 256; ++i) {
                    const double alpha = i;
                    ASSERT_EQ(span->output.channel[0][i], std::floor((s * alpha + d * (255 - alpha)) / 255 + 0.5));
                }
                blend_stage(add_context)(*span, &add_context);
                ASSERT_EQ(span->output.channel[1][0], std::min(255, s + d));
            }
}

std::unique_ptr<SpanState> one_pixel(std::array<std::uint16_t, 4> source, std::array<std::uint16_t, 4> destination) {
    auto span = std::make_unique<SpanState>();
    span->count = 1;
    for (int channel = 0; channel < 4; ++channel) {
        span->previous.channel[channel][0] = source[std::size_t(channel)];
        span->destination.channel[channel][0] = destination[std::size_t(channel)];
    }
    return span;
}

plan::BlendState blend_of(BlendFactor source, BlendFactor destination, BlendEquation equation = BlendEquation::Add) {
    plan::BlendState state;
    state.enabled = true;
    state.source_rgb = state.source_alpha = source;
    state.destination_rgb = state.destination_alpha = destination;
    state.equation_rgb = state.equation_alpha = equation;
    return state;
}

std::array<int, 4> blend_one(const plan::BlendState& state, std::array<std::uint16_t, 4> source,
                             std::array<std::uint16_t, 4> destination, PixelFormat format = PixelFormat::Rgba8888,
                             RoundingModel model = RoundingModel::Exact, bool dither = false, int threshold = 0) {
    auto span = one_pixel(source, destination);
    span->dither_threshold[0] = std::uint16_t(threshold);
    const BlendContext context = make_blend_context(state, true, dither, model, format);
    blend_stage(context)(*span, &context);
    return {span->output.channel[0][0], span->output.channel[1][0], span->output.channel[2][0], span->output.channel[3][0]};
}

TEST(Blend, HandComputedEquations) {
    using F = BlendFactor;
    using E = BlendEquation;
    const std::array<std::uint16_t, 4> s{200, 100, 50, 128};
    const std::array<std::uint16_t, 4> d{60, 70, 80, 90};
    // s·As + d·(1 − As): (200·128 + 60·127)/255 = 130.27 → 130, …
    EXPECT_EQ(blend_one(blend_of(F::SrcAlpha, F::OneMinusSrcAlpha), s, d), (std::array<int, 4>{130, 85, 65, 109}));
    EXPECT_EQ(blend_one(blend_of(F::One, F::One), s, d), (std::array<int, 4>{255, 170, 130, 218}));
    EXPECT_EQ(blend_one(blend_of(F::One, F::One, E::Subtract), s, d), (std::array<int, 4>{140, 30, 0, 38}));
    EXPECT_EQ(blend_one(blend_of(F::One, F::One, E::ReverseSubtract), s, d), (std::array<int, 4>{0, 0, 30, 0}));
    EXPECT_EQ(blend_one(blend_of(F::Zero, F::Zero, E::Min), s, d), (std::array<int, 4>{60, 70, 50, 90}));
    EXPECT_EQ(blend_one(blend_of(F::Zero, F::Zero, E::Max), s, d), (std::array<int, 4>{200, 100, 80, 128}));
    // DST_COLOR·s (modulate by the framebuffer): 200·60/255 = 47.06.
    EXPECT_EQ(blend_one(blend_of(F::DstColor, F::Zero), s, d), (std::array<int, 4>{47, 27, 16, 45}));
    // SRC_ALPHA_SATURATE with As = 200, Ad = 100: f = min(200, 155) = 155 for RGB, 1 for alpha.
    EXPECT_EQ(blend_one(blend_of(F::SrcAlphaSaturate, F::Zero), {200, 100, 50, 200}, {0, 0, 0, 100}),
              (std::array<int, 4>{122, 61, 30, 200}));
    plan::BlendState constant = blend_of(F::ConstantColor, F::OneMinusConstantAlpha);
    constant.constant = {255, 0, 128, 51};
    // red: 200 + 60·204/255 = 248; green: 0 + 70·0.8 = 56; blue: 50·128/255 + 80·0.8 = 89.1.
    EXPECT_EQ(blend_one(constant, s, d), (std::array<int, 4>{248, 56, 89, 98}));
    // Separate RGB and alpha.
    plan::BlendState separate = blend_of(F::One, F::Zero);
    separate.source_alpha = F::Zero;
    separate.destination_alpha = F::One;
    EXPECT_EQ(blend_one(separate, s, d), (std::array<int, 4>{200, 100, 50, 90}));
}

TEST(Blend, NarrowFormatsBlendOnTheStoredFraction) {
    const plan::BlendState over = blend_of(BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha);
    const std::array<std::uint16_t, 4> s{200, 100, 50, 128};
    const std::array<std::uint16_t, 4> d{10, 20, 5, 0};
    // red 17.18 → 17, green (6 bits) 22.36 → 22, blue 5.54 → 6; alpha is not stored.
    EXPECT_EQ(blend_one(over, s, d, PixelFormat::Rgb565), (std::array<int, 4>{17, 22, 6, 0}));
    EXPECT_EQ(blend_one(over, s, d, PixelFormat::Rgb565, RoundingModel::Truncate), (std::array<int, 4>{17, 22, 5, 0}));
    // Dithered: red frac 0.185 > (t + ½)/16 for t ≤ 2 only.
    EXPECT_EQ(blend_one(over, s, d, PixelFormat::Rgb565, RoundingModel::Exact, true, 2)[0], 18);
    EXPECT_EQ(blend_one(over, s, d, PixelFormat::Rgb565, RoundingModel::Exact, true, 3)[0], 17);
    // llvmpipe: destination 10/31 read as 82, mul_norm(200,128) + mul_norm(82,127) = 100 + 41, stored 141 >> 3.
    EXPECT_EQ(blend_one(over, s, d, PixelFormat::Rgb565, RoundingModel::Llvmpipe)[0], 17);
    // Destination alpha of a format without alpha is 1: ONE_MINUS_DST_ALPHA is 0.
    EXPECT_EQ(blend_one(blend_of(BlendFactor::OneMinusDstAlpha, BlendFactor::DstAlpha), s, d, PixelFormat::Rgb565),
              (std::array<int, 4>{10, 20, 5, 0}));
    // rgba4444, ONE + ONE: 200/255·15 + 3 = 14.76 → 15 (clamped).
    EXPECT_EQ(blend_one(blend_of(BlendFactor::One, BlendFactor::One), s, {3, 1, 0, 15}, PixelFormat::Rgba4444),
              (std::array<int, 4>{15, 7, 3, 15}));
}

TEST(Blend, FloatFramebufferDoesNotRound) {
    const plan::BlendState over = blend_of(BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha);
    auto span = one_pixel({200, 0, 0, 128}, {0, 0, 0, 0});
    span->destination_float[0][0] = 0.25f;
    const BlendContext context = make_blend_context(over, true, false, RoundingModel::Exact, PixelFormat::Float32);
    blend_stage(context)(*span, &context);
    EXPECT_FLOAT_EQ(span->output_float[0][0], float(200.0 / 255 * 128 / 255 + 0.25 * 127 / 255));
}

TEST(Blend, WithoutBlendingTheFragmentIsConverted) {
    auto span = one_pixel({200, 100, 50, 128}, {0, 0, 0, 0});
    const BlendContext context =
        make_blend_context(plan::BlendState{}, false, false, RoundingModel::Exact, PixelFormat::Rgba5551);
    blend_stage(context)(*span, &context);
    // 200·31/255 = 24.3 → 24; 100·31/255 = 12.2; 50·31/255 = 6.08; alpha 128/255 → 1 bit: 0.502 → 1.
    EXPECT_EQ(span->output.channel[0][0], 24);
    EXPECT_EQ(span->output.channel[1][0], 12);
    EXPECT_EQ(span->output.channel[2][0], 6);
    EXPECT_EQ(span->output.channel[3][0], 1);
}

} // namespace
} // namespace passplan::runtime
