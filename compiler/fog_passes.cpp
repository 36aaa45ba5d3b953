#include "compiler/fog_passes.hpp"

namespace passplan::compiler {

namespace {

bool reads_colour(BlendFactor factor) {
    switch (factor) {
    case BlendFactor::SrcColor:
    case BlendFactor::OneMinusSrcColor:
    case BlendFactor::DstColor:
    case BlendFactor::OneMinusDstColor: return true;
    default: return false;
    }
}

// Factors whose sum is 1 whatever the alphas and constants: a factor and its complement.
bool sum_to_one(BlendFactor a, BlendFactor b) {
    using enum BlendFactor;
    auto pair = [&](BlendFactor x, BlendFactor y) { return (a == x && b == y) || (a == y && b == x); };
    return pair(One, Zero) || pair(SrcAlpha, OneMinusSrcAlpha) || pair(DstAlpha, OneMinusDstAlpha) ||
           pair(ConstantColor, OneMinusConstantColor) || pair(ConstantAlpha, OneMinusConstantAlpha);
}

} // namespace

PassFog pass_fog(const plan::BlendState& blend) {
    if (!blend.enabled) return PassFog::FogColour;
    const BlendEquation equation = blend.equation_rgb;
    // MIN and MAX of two values fogged alike are the fogged MIN and MAX (f ≥ 0).
    if (equation == BlendEquation::Min || equation == BlendEquation::Max) return PassFog::FogColour;
    const BlendFactor source = blend.source_rgb, destination = blend.destination_rgb;
    if (reads_colour(source) || reads_colour(destination)) return PassFog::Never;
    if (equation == BlendEquation::Add) {
        if (sum_to_one(source, destination)) return PassFog::FogColour;
        if (destination == BlendFactor::One) return PassFog::Black;
    }
    if (equation == BlendEquation::ReverseSubtract && destination == BlendFactor::One) return PassFog::Black;
    if (equation == BlendEquation::Subtract && source == BlendFactor::One && destination == BlendFactor::Zero)
        return PassFog::FogColour;
    return PassFog::BlackOnly;
}

std::string blend_rgb_text(const plan::BlendState& blend) {
    const std::string s = std::string(name_of(blend.source_rgb)) + "·s", d = std::string(name_of(blend.destination_rgb)) + "·d";
    switch (blend.equation_rgb) {
    case BlendEquation::Add: return s + " + " + d;
    case BlendEquation::Subtract: return s + " − " + d;
    case BlendEquation::ReverseSubtract: return d + " − " + s;
    case BlendEquation::Min: return "MIN(s, d)";
    case BlendEquation::Max: return "MAX(s, d)";
    }
    return s + " + " + d;
}

} // namespace passplan::compiler
