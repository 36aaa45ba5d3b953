#include "compiler/fog_passes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace passplan::compiler {
namespace {

plan::BlendState blend_of(BlendFactor source, BlendFactor destination, BlendEquation equation = BlendEquation::Add) {
    plan::BlendState blend;
    blend.enabled = true;
    blend.source_rgb = blend.source_alpha = source;
    blend.destination_rgb = blend.destination_alpha = destination;
    blend.equation_rgb = blend.equation_alpha = equation;
    return blend;
}

TEST(PassFog, EachBlendFormTheCompilerEmitsFogsTowardsWhatKeepsItExact) {
    using enum BlendFactor;
    EXPECT_EQ(pass_fog(plan::BlendState{}), PassFog::FogColour);                     // the first pass replaces
    EXPECT_EQ(pass_fog(blend_of(One, One)), PassFog::Black);                          // a sum
    EXPECT_EQ(pass_fog(blend_of(One, One, BlendEquation::ReverseSubtract)), PassFog::Black); // d − s
    EXPECT_EQ(pass_fog(blend_of(SrcAlpha, One)), PassFog::Black);                     // d + a·s
    EXPECT_EQ(pass_fog(blend_of(SrcAlpha, OneMinusSrcAlpha)), PassFog::FogColour);    // over
    EXPECT_EQ(pass_fog(blend_of(ConstantColor, OneMinusConstantColor)), PassFog::FogColour);
    EXPECT_EQ(pass_fog(blend_of(One, Zero, BlendEquation::Max)), PassFog::FogColour);
    EXPECT_EQ(pass_fog(blend_of(DstColor, Zero)), PassFog::Never);                    // a product
    EXPECT_EQ(pass_fog(blend_of(Zero, SrcColor)), PassFog::Never);
    EXPECT_EQ(pass_fog(blend_of(SrcAlpha, Zero)), PassFog::BlackOnly);                // a·s alone
    EXPECT_EQ(pass_fog(blend_of(One, One, BlendEquation::Subtract)), PassFog::BlackOnly);
    EXPECT_EQ(blend_rgb_text(blend_of(DstColor, Zero)), "DST_COLOR·s + ZERO·d");
    EXPECT_EQ(blend_rgb_text(blend_of(One, One, BlendEquation::ReverseSubtract)), "ONE·d − ONE·s");
}

// The rule checked in real arithmetic for every pair of factors and every equation: fogging
// the source towards what pass_fog says and the destination towards the fog colour gives the
// fogged blend (before any clamp), whatever the colours, alphas, constant, f and Cf.
TEST(PassFog, TheRuleIsExactInRealArithmeticForEveryBlend) {
    constexpr BlendFactor factors[] = {BlendFactor::Zero, BlendFactor::One, BlendFactor::SrcColor,
                                       BlendFactor::OneMinusSrcColor, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha,
                                       BlendFactor::DstAlpha, BlendFactor::OneMinusDstAlpha, BlendFactor::DstColor,
                                       BlendFactor::OneMinusDstColor, BlendFactor::SrcAlphaSaturate,
                                       BlendFactor::ConstantColor, BlendFactor::OneMinusConstantColor,
                                       BlendFactor::ConstantAlpha, BlendFactor::OneMinusConstantAlpha};
    constexpr BlendEquation equations[] = {BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract,
                                           BlendEquation::Min, BlendEquation::Max};
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(0, 1);
    struct Colours {
        double s, d, as, ad, constant, constant_alpha;
    };
    auto factor = [](BlendFactor f, const Colours& c) {
        switch (f) {
        case BlendFactor::Zero: return 0.0;
        case BlendFactor::One: return 1.0;
        case BlendFactor::SrcColor: return c.s;
        case BlendFactor::OneMinusSrcColor: return 1 - c.s;
        case BlendFactor::SrcAlpha: return c.as;
        case BlendFactor::OneMinusSrcAlpha: return 1 - c.as;
        case BlendFactor::DstAlpha: return c.ad;
        case BlendFactor::OneMinusDstAlpha: return 1 - c.ad;
        case BlendFactor::DstColor: return c.d;
        case BlendFactor::OneMinusDstColor: return 1 - c.d;
        case BlendFactor::SrcAlphaSaturate: return std::min(c.as, 1 - c.ad);
        case BlendFactor::ConstantColor: return c.constant;
        case BlendFactor::OneMinusConstantColor: return 1 - c.constant;
        case BlendFactor::ConstantAlpha: return c.constant_alpha;
        case BlendFactor::OneMinusConstantAlpha: return 1 - c.constant_alpha;
        }
        return 0.0;
    };
    auto blend = [&](const plan::BlendState& state, const Colours& c) {
        const double s = c.s * factor(state.source_rgb, c), d = c.d * factor(state.destination_rgb, c);
        switch (state.equation_rgb) {
        case BlendEquation::Add: return s + d;
        case BlendEquation::Subtract: return s - d;
        case BlendEquation::ReverseSubtract: return d - s;
        case BlendEquation::Min: return std::min(c.s, c.d);
        case BlendEquation::Max: return std::max(c.s, c.d);
        }
        return 0.0;
    };
    int exact_forms = 0;
    for (BlendFactor source : factors)
        for (BlendFactor destination : factors)
            for (BlendEquation equation : equations) {
                const plan::BlendState state = blend_of(source, destination, equation);
                const PassFog rule = pass_fog(state);
                for (int trial = 0; trial < 50; ++trial) {
                    const Colours c{unit(random), unit(random), unit(random), unit(random), unit(random), unit(random)};
                    const double f = unit(random), fog = rule == PassFog::BlackOnly ? 0.0 : unit(random);
                    const double towards = rule == PassFog::FogColour ? fog : 0.0;
                    Colours fogged = c;
                    fogged.s = f * c.s + (1 - f) * towards;
                    fogged.d = f * c.d + (1 - f) * fog;
                    const double expected = f * blend(state, c) + (1 - f) * fog;
                    const double got = blend(state, fogged);
                    if (rule == PassFog::Never) continue;
                    ASSERT_NEAR(got, expected, 1e-12) << blend_rgb_text(state);
                }
                exact_forms += rule != PassFog::Never;
            }
    EXPECT_GT(exact_forms, 0);
}

} // namespace
} // namespace passplan::compiler
