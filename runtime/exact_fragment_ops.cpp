#include "runtime/exact_fragment_ops.hpp"

#include <algorithm>

namespace passplan::runtime {

using ir::Vec4;

namespace {

double clamp01(double value) { return std::clamp(value, 0.0, 1.0); }

} // namespace

double blend_factor(BlendFactor factor, int channel, const Vec4& source, const Vec4& destination,
                    const plan::Rgba8& constant) {
    bool alpha = channel == 3;
    switch (factor) {
    case BlendFactor::Zero: return 0;
    case BlendFactor::One: return 1;
    case BlendFactor::SrcColor: return source[channel];
    case BlendFactor::OneMinusSrcColor: return 1 - source[channel];
    case BlendFactor::SrcAlpha: return source[3];
    case BlendFactor::OneMinusSrcAlpha: return 1 - source[3];
    case BlendFactor::DstAlpha: return destination[3];
    case BlendFactor::OneMinusDstAlpha: return 1 - destination[3];
    case BlendFactor::DstColor: return destination[channel];
    case BlendFactor::OneMinusDstColor: return 1 - destination[channel];
    case BlendFactor::SrcAlphaSaturate: return alpha ? 1 : std::min(source[3], 1 - destination[3]);
    case BlendFactor::ConstantColor: return constant[std::size_t(channel)] / 255.0;
    case BlendFactor::OneMinusConstantColor: return 1 - constant[std::size_t(channel)] / 255.0;
    case BlendFactor::ConstantAlpha: return constant[3] / 255.0;
    case BlendFactor::OneMinusConstantAlpha: return 1 - constant[3] / 255.0;
    }
    return 0;
}

double blend_channel(BlendEquation equation, double source_term, double destination_term, double source,
                     double destination) {
    switch (equation) {
    case BlendEquation::Add: return clamp01(source_term + destination_term);
    case BlendEquation::Subtract: return clamp01(source_term - destination_term);
    case BlendEquation::ReverseSubtract: return clamp01(destination_term - source_term);
    case BlendEquation::Min: return std::min(source, destination);
    case BlendEquation::Max: return std::max(source, destination);
    }
    return source_term;
}

bool alpha_test_passes(CompareFunction function, double alpha, double reference) {
    switch (function) {
    case CompareFunction::Never: return false;
    case CompareFunction::Less: return alpha < reference;
    case CompareFunction::Equal: return alpha == reference;
    case CompareFunction::Lequal: return alpha <= reference;
    case CompareFunction::Greater: return alpha > reference;
    case CompareFunction::Notequal: return alpha != reference;
    case CompareFunction::Gequal: return alpha >= reference;
    case CompareFunction::Always: return true;
    }
    return true;
}

Vec4 blend_exact(const plan::BlendState& blend, const Vec4& source, const Vec4& destination) {
    Vec4 result{};
    for (int k = 0; k < 4; ++k) {
        const bool alpha = k == 3;
        const BlendFactor s = alpha ? blend.source_alpha : blend.source_rgb;
        const BlendFactor d = alpha ? blend.destination_alpha : blend.destination_rgb;
        const BlendEquation e = alpha ? blend.equation_alpha : blend.equation_rgb;
        const double source_term = source[k] * blend_factor(s, k, source, destination, blend.constant);
        const double destination_term = destination[k] * blend_factor(d, k, source, destination, blend.constant);
        result[k] = blend_channel(e, source_term, destination_term, source[k], destination[k]);
    }
    return result;
}

} // namespace passplan::runtime
