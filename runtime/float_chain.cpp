#include "runtime/float_chain.hpp"

#include "runtime/fragment_ops.hpp"
#include "runtime/rounding.hpp"

#include <algorithm>

namespace passplan::runtime {

namespace {

// Mesa saturates a unit's result only where its function can leave [0, 1] (need_saturate
// in its fixed-function shader generator), and after the scale when there is one.
bool function_saturates(CombineFunction function) {
    switch (function) {
    case CombineFunction::Replace:
    case CombineFunction::Modulate:
    case CombineFunction::Interpolate: return false;
    default: return true;
    }
}

float saturate(float value) { return std::min(std::max(value, 0.0f), 1.0f); }

bool complements(const UnitArgument& argument) {
    return argument.operand == CombineOperand::OneMinusSrcColor || argument.operand == CombineOperand::OneMinusSrcAlpha;
}

// One operand for one channel, over the span, into `out`. Mesa's optimiser sees the whole
// chain, so a complement of a complement is the value itself: when the operand is 1 − x,
// `raw` (if given) gets x and the result says so.
bool load_operand(const SpanState& span, const UnitProgram& program, const UnitArgument& argument, int channel,
                  float* out, float* raw = nullptr) {
    const bool reads_alpha =
        argument.operand == CombineOperand::SrcAlpha || argument.operand == CombineOperand::OneMinusSrcAlpha;
    const int source_channel = reads_alpha ? 3 : channel;
    const int count = span.count;
    switch (argument.kind) {
    case ArgumentSourceKind::Texel: {
        const std::uint16_t* codes = span.texel[std::size_t(argument.unit)].channel[source_channel];
        for (int i = 0; i < count; ++i) out[i] = texel_code_to_float(codes[i]);
        break;
    }
    case ArgumentSourceKind::Constant:
        std::fill_n(out, count, colour_code_to_float(program.constant->channel[source_channel][0]));
        break;
    case ArgumentSourceKind::Primary: {
        const std::uint16_t* codes = span.primary.channel[source_channel];
        for (int i = 0; i < count; ++i) out[i] = colour_code_to_float(codes[i]);
        break;
    }
    case ArgumentSourceKind::Previous:
        if (span.previous_is_complement[source_channel]) {
            // previous is 1 − x: the operand is 1 − x, or x itself when complemented again.
            const float* complemented = span.previous_complemented[source_channel];
            if (complements(argument)) {
                std::copy_n(complemented, count, out);
                return false;
            }
            std::copy_n(span.previous_float[source_channel], count, out);
            if (raw) std::copy_n(complemented, count, raw);
            return true;
        }
        std::copy_n(span.previous_float[source_channel], count, out);
        break;
    }
    if (!complements(argument)) return false;
    if (raw) std::copy_n(out, count, raw);
    for (int i = 0; i < count; ++i) out[i] = 1.0f - out[i];
    return true;
}

struct Operands {
    float lanes[3][span_capacity];
    float first_source[span_capacity]; // argument 0 before its complement
    bool first_complemented = false;
};

void load_operands(const SpanState& span, const UnitProgram& program, const UnitHalf& half, int channel,
                   Operands& operands) {
    for (int index = 0; index < argument_count(half.function); ++index) {
        const bool complemented = load_operand(span, program, half.arguments[std::size_t(index)], channel,
                                               operands.lanes[index], index == 0 ? operands.first_source : nullptr);
        if (index == 0) operands.first_complemented = complemented;
    }
}

// F of a non-DOT3 function, before saturation and scale, as the shader writes it.
template <RoundingModel model>
void combine_float(CombineFunction function, const Operands& operands, float* out, int count) {
    const float* a0 = operands.lanes[0];
    const float* a1 = operands.lanes[1];
    const float* a2 = operands.lanes[2];
    switch (function) {
    case CombineFunction::Replace: std::copy_n(a0, count, out); break;
    case CombineFunction::Modulate:
        for (int i = 0; i < count; ++i) out[i] = a0[i] * a1[i];
        break;
    case CombineFunction::Add:
        for (int i = 0; i < count; ++i) out[i] = a0[i] + a1[i];
        break;
    case CombineFunction::AddSigned:
        // Mesa's shader optimiser moves the −½ next to the first operand, and folds it into
        // that operand's complement: (1 − x) − ½ becomes ½ − x.
        if (operands.first_complemented) {
            for (int i = 0; i < count; ++i) out[i] = (0.5f - operands.first_source[i]) + a1[i];
        } else {
            for (int i = 0; i < count; ++i) out[i] = (a0[i] + -0.5f) + a1[i];
        }
        break;
    case CombineFunction::Interpolate:
        if constexpr (model == RoundingModel::Softpipe) {
            // Mesa's optimiser turns a0·a2 + a1·(1 − a2) into a lerp, which softpipe's shader
            // interpreter evaluates as a2·(a0 − a1) + a1 (llvmpipe asks for it to be expanded).
            for (int i = 0; i < count; ++i) out[i] = a2[i] * (a0[i] - a1[i]) + a1[i];
        } else {
            for (int i = 0; i < count; ++i) {
                const float first = a0[i] * a2[i];
                const float second = a1[i] * (1.0f - a2[i]);
                out[i] = first + second;
            }
        }
        break;
    case CombineFunction::Subtract:
        for (int i = 0; i < count; ++i) out[i] = a0[i] - a1[i];
        break;
    case CombineFunction::Dot3Rgb:
    case CombineFunction::Dot3Rgba: break; // see dot3_float
    }
}

// Σ (2·a0 − 1)(2·a1 − 1) over r, g, b, summed in channel order.
void dot3_float(const SpanState& span, const UnitProgram& program, const UnitHalf& rgb, float* out) {
    Operands channels[3];
    for (int channel = 0; channel < 3; ++channel) load_operands(span, program, rgb, channel, channels[channel]);
    for (int i = 0; i < span.count; ++i) {
        float sum = 0.0f;
        for (int channel = 0; channel < 3; ++channel) {
            const float x = channels[channel].lanes[0][i] * 2.0f + -1.0f;
            const float y = channels[channel].lanes[1][i] * 2.0f + -1.0f;
            const float product = x * y;
            sum = channel == 0 ? product : sum + product;
        }
        out[i] = sum;
    }
}

} // namespace

void primary_to_previous_float(SpanState& span, const void*) {
    std::fill_n(span.previous_is_complement, 4, false);
    for (int channel = 0; channel < 4; ++channel)
        for (int i = 0; i < span.count; ++i)
            span.previous_float[channel][i] = colour_code_to_float(span.primary.channel[channel][i]);
}

namespace {

template <RoundingModel model> void run_unit_float(SpanState& span, const void* context) {
    const auto& program = *static_cast<const UnitProgram*>(context);
    const int count = span.count;
    const UnitHalf& rgb = program.rgb;
    const UnitHalf& alpha = program.alpha;
    const bool dot3 = rgb.function == CombineFunction::Dot3Rgb || rgb.function == CombineFunction::Dot3Rgba;
    const bool dot3_rgba = rgb.function == CombineFunction::Dot3Rgba;

    // Every operand is read before `previous_float` is overwritten. A REPLACE of a
    // complement, unscaled, leaves previous = 1 − x, which the next unit may complement again.
    float result[4][span_capacity];
    float complemented[4][span_capacity];
    bool is_complement[4] = {false, false, false, false};
    auto note_replace = [&](const UnitHalf& half, const Operands& operands, int channel) {
        if (half.function != CombineFunction::Replace || half.scale_shift != 0 || !operands.first_complemented) return;
        is_complement[channel] = true;
        std::copy_n(operands.first_source, count, complemented[channel]);
    };
    if (dot3) {
        dot3_float(span, program, rgb, result[0]);
        std::copy_n(result[0], count, result[1]);
        std::copy_n(result[0], count, result[2]);
    } else {
        Operands operands;
        for (int channel = 0; channel < 3; ++channel) {
            load_operands(span, program, rgb, channel, operands);
            combine_float<model>(rgb.function, operands, result[channel], count);
            note_replace(rgb, operands, channel);
        }
    }
    if (dot3_rgba) {
        std::copy_n(result[0], count, result[3]);
    } else {
        Operands operands;
        load_operands(span, program, alpha, 3, operands);
        combine_float<model>(alpha.function, operands, result[3], count);
        note_replace(alpha, operands, 3);
    }

    // DOT3_RGBA puts the scaled RGB result in alpha too (the GL backend sets ALPHA_SCALE to
    // RGB_SCALE for it, so that Mesa's shader, which scales alpha by ALPHA_SCALE, agrees).
    const int rgb_shift = rgb.scale_shift;
    const int alpha_shift = dot3_rgba ? rgb_shift : alpha.scale_shift;
    const bool scaled = rgb_shift != 0 || alpha_shift != 0;
    const bool rgb_saturates = rgb_shift == 0 && function_saturates(rgb.function);
    // DOT3_RGBA is one vec4 result: the RGB rule saturates its alpha too.
    const bool alpha_saturates =
        dot3_rgba ? rgb_saturates : alpha_shift == 0 && function_saturates(alpha.function);
    for (int channel = 0; channel < 4; ++channel) {
        const bool saturates = channel < 3 ? rgb_saturates : alpha_saturates;
        const float scale = float(1 << (channel < 3 ? rgb_shift : alpha_shift));
        float* out = span.previous_float[channel];
        for (int i = 0; i < count; ++i) {
            float value = result[channel][i];
            if (saturates) value = saturate(value);
            if (scaled) value = saturate(value * scale);
            out[i] = value;
        }
        // A scale on the other half saturates this one too: no longer a bare complement.
        span.previous_is_complement[channel] = is_complement[channel] && !scaled;
        if (span.previous_is_complement[channel])
            std::copy_n(complemented[channel], count, span.previous_complemented[channel]);
    }
}

} // namespace

StageFunction float_unit_stage(RoundingModel model) {
    return model == RoundingModel::Softpipe ? &run_unit_float<RoundingModel::Softpipe>
                                            : &run_unit_float<RoundingModel::Llvmpipe>;
}

void round_float_fragment(SpanState& span, const void*) {
    for (int channel = 0; channel < 4; ++channel)
        for (int i = 0; i < span.count; ++i)
            span.previous.channel[channel][i] =
                std::uint16_t(llvmpipe_float_to_unorm8(saturate(span.previous_float[channel][i])));
}

void alpha_test_float(SpanState& span, const void* context) {
    const auto& test = *static_cast<const AlphaTestContext*>(context);
    const float reference = colour_code_to_float(test.reference);
    for (int i = 0; i < span.count; ++i)
        if (!compare_values(test.function, span.previous_float[3][i], reference)) span.alive[i] = 0;
}

} // namespace passplan::runtime
