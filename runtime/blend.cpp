#include "runtime/blend.hpp"

#include "runtime/float_chain.hpp"
#include "runtime/fragment_ops.hpp"
#include "runtime/lane_kernels.hpp"
#include "runtime/rounding.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>


namespace passplan::runtime {

namespace {

BlendFactor source_factor_of(const plan::BlendState& state, int channel) {
    return channel == 3 ? state.source_alpha : state.source_rgb;
}
BlendFactor destination_factor_of(const plan::BlendState& state, int channel) {
    return channel == 3 ? state.destination_alpha : state.destination_rgb;
}
BlendEquation equation_of(const plan::BlendState& state, int channel) {
    return channel == 3 ? state.equation_alpha : state.equation_rgb;
}

} // namespace

std::uint32_t blend_factor_8(BlendFactor factor, int channel, const std::array<std::uint32_t, 4>& source,
                             const std::array<std::uint32_t, 4>& destination, const Rgba8& constant) {
    const auto c = std::size_t(channel);
    switch (factor) {
    case BlendFactor::Zero: return 0;
    case BlendFactor::One: return 255;
    case BlendFactor::SrcColor: return source[c];
    case BlendFactor::OneMinusSrcColor: return 255 - source[c];
    case BlendFactor::SrcAlpha: return source[3];
    case BlendFactor::OneMinusSrcAlpha: return 255 - source[3];
    case BlendFactor::DstAlpha: return destination[3];
    case BlendFactor::OneMinusDstAlpha: return 255 - destination[3];
    case BlendFactor::DstColor: return destination[c];
    case BlendFactor::OneMinusDstColor: return 255 - destination[c];
    case BlendFactor::SrcAlphaSaturate: return channel == 3 ? 255 : std::min(source[3], 255 - destination[3]);
    case BlendFactor::ConstantColor: return constant[c];
    case BlendFactor::OneMinusConstantColor: return 255u - constant[c];
    case BlendFactor::ConstantAlpha: return constant[3];
    case BlendFactor::OneMinusConstantAlpha: return 255u - constant[3];
    }
    return 0;
}

namespace {

Fraction factor_fraction(BlendFactor factor, int channel, const std::array<std::uint32_t, 4>& source,
                         const std::array<ChannelValue, 4>& destination, const Rgba8& constant) {
    const auto c = std::size_t(channel);
    const ChannelValue& dc = destination[c];
    const ChannelValue& da = destination[3];
    switch (factor) {
    case BlendFactor::Zero: return {0, 1};
    case BlendFactor::One: return {1, 1};
    case BlendFactor::SrcColor: return {source[c], 255};
    case BlendFactor::OneMinusSrcColor: return {255 - source[c], 255};
    case BlendFactor::SrcAlpha: return {source[3], 255};
    case BlendFactor::OneMinusSrcAlpha: return {255 - source[3], 255};
    case BlendFactor::DstAlpha: return {da.code, da.max_code};
    case BlendFactor::OneMinusDstAlpha: return {std::int64_t(da.max_code) - da.code, da.max_code};
    case BlendFactor::DstColor: return {dc.code, dc.max_code};
    case BlendFactor::OneMinusDstColor: return {std::int64_t(dc.max_code) - dc.code, dc.max_code};
    case BlendFactor::SrcAlphaSaturate: {
        if (channel == 3) return {1, 1};
        const std::int64_t one_minus = std::int64_t(da.max_code) - da.code;
        // min(As, 1 − Ad), compared exactly by cross-multiplying.
        if (std::int64_t(source[3]) * da.max_code <= one_minus * 255) return {source[3], 255};
        return {one_minus, da.max_code};
    }
    case BlendFactor::ConstantColor: return {constant[c], 255};
    case BlendFactor::OneMinusConstantColor: return {255 - constant[c], 255};
    case BlendFactor::ConstantAlpha: return {constant[3], 255};
    case BlendFactor::OneMinusConstantAlpha: return {255 - constant[3], 255};
    }
    return {0, 1};
}

// A factor in floating point: double for float32 framebuffers, float for softpipe.
template <class Real>
Real factor_real(BlendFactor factor, int channel, const Real (&source)[4], const Real (&destination)[4],
                 const Rgba8& constant) {
    const auto c = std::size_t(channel);
    const Real one = 1;
    switch (factor) {
    case BlendFactor::Zero: return 0;
    case BlendFactor::One: return one;
    case BlendFactor::SrcColor: return source[c];
    case BlendFactor::OneMinusSrcColor: return one - source[c];
    case BlendFactor::SrcAlpha: return source[3];
    case BlendFactor::OneMinusSrcAlpha: return one - source[3];
    case BlendFactor::DstAlpha: return destination[3];
    case BlendFactor::OneMinusDstAlpha: return one - destination[3];
    case BlendFactor::DstColor: return destination[c];
    case BlendFactor::OneMinusDstColor: return one - destination[c];
    case BlendFactor::SrcAlphaSaturate: return channel == 3 ? one : std::min(source[3], one - destination[3]);
    case BlendFactor::ConstantColor: return Real(constant[c]) / Real(255);
    case BlendFactor::OneMinusConstantColor: return one - Real(constant[c]) / Real(255);
    case BlendFactor::ConstantAlpha: return Real(constant[3]) / Real(255);
    case BlendFactor::OneMinusConstantAlpha: return one - Real(constant[3]) / Real(255);
    }
    return 0;
}

// s·S (op) d·D, or min / max of s and d, in floating point.
template <class Real> Real equation_real(BlendEquation equation, Real s, Real S, Real d, Real D) {
    switch (equation) {
    case BlendEquation::Subtract: return s * S - d * D;
    case BlendEquation::ReverseSubtract: return d * D - s * S;
    case BlendEquation::Min: return std::min(s, d);
    case BlendEquation::Max: return std::max(s, d);
    case BlendEquation::Add: break;
    }
    return s * S + d * D;
}

} // namespace

FractionResult blend_fraction(const plan::BlendState& state, int channel, const std::array<std::uint32_t, 4>& source,
                              const std::array<ChannelValue, 4>& destination) {
    const auto c = std::size_t(channel);
    const std::int64_t s = source[c];
    const ChannelValue& d = destination[c];
    const BlendEquation equation = equation_of(state, channel);
    if (equation == BlendEquation::Min || equation == BlendEquation::Max) {
        // Factors are ignored: compare s/255 with code/max exactly.
        const bool source_smaller = s * d.max_code <= std::int64_t(d.code) * 255;
        const bool take_source = (equation == BlendEquation::Min) == source_smaller;
        return take_source ? FractionResult{s, 255} : FractionResult{d.code, d.max_code};
    }
    const Fraction S = factor_fraction(source_factor_of(state, channel), channel, source, destination, state.constant);
    const Fraction D =
        factor_fraction(destination_factor_of(state, channel), channel, source, destination, state.constant);
    const int128 source_numerator = int128(s) * S.numerator;
    const int128 source_denominator = int128(255) * S.denominator;
    const int128 destination_numerator = int128(d.code) * D.numerator;
    const int128 destination_denominator = int128(d.max_code) * D.denominator;
    const int128 first = source_numerator * destination_denominator;
    const int128 second = destination_numerator * source_denominator;
    const int128 denominator = source_denominator * destination_denominator;
    switch (equation) {
    case BlendEquation::Subtract: return {first - second, denominator};
    case BlendEquation::ReverseSubtract: return {second - first, denominator};
    default: return {first + second, denominator};
    }
}

BlendContext make_blend_context(const plan::BlendState& state, bool blending, bool dither, RoundingModel model,
                                PixelFormat format) {
    BlendContext context;
    context.state = state;
    context.blending = blending;
    context.dither = dither;
    context.model = model;
    context.layout = layout_of(format);
    if (is_constant_blend_factor(state.source_rgb) || is_constant_blend_factor(state.source_alpha) ||
        is_constant_blend_factor(state.destination_rgb) || is_constant_blend_factor(state.destination_alpha))
        context.constant = constant_lanes(state.constant[0], state.constant[1], state.constant[2], state.constant[3]);
    return context;
}

namespace {

// The lanes of one factor: straight from the span where they exist, materialised otherwise.
const std::uint16_t* factor_lanes(BlendFactor factor, int channel, const Lanes& source, const Lanes& destination,
                                  const Lanes* constant, std::uint16_t* scratch, int count) {
    // ZERO and ONE come from shared constant lanes instead of being filled per span.
    static const Lanes zeros = [] {
        Lanes lanes{};
        return lanes;
    }();
    static const Lanes ones = [] {
        Lanes lanes;
        std::fill_n(&lanes.channel[0][0], 4 * span_capacity, std::uint16_t(255));
        return lanes;
    }();
    // The lanes the blend kernels read are written: the span's, rounded up to whole blocks.
    const int used = lanes_in_use(count);
    auto fill = [&](std::uint16_t value) -> const std::uint16_t* {
        if (value == 0) return zeros.channel[0];
        if (value == 255) return ones.channel[0];
        std::fill_n(scratch, used, value);
        return scratch;
    };
    auto complement = [&](const std::uint16_t* lanes) {
        lanes::complement(lanes, scratch, 1, used);
        return scratch;
    };
    switch (factor) {
    case BlendFactor::Zero: return fill(0);
    case BlendFactor::One: return fill(255);
    case BlendFactor::SrcColor: return source.channel[channel];
    case BlendFactor::OneMinusSrcColor: return complement(source.channel[channel]);
    case BlendFactor::SrcAlpha: return source.channel[3];
    case BlendFactor::OneMinusSrcAlpha: return complement(source.channel[3]);
    case BlendFactor::DstAlpha: return destination.channel[3];
    case BlendFactor::OneMinusDstAlpha: return complement(destination.channel[3]);
    case BlendFactor::DstColor: return destination.channel[channel];
    case BlendFactor::OneMinusDstColor: return complement(destination.channel[channel]);
    case BlendFactor::SrcAlphaSaturate:
        if (channel == 3) return fill(255);
        for (int i = 0; i < used; ++i)
            scratch[i] = std::uint16_t(std::min(source.channel[3][i], std::uint16_t(255 - destination.channel[3][i])));
        return scratch;
    case BlendFactor::ConstantColor: return constant->channel[channel];
    case BlendFactor::OneMinusConstantColor: return complement(constant->channel[channel]);
    case BlendFactor::ConstantAlpha: return constant->channel[3];
    case BlendFactor::OneMinusConstantAlpha: return complement(constant->channel[3]);
    }
    return fill(0);
}

// Fast paths for the two blends every plan uses, exact model, no dithering; they compute the
// same codes as the general loop (tests/runtime/blend_test.cpp checks every triple).
bool blend_fast_exact(const plan::BlendState& state, SpanState& span) {
    if (!adds_alike_in_every_channel(state)) return false;
    const int count = span.count;
    if (state.source_rgb == BlendFactor::One && state.destination_rgb == BlendFactor::One) {
        // round((255s + 255d)/255) clamped = min(s + d, 255)
        for (int channel = 0; channel < 4; ++channel) {
            const std::uint16_t* s = span.previous.channel[channel];
            const std::uint16_t* d = span.destination.channel[channel];
            std::uint16_t* out = span.output.channel[channel];
            for (int i = 0; i < count; ++i) out[i] = std::min(std::uint16_t(s[i] + d[i]), std::uint16_t(255));
        }
        return true;
    }
    if (state.source_rgb == BlendFactor::SrcAlpha && state.destination_rgb == BlendFactor::OneMinusSrcAlpha) {
        const std::uint16_t* alpha = span.previous.channel[3];
        for (int channel = 0; channel < 4; ++channel) {
            const std::uint16_t* s = span.previous.channel[channel];
            const std::uint16_t* d = span.destination.channel[channel];
            std::uint16_t* out = span.output.channel[channel];
            for (int i = 0; i < count; ++i) {
                // s·α + d·(255 − α) ≤ 255², never more than 1.0: no clamp, and 16-bit lanes suffice.
                const auto x = std::uint16_t(s[i] * alpha[i] + d[i] * std::uint16_t(255 - alpha[i]));
                out[i] = div255_round16(x);
            }
        }
        return true;
    }
    return false;
}

// The 8-bit blender over `source` and `destination` (8-bit values) into `out`.
template <RoundingModel model, bool dithered>
void blend_lanes_8(const BlendContext& context, SpanState& span, const Lanes& destination, Lanes& out) {
    std::uint16_t source_scratch[span_capacity];
    std::uint16_t destination_scratch[span_capacity];
    for (int channel = 0; channel < 4; ++channel) {
        const std::uint16_t* S = factor_lanes(source_factor_of(context.state, channel), channel, span.previous,
                                              destination, context.constant.get(), source_scratch, span.count);
        const std::uint16_t* D = factor_lanes(destination_factor_of(context.state, channel), channel, span.previous,
                                              destination, context.constant.get(), destination_scratch, span.count);
        // One channel of the 8-bit blender, on the SIMD kernels (lane_kernels.hpp).
        lanes::blend_channel(model, dithered, equation_of(context.state, channel), span.previous.channel[channel], S,
                             destination.channel[channel], D, span.dither_threshold, out.channel[channel], span.count);
    }
}

template <RoundingModel model, bool dithered> void blend_8bit(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const BlendContext*>(opaque);
    if constexpr (model == RoundingModel::Exact && !dithered) {
        if (blend_fast_exact(context.state, span)) return;
    }
    blend_lanes_8<model, dithered>(context, span, span.destination, span.output);
}

// 8-bit values stored as the format's codes (store_from_8 on the SIMD kernels); a channel
// the format does not store gets 0.
void store_lanes_from_8(const BlendContext& context, RoundingModel model, const Lanes& values, SpanState& span) {
    for (int channel = 0; channel < 4; ++channel) {
        const int bits = context.layout.bits[std::size_t(channel)];
        std::uint16_t* out = span.output.channel[channel];
        if (bits == 0)
            std::fill_n(out, span.count, std::uint16_t(0));
        else
            lanes::store_from_8(model, context.dither, bits, values.channel[channel], span.dither_threshold, out,
                                span.count);
    }
}

// llvmpipe and swrast on formats that are not 8 bits: read as 8 bits, blend, store back.
template <RoundingModel model> void blend_widened(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const BlendContext*>(opaque);
    Lanes& destination8 = span.scratch[0];
    for (int channel = 0; channel < 4; ++channel) {
        const int bits = context.layout.bits[std::size_t(channel)];
        for (int i = 0; i < span.count; ++i)
            destination8.channel[channel][i] =
                bits == 0 ? std::uint16_t(channel == 3 ? 255 : 0)
                          : std::uint16_t(read_to_8(model, span.destination.channel[channel][i], bits));
    }
    Lanes& result8 = span.next;
    blend_lanes_8<model, false>(context, span, destination8, result8);
    store_lanes_from_8(context, model, result8, span);
}

// The two blends multi-pass plans use most, in integers: ONE + ONE (an accumulation) gives
// min(M, d + Q(s·M/255)), since d is whole; DST_COLOR·s + ZERO (a modulation by the
// framebuffer) gives Q(s·d/255). Both equal the exact rational result (tested against it).
bool blend_integer(const BlendContext& context, SpanState& span, Quantization quantization) {
    const plan::BlendState& state = context.state;
    if (!adds_alike_in_every_channel(state)) return false;
    const bool accumulate = state.source_rgb == BlendFactor::One && state.destination_rgb == BlendFactor::One;
    const bool modulate = (state.source_rgb == BlendFactor::DstColor && state.destination_rgb == BlendFactor::Zero) ||
                          (state.source_rgb == BlendFactor::Zero && state.destination_rgb == BlendFactor::SrcColor);
    if (!accumulate && !modulate) return false;
    for (int channel = 0; channel < 4; ++channel) {
        const int bits = context.layout.bits[std::size_t(channel)];
        std::uint16_t* out = span.output.channel[channel];
        if (bits == 0) {
            std::fill_n(out, span.count, std::uint16_t(0));
            continue;
        }
        const std::uint16_t* s = span.previous.channel[channel];
        const std::uint16_t* d = span.destination.channel[channel];
        if (bits <= 8 || accumulate) {
            lanes::blend_integer(accumulate, quantization, bits, s, d, span.dither_threshold, out, span.count);
            continue;
        }
        // s·d does not fit 16-bit lanes for 16-bit codes.
        for (int i = 0; i < span.count; ++i)
            out[i] = std::uint16_t(quantize_over_255(std::uint32_t(s[i]) * d[i], quantization, span.dither_threshold[i]));
    }
    return true;
}

// exact and truncate on formats that are not 8 bits: exact rationals, one rounding.
void blend_rational(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const BlendContext*>(opaque);
    const Quantization quantization = quantization_of(context.model, context.dither);
    if (context.integer_shortcuts && blend_integer(context, span, quantization)) return;
    for (int i = 0; i < span.count; ++i) {
        const std::array<std::uint32_t, 4> source{span.previous.channel[0][i], span.previous.channel[1][i],
                                                  span.previous.channel[2][i], span.previous.channel[3][i]};
        std::array<ChannelValue, 4> destination;
        for (int channel = 0; channel < 4; ++channel)
            destination[std::size_t(channel)] =
                channel_value(context.layout, channel, span.destination.channel[channel][i]);
        for (int channel = 0; channel < 4; ++channel) {
            const int bits = context.layout.bits[std::size_t(channel)];
            if (bits == 0) {
                span.output.channel[channel][i] = 0;
                continue;
            }
            const FractionResult result = blend_fraction(context.state, channel, source, destination);
            span.output.channel[channel][i] = std::uint16_t(quantize_fraction(
                result.numerator, result.denominator, code_max(bits), quantization, span.dither_threshold[i]));
        }
    }
}

void blend_float(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const BlendContext*>(opaque);
    const plan::BlendState& state = context.state;
    for (int i = 0; i < span.count; ++i) {
        double source[4];
        double destination[4];
        for (int channel = 0; channel < 4; ++channel) {
            source[channel] = span.previous.channel[channel][i] / 255.0;
            destination[channel] = std::clamp(double(span.destination_float[channel][i]), 0.0, 1.0);
        }
        for (int channel = 0; channel < 4; ++channel) {
            const double s = source[channel];
            const double d = destination[channel];
            const double S = factor_real(source_factor_of(state, channel), channel, source, destination, state.constant);
            const double D =
                factor_real(destination_factor_of(state, channel), channel, source, destination, state.constant);
            span.output_float[channel][i] = float(std::clamp(equation_real(equation_of(state, channel), s, S, d, D), 0.0, 1.0));
        }
    }
}

// softpipe's float → unorm packing: to 8 bits as llvmpipe converts (round to nearest even
// through 2^15); to other widths by adding ½ and truncating.
std::uint32_t softpipe_pack(float value, int bits) {
    if (bits == 0) return 0;
    if (bits == 8) return llvmpipe_float_to_unorm8(value);
    return std::uint32_t(std::floor(value * float(code_max(bits)) + 0.5f));
}

// softpipe blends the float fragment with the destination unpacked to float (k/(2^b − 1)),
// all in float32, clamps, and packs as softpipe_pack; without blending it packs the fragment
// the same way. Dithering does not exist there.
void blend_softpipe(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const BlendContext*>(opaque);
    const plan::BlendState& state = context.state;
    const FormatLayout& layout = context.layout;
    for (int i = 0; i < span.count; ++i) {
        float source[4];
        float destination[4];
        for (int channel = 0; channel < 4; ++channel) {
            source[channel] = std::clamp(context.float_source ? span.previous_float[channel][i]
                                                              : colour_code_to_float(span.previous.channel[channel][i]),
                                         0.0f, 1.0f);
            const int bits = layout.bits[std::size_t(channel)];
            // Loaded only for blending.
            destination[channel] = bits == 0 || !context.blending
                                       ? (channel == 3 ? 1.0f : 0.0f)
                                       : float(span.destination.channel[channel][i]) * (1.0f / float(code_max(bits)));
        }
        for (int channel = 0; channel < 4; ++channel) {
            const int bits = layout.bits[std::size_t(channel)];
            float value = source[channel];
            if (context.blending) {
                const float S = factor_real(source_factor_of(state, channel), channel, source, destination, state.constant);
                const float D =
                    factor_real(destination_factor_of(state, channel), channel, source, destination, state.constant);
                value = equation_real(equation_of(state, channel), source[channel], S, destination[channel], D);
            }
            value = std::clamp(value, 0.0f, 1.0f);
            span.output.channel[channel][i] = std::uint16_t(softpipe_pack(value, bits));
        }
    }
}

void convert_8bit(SpanState& span, const void*) {
    for (int channel = 0; channel < 4; ++channel)
        std::memcpy(span.output.channel[channel], span.previous.channel[channel],
                    sizeof(std::uint16_t) * std::size_t(span.count));
}

void convert_codes(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const BlendContext*>(opaque);
    store_lanes_from_8(context, context.model, span.previous, span);
}

void convert_float(SpanState& span, const void*) {
    for (int channel = 0; channel < 4; ++channel)
        for (int i = 0; i < span.count; ++i) span.output_float[channel][i] = float(span.previous.channel[channel][i] / 255.0);
}

} // namespace

StageFunction blend_stage(const BlendContext& context) {
    const FormatLayout& layout = context.layout;
    if (layout.is_float) return context.blending ? &blend_float : &convert_float;
    if (context.model == RoundingModel::Softpipe) return &blend_softpipe;
    if (layout.all_8_bit) {
        if (!context.blending) return &convert_8bit;
        return with_rounding_model(context.model, [&](auto constant) -> StageFunction {
            constexpr RoundingModel model = decltype(constant)::value;
            return context.dither ? &blend_8bit<model, true> : &blend_8bit<model, false>;
        });
    }
    if (!context.blending) return &convert_codes;
    switch (context.model) {
    case RoundingModel::Llvmpipe: return &blend_widened<RoundingModel::Llvmpipe>;
    case RoundingModel::Swrast: return &blend_widened<RoundingModel::Swrast>;
    default: return &blend_rational;
    }
}

StageFunction rational_blend_stage() { return &blend_rational; }

bool stores_fragment_as_is(const BlendContext& context) { return blend_stage(context) == &convert_8bit; }

StageFunction destination_loader(const FormatLayout& layout) {
    if (layout.is_float) return &load_destination_float;
    return layout.all_8_bit ? &load_destination_8 : &load_destination_codes;
}

} // namespace passplan::runtime
