#include "runtime/fog.hpp"

#include "runtime/float_chain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace passplan::runtime {

MesaFogParameters mesa_fog_parameters(const plan::FogState& fog) {
    // The float state glFogf leaves, and the arithmetic of Mesa's prog_statevars.c.
    const float start = float(fog.start), end = float(fog.end), density = float(fog.density);
    MesaFogParameters parameters;
    parameters.linear_scale = end == start ? 1.0f : -1.0f / (end - start);
    parameters.linear_offset = end * -parameters.linear_scale;
    parameters.exp_scale = float(double(density) * 1.4426950408889634074);  // M_LOG2E
    parameters.exp2_scale = float(double(density) * 1.201122408786449815); // 1/√(ln 2)
    return parameters;
}

float llvmpipe_exp2(float x) {
    // lp_build_exp2: x clamped to [−126.99999, 128], split at floor(x); 2^ipart built in the
    // exponent bits, 2^fpart by the minimax polynomial of lp_build_exp2_polynomial, evaluated
    // as its even and odd halves in x², each step a multiply-add (lp_build_mad), which LLVM
    // fuses on a host with FMA, as the measurements were made (docs/precision.md).
    constexpr float coefficients[6] = {1.0f, float(0.693153073200168932794), float(0.240153617044375388211),
                                       float(0.0558263180532956664775), float(0.00898934009049466391101),
                                       float(0.00187757667519147912699)};
    x = std::min(128.0f, x);
    x = std::max(-126.99999f, x);
    const float ipart = std::floor(x);
    const float fpart = x - ipart;
    const float x2 = fpart * fpart;
    float even = coefficients[4], odd = coefficients[5];
    odd = std::fma(x2, odd, coefficients[3]);
    even = std::fma(x2, even, coefficients[2]);
    odd = std::fma(x2, odd, coefficients[1]);
    even = std::fma(x2, even, coefficients[0]);
    const float polynomial = std::fma(odd, fpart, even);
    const std::uint32_t exponent_bits = std::uint32_t(int(ipart) + 127) << 23; // 0 below 2^−126, as llvmpipe flushes
    float power = 0;
    std::memcpy(&power, &exponent_bits, sizeof power);
    return power * polynomial;
}

namespace {

float saturate(float value) { return std::min(std::max(value, 0.0f), 1.0f); }

} // namespace

float mesa_fog_factor(const plan::FogState& fog, const MesaFogParameters& parameters, RoundingModel model, float c) {
    auto exp2 = [&](float x) { return model == RoundingModel::Softpipe ? std::pow(2.0f, x) : llvmpipe_exp2(x); };
    float f = 1.0f;
    switch (fog.mode) {
    case FogMode::Linear: {
        const float product = c * parameters.linear_scale;
        f = product + parameters.linear_offset;
        break;
    }
    case FogMode::Exp: f = exp2(-(c * parameters.exp_scale)); break;
    case FogMode::Exp2: {
        const float t = c * parameters.exp2_scale;
        f = exp2(-(t * t));
        break;
    }
    }
    return saturate(f);
}

FogContext make_fog_context(const plan::FogState& fog, RoundingModel model, const Texture* coordinate) {
    FogContext context;
    context.fog = fog;
    context.model = model;
    context.parameters = mesa_fog_parameters(fog);
    if (coordinate && coordinate->width == 1 && coordinate->height == 1) {
        context.constant_coordinate = coordinate->texels.front()[0] / 255.0;
    } else {
        context.coordinate = coordinate;
    }
    return context;
}

void load_fog_coordinate(SpanState& span, const void* context) {
    const auto& fog = *static_cast<const FogContext*>(context);
    if (!fog.coordinate) {
        std::fill_n(span.fog_coordinate, span.count, fog.constant_coordinate);
        return;
    }
    for (int i = 0; i < span.count; ++i) span.fog_coordinate[i] = fog.coordinate->at(span.x + i, span.row)[0] / 255.0;
}

void apply_fog(SpanState& span, const void* context) {
    const auto& fog = *static_cast<const FogContext*>(context);
    const bool floors = fog.model == RoundingModel::Truncate || fog.model == RoundingModel::Swrast;
    for (int i = 0; i < span.count; ++i) {
        const double f = fog_factor(fog.fog, span.fog_coordinate[i]);
        for (int channel = 0; channel < 3; ++channel) {
            std::uint16_t& code = span.previous.channel[channel][i];
            const double value = fog_blend(f, code, fog.fog.color[std::size_t(channel)]);
            code = std::uint16_t(std::clamp(std::floor(floors ? value : value + 0.5), 0.0, 255.0));
        }
    }
}

void apply_fog_float(SpanState& span, const void* context) {
    const auto& fog = *static_cast<const FogContext*>(context);
    const bool softpipe = fog.model == RoundingModel::Softpipe;
    float fog_colour[3];
    for (int channel = 0; channel < 3; ++channel) fog_colour[channel] = colour_code_to_float(fog.fog.color[std::size_t(channel)]);
    for (int i = 0; i < span.count; ++i) {
        const float f = mesa_fog_factor(fog.fog, fog.parameters, fog.model, float(span.fog_coordinate[i]));
        const float complement = 1.0f - f;
        for (int channel = 0; channel < 3; ++channel) {
            float& value = span.previous_float[channel][i];
            if (softpipe) {
                // Mesa's optimiser makes Cf·(1 − f) + C·f a lerp, which softpipe evaluates as
                // f·(C − Cf) + Cf; llvmpipe has it expanded.
                value = f * (value - fog_colour[channel]) + fog_colour[channel];
            } else {
                const float fogged = fog_colour[channel] * complement;
                const float kept = value * f;
                value = fogged + kept;
            }
        }
    }
    for (int channel = 0; channel < 3; ++channel) span.previous_is_complement[channel] = false;
}

} // namespace passplan::runtime
