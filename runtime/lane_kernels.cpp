// The SIMD kernels of lane_kernels.hpp. Highway compiles this file once per instruction set
// (foreach_target re-includes it); the part under HWY_ONCE, compiled once, dispatches.
//
// Every value fits 16 bits where the kernels keep it in 16 bits: codes ≤ 255, sums of two
// codes scaled by 4 ≤ 2040, products of two codes ≤ 255² = 65025 (and the bias of a rounding
// added to one stays below 2^16). DOT3 sums three signed products and runs in 32 bits.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "runtime/lane_kernels.cpp"
#include <hwy/foreach_target.h> // before highway.h

#include <hwy/highway.h>

#include "runtime/lane_arithmetic-inl.h"
#include "runtime/lane_kernels.hpp"
#include "runtime/pixel_convert.hpp"
#include "runtime/span.hpp"

HWY_BEFORE_NAMESPACE();
namespace passplan::runtime::lanes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr std::size_t capacity = std::size_t(span_capacity);

template <RoundingModel model, CombineFunction function>
void combine_span(const std::uint16_t* a0, const std::uint16_t* a1, const std::uint16_t* a2, std::uint16_t* out,
                  int shift, std::size_t count) {
    const D16 d;
    const std::size_t step = hn::Lanes(d);
    for (std::size_t i = 0; i < count; i += step) {
        const V16 v0 = hn::LoadU(d, a0 + i);
        const V16 v1 = a1 ? hn::LoadU(d, a1 + i) : hn::Zero(d);
        const V16 v2 = a2 ? hn::LoadU(d, a2 + i) : hn::Zero(d);
        hn::StoreU(combine_vector<model, function>(d, v0, v1, v2, shift), d, out + i);
    }
}

template <RoundingModel model>
void combine_model(CombineFunction function, int shift, const std::uint16_t* a0, const std::uint16_t* a1,
                   const std::uint16_t* a2, std::uint16_t* out, std::size_t count) {
    switch (function) {
    case CombineFunction::Replace: return combine_span<model, CombineFunction::Replace>(a0, a1, a2, out, shift, count);
    case CombineFunction::Modulate: return combine_span<model, CombineFunction::Modulate>(a0, a1, a2, out, shift, count);
    case CombineFunction::Add: return combine_span<model, CombineFunction::Add>(a0, a1, a2, out, shift, count);
    case CombineFunction::AddSigned: return combine_span<model, CombineFunction::AddSigned>(a0, a1, a2, out, shift, count);
    case CombineFunction::Subtract: return combine_span<model, CombineFunction::Subtract>(a0, a1, a2, out, shift, count);
    case CombineFunction::Interpolate:
        return combine_span<model, CombineFunction::Interpolate>(a0, a1, a2, out, shift, count);
    case CombineFunction::Dot3Rgb:
    case CombineFunction::Dot3Rgba: break; // dot3()
    }
}

void Combine(RoundingModel model, CombineFunction function, int shift, const Operands& operands, std::uint16_t* out,
             int channels, int count) {
    for (int channel = 0; channel < channels; ++channel) {
        const std::uint16_t* a[3];
        for (int index = 0; index < 3; ++index)
            a[index] = operands.lanes[index] ? operands.lanes[index] + std::size_t(channel) * operands.stride[index] : nullptr;
        std::uint16_t* target = out + std::size_t(channel) * capacity;
        switch (model) {
        case RoundingModel::Truncate: combine_model<RoundingModel::Truncate>(function, shift, a[0], a[1], a[2], target, std::size_t(count)); break;
        case RoundingModel::Swrast: combine_model<RoundingModel::Swrast>(function, shift, a[0], a[1], a[2], target, std::size_t(count)); break;
        default: combine_model<RoundingModel::Exact>(function, shift, a[0], a[1], a[2], target, std::size_t(count)); break;
        }
    }
}

// DOT3 in 32-bit lanes: 4·Σ(a0 − ½)(a1 − ½) is N/255 with N = Σ(2a0 − 255)(2a1 − 255).
template <RoundingModel model>
void dot3_model(int shift, const std::uint16_t* const (&first)[3], const std::uint16_t* const (&second)[3],
                std::uint16_t* out, std::size_t count) {
    const hn::ScalableTag<std::int32_t> d32;
    const hn::Rebind<std::uint16_t, decltype(d32)> d16;
    const std::size_t step = hn::Lanes(d32);
    for (std::size_t i = 0; i < count; i += step) {
        hn::Vec<decltype(d32)> a0[3], a1[3];
        for (int channel = 0; channel < 3; ++channel) {
            a0[channel] = hn::PromoteTo(d32, hn::LoadU(d16, first[channel] + i));
            a1[channel] = hn::PromoteTo(d32, hn::LoadU(d16, second[channel] + i));
        }
        hn::StoreU(hn::DemoteTo(d16, dot3_vector<model>(d32, a0, a1, shift)), d16, out + i);
    }
}

void Dot3(RoundingModel model, int shift, const std::uint16_t* const (&first)[3],
          const std::uint16_t* const (&second)[3], std::uint16_t* out, int count) {
    const std::size_t lanes = std::size_t(count);
    switch (model) {
    case RoundingModel::Truncate: return dot3_model<RoundingModel::Truncate>(shift, first, second, out, lanes);
    case RoundingModel::Swrast: return dot3_model<RoundingModel::Swrast>(shift, first, second, out, lanes);
    default: return dot3_model<RoundingModel::Exact>(shift, first, second, out, lanes);
    }
}

void Complement(const std::uint16_t* in, std::uint16_t* out, int channels, int count) {
    const D16 d;
    for (std::size_t channel = 0; channel < std::size_t(channels); ++channel)
        for (std::size_t i = channel * capacity; i < channel * capacity + std::size_t(count); i += hn::Lanes(d))
            hn::StoreU(hn::Sub(hn::Set(d, 255), hn::LoadU(d, in + i)), d, out + i);
}

// Q(x/255) for x ≤ 255² as quantize_over_255: rounded, floored, or floor plus one where
// frac·255·32 > 255·(2·threshold + 1).
template <Quantization quantization> HWY_INLINE V16 quantize_255(D16 d, V16 x, const std::uint16_t* threshold) {
    if constexpr (quantization == Quantization::Nearest) return divide_255<RoundingModel::Exact>(d, x);
    const V16 whole = divide_255<RoundingModel::Truncate>(d, x);
    if constexpr (quantization == Quantization::Floor) return whole;
    const V16 c255 = hn::Set(d, 255);
    const V16 remainder = hn::Sub(x, hn::Mul(whole, c255));
    const V16 limit = hn::Mul(hn::Add(hn::ShiftLeft<1>(hn::LoadU(d, threshold)), hn::Set(d, 1)), c255);
    return hn::IfThenElse(hn::Gt(hn::ShiftLeft<5>(remainder), limit), hn::Add(whole, hn::Set(d, 1)), whole);
}

// The blender of BlendArithmetic<model>: exact and truncate keep the products (one = 255²)
// and round once; llvmpipe and swrast round each product to a code (one = 255) and add.
template <RoundingModel model, bool dithered, BlendEquation equation>
void blend_span(const std::uint16_t* s, const std::uint16_t* S, const std::uint16_t* d_values, const std::uint16_t* D,
                const std::uint16_t* threshold, std::uint16_t* out, std::size_t count) {
    constexpr bool rounds_each_product = model == RoundingModel::Llvmpipe || model == RoundingModel::Swrast;
    const D16 d;
    const V16 one = hn::Set(d, rounds_each_product ? 255 : 255 * 255);
    auto term = [&](V16 value, V16 factor) {
        if constexpr (model == RoundingModel::Llvmpipe) {
            const V16 product = hn::Mul(value, factor); // (p + (p >> 8) + 128) >> 8 ≤ 65407
            return hn::ShiftRight<8>(hn::Add(hn::Add(product, hn::ShiftRight<8>(product)), hn::Set(d, 128)));
        } else if constexpr (model == RoundingModel::Swrast) {
            return swrast_product(d, value, factor);
        } else {
            return hn::Mul(value, factor);
        }
    };
    for (std::size_t i = 0; i < count; i += hn::Lanes(d)) {
        const V16 source = hn::LoadU(d, s + i);
        const V16 destination = hn::LoadU(d, d_values + i);
        V16 result;
        if constexpr (equation == BlendEquation::Min) {
            result = hn::Min(source, destination);
        } else if constexpr (equation == BlendEquation::Max) {
            result = hn::Max(source, destination);
        } else {
            const V16 source_term = term(source, hn::LoadU(d, S + i));
            const V16 destination_term = term(destination, hn::LoadU(d, D + i));
            V16 combined;
            if constexpr (equation == BlendEquation::Add)
                combined = hn::Min(hn::SaturatedAdd(source_term, destination_term), one);
            else if constexpr (equation == BlendEquation::Subtract)
                combined = hn::SaturatedSub(source_term, destination_term);
            else
                combined = hn::SaturatedSub(destination_term, source_term);
            if constexpr (rounds_each_product) {
                result = combined;
            } else if constexpr (dithered) {
                result = quantize_255<Quantization::Dither>(d, combined, threshold + i);
            } else {
                result = divide_255<model>(d, combined);
            }
        }
        hn::StoreU(result, d, out + i);
    }
}

template <RoundingModel model, bool dithered>
void blend_model(BlendEquation equation, const std::uint16_t* s, const std::uint16_t* S, const std::uint16_t* d,
                 const std::uint16_t* D, const std::uint16_t* threshold, std::uint16_t* out, std::size_t count) {
    switch (equation) {
    case BlendEquation::Add: return blend_span<model, dithered, BlendEquation::Add>(s, S, d, D, threshold, out, count);
    case BlendEquation::Subtract:
        return blend_span<model, dithered, BlendEquation::Subtract>(s, S, d, D, threshold, out, count);
    case BlendEquation::ReverseSubtract:
        return blend_span<model, dithered, BlendEquation::ReverseSubtract>(s, S, d, D, threshold, out, count);
    case BlendEquation::Min: return blend_span<model, dithered, BlendEquation::Min>(s, S, d, D, threshold, out, count);
    case BlendEquation::Max: return blend_span<model, dithered, BlendEquation::Max>(s, S, d, D, threshold, out, count);
    }
}

void BlendChannel(RoundingModel model, bool dithered, BlendEquation equation, const std::uint16_t* s,
                  const std::uint16_t* S, const std::uint16_t* d, const std::uint16_t* D, const std::uint16_t* threshold,
                  std::uint16_t* out, int count) {
    const std::size_t lanes = std::size_t(count);
    switch (model) {
    case RoundingModel::Truncate:
        return dithered ? blend_model<RoundingModel::Truncate, true>(equation, s, S, d, D, threshold, out, lanes)
                        : blend_model<RoundingModel::Truncate, false>(equation, s, S, d, D, threshold, out, lanes);
    case RoundingModel::Llvmpipe: return blend_model<RoundingModel::Llvmpipe, false>(equation, s, S, d, D, threshold, out, lanes);
    case RoundingModel::Swrast: return blend_model<RoundingModel::Swrast, false>(equation, s, S, d, D, threshold, out, lanes);
    default:
        return dithered ? blend_model<RoundingModel::Exact, true>(equation, s, S, d, D, threshold, out, lanes)
                        : blend_model<RoundingModel::Exact, false>(equation, s, S, d, D, threshold, out, lanes);
    }
}

// out = finish(Q(x)) over the lanes, x = product(i): the quantisation chosen once per call.
template <class Product, class Finish>
HWY_INLINE void quantize_lanes(Quantization quantization, const std::uint16_t* threshold, std::uint16_t* out,
                               std::size_t count, Product product, Finish finish) {
    const D16 d;
    auto run = [&](auto constant) {
        for (std::size_t i = 0; i < count; i += hn::Lanes(d))
            hn::StoreU(finish(i, quantize_255<decltype(constant)::value>(d, product(i), threshold + i)), d, out + i);
    };
    switch (quantization) {
    case Quantization::Floor: return run(std::integral_constant<Quantization, Quantization::Floor>{});
    case Quantization::Dither: return run(std::integral_constant<Quantization, Quantization::Dither>{});
    case Quantization::Nearest: break;
    }
    run(std::integral_constant<Quantization, Quantization::Nearest>{});
}

void StoreFrom8(RoundingModel model, bool dither, int bits, const std::uint16_t* values, const std::uint16_t* threshold,
                std::uint16_t* out, int count) {
    const D16 d;
    const std::size_t lanes = std::size_t(count);
    if (bits == 8) {
        for (std::size_t i = 0; i < lanes; i += hn::Lanes(d)) hn::StoreU(hn::LoadU(d, values + i), d, out + i);
        return;
    }
    if (bits > 8) { // 16 bits: k·65535/255 = 257k exactly, under every model
        for (std::size_t i = 0; i < lanes; i += hn::Lanes(d))
            hn::StoreU(hn::Mul(hn::LoadU(d, values + i), hn::Set(d, 257)), d, out + i);
        return;
    }
    // As store_from_8: llvmpipe rounds to 4 bits and drops bits to the other widths, swrast
    // drops them unless it dithers.
    const bool rounds_to_4 = model == RoundingModel::Llvmpipe && bits == 4;
    if (!rounds_to_4 && (model == RoundingModel::Llvmpipe || (model == RoundingModel::Swrast && !dither))) {
        for (std::size_t i = 0; i < lanes; i += hn::Lanes(d))
            hn::StoreU(hn::ShiftRightSame(hn::LoadU(d, values + i), 8 - bits), d, out + i);
        return;
    }
    const V16 max = hn::Set(d, std::uint16_t((1u << bits) - 1));
    quantize_lanes(
        rounds_to_4 ? Quantization::Nearest : quantization_of(model, dither), threshold, out, lanes,
        [&](std::size_t i) { return hn::Mul(hn::LoadU(d, values + i), max); }, [](std::size_t, V16 code) { return code; });
}

void BlendInteger(bool accumulate, Quantization quantization, int bits, const std::uint16_t* s, const std::uint16_t* d_codes,
                  const std::uint16_t* threshold, std::uint16_t* out, int count) {
    const D16 d;
    const std::size_t lanes = std::size_t(count);
    if (bits > 8) { // 16 bits, accumulating: d + 257s, saturated
        for (std::size_t i = 0; i < lanes; i += hn::Lanes(d))
            hn::StoreU(hn::SaturatedAdd(hn::LoadU(d, d_codes + i), hn::Mul(hn::LoadU(d, s + i), hn::Set(d, 257))), d,
                       out + i);
        return;
    }
    const V16 max = hn::Set(d, std::uint16_t((1u << bits) - 1));
    if (accumulate)
        quantize_lanes(
            quantization, threshold, out, lanes, [&](std::size_t i) { return hn::Mul(hn::LoadU(d, s + i), max); },
            [&](std::size_t i, V16 code) { return hn::Min(max, hn::Add(hn::LoadU(d, d_codes + i), code)); });
    else
        quantize_lanes(
            quantization, threshold, out, lanes,
            [&](std::size_t i) { return hn::Mul(hn::LoadU(d, s + i), hn::LoadU(d, d_codes + i)); },
            [](std::size_t, V16 code) { return code; });
}

// Interleaved pixels to channel lanes and back, whole vectors of pixels at a time; the
// pixels past the last whole vector go one by one (a span's count need not be a multiple).
void WidenRgba8(const std::uint8_t* texels, std::uint16_t* lanes, int count) {
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    const std::size_t step = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + step <= std::size_t(count); i += step) {
        hn::Vec<decltype(d8)> r, g, b, a;
        hn::LoadInterleaved4(d8, texels + 4 * i, r, g, b, a);
        hn::StoreU(hn::PromoteTo(d, r), d, lanes + i);
        hn::StoreU(hn::PromoteTo(d, g), d, lanes + capacity + i);
        hn::StoreU(hn::PromoteTo(d, b), d, lanes + 2 * capacity + i);
        hn::StoreU(hn::PromoteTo(d, a), d, lanes + 3 * capacity + i);
    }
    for (; i < std::size_t(count); ++i)
        for (std::size_t channel = 0; channel < 4; ++channel) lanes[channel * capacity + i] = texels[4 * i + channel];
}

void DeinterleaveRgba16(const std::uint16_t* pixels, std::uint16_t* lanes, int count) {
    const D16 d;
    const std::size_t step = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + step <= std::size_t(count); i += step) {
        V16 r, g, b, a;
        hn::LoadInterleaved4(d, pixels + 4 * i, r, g, b, a);
        hn::StoreU(r, d, lanes + i);
        hn::StoreU(g, d, lanes + capacity + i);
        hn::StoreU(b, d, lanes + 2 * capacity + i);
        hn::StoreU(a, d, lanes + 3 * capacity + i);
    }
    for (; i < std::size_t(count); ++i)
        for (std::size_t channel = 0; channel < 4; ++channel) lanes[channel * capacity + i] = pixels[4 * i + channel];
}

void InterleaveRgba16(const std::uint16_t* lanes, std::uint16_t* pixels, int count) {
    const D16 d;
    const std::size_t step = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + step <= std::size_t(count); i += step)
        hn::StoreInterleaved4(hn::LoadU(d, lanes + i), hn::LoadU(d, lanes + capacity + i),
                              hn::LoadU(d, lanes + 2 * capacity + i), hn::LoadU(d, lanes + 3 * capacity + i), d,
                              pixels + 4 * i);
    for (; i < std::size_t(count); ++i)
        for (std::size_t channel = 0; channel < 4; ++channel) pixels[4 * i + channel] = lanes[channel * capacity + i];
}


// Lanes of codes ≤ 255 to interleaved bytes, and the masked store of StoreRgba16Masked on bytes.
void NarrowRgba8(const std::uint16_t* lanes, std::uint8_t* pixels, int count) {
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    const std::size_t step = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + step <= std::size_t(count); i += step)
        hn::StoreInterleaved4(to_bytes(d8, hn::LoadU(d, lanes + i)), to_bytes(d8, hn::LoadU(d, lanes + capacity + i)),
                              to_bytes(d8, hn::LoadU(d, lanes + 2 * capacity + i)),
                              to_bytes(d8, hn::LoadU(d, lanes + 3 * capacity + i)), d8, pixels + 4 * i);
    for (; i < std::size_t(count); ++i)
        for (std::size_t channel = 0; channel < 4; ++channel)
            pixels[4 * i + channel] = std::uint8_t(lanes[channel * capacity + i]);
}

void StoreRgba8Masked(const std::uint16_t* const (&sources)[4], std::uint8_t* pixels, int count, unsigned channels,
                      const std::uint8_t* alive) {
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    const std::size_t step = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + step <= std::size_t(count); i += step) {
        hn::Vec<decltype(d8)> stored[4];
        hn::LoadInterleaved4(d8, pixels + 4 * i, stored[0], stored[1], stored[2], stored[3]);
        const auto live = alive ? hn::Ne(hn::LoadU(d8, alive + i), hn::Zero(d8)) : hn::Eq(hn::Zero(d8), hn::Zero(d8));
        for (int channel = 0; channel < 4; ++channel)
            if (channels & (1u << channel))
                stored[channel] = hn::IfThenElse(live, to_bytes(d8, hn::LoadU(d, sources[channel] + i)), stored[channel]);
        hn::StoreInterleaved4(stored[0], stored[1], stored[2], stored[3], d8, pixels + 4 * i);
    }
    for (; i < std::size_t(count); ++i) {
        if (alive && !alive[i]) continue;
        for (std::size_t channel = 0; channel < 4; ++channel)
            if (channels & (1u << channel)) pixels[4 * i + channel] = std::uint8_t(sources[channel][i]);
    }
}

// Each pixel's red lane copied into its green and blue lanes, a byte shuffle inside 128-bit
// blocks (vectors of whole pixels; the one-lane instruction set never calls it).
HWY_INLINE V16 red_to_green_blue(D16 d, V16 value) {
#if HWY_TARGET == HWY_SCALAR
    (void)d;
    return value;
#else
    const hn::Repartition<std::uint8_t, D16> bytes;
    static constexpr std::uint8_t to_red[16] = {0, 1, 0, 1, 0, 1, 6, 7, 8, 9, 8, 9, 8, 9, 14, 15};
    return hn::BitCast(d, hn::TableLookupBytes(hn::BitCast(bytes, value), hn::LoadDup128(bytes, to_red)));
#endif
}

// A fused pass into codes other than bytes of 8-bit values (FusedPixels): the lanes in the
// pixels' order, as store_from_8, blend_integer (ONE + ONE) and blend_float compute them.
template <RoundingModel model, bool modulate, FusedBlend blend> std::size_t fused_codes(const FusedPixels& pixels) {
    const std::uint8_t* const first = pixels.first;
    const std::uint8_t* const second = pixels.second;
    const bool previous_first = pixels.previous_first;
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    const std::size_t step = hn::Lanes(d), count = 4 * std::size_t(pixels.count); // a multiple of 4, or 1 (scalar)
    auto fragment = [&](std::size_t at) {
        V16 value = hn::PromoteTo(d, hn::LoadU(d8, first + at));
        if constexpr (modulate) {
            const V16 other = hn::PromoteTo(d, hn::LoadU(d8, second + at));
            value = previous_first ? combine_vector<model, CombineFunction::Modulate>(d, value, other, other, 0)
                                   : combine_vector<model, CombineFunction::Modulate>(d, other, value, other, 0);
        }
        return value;
    };
    std::size_t at = 0;
    if (pixels.levels) {
        std::uint8_t* const destination = pixels.destination;
        std::uint16_t levels[HWY_MAX_BYTES / 2 + 4];
        for (std::size_t k = 0; k < std::size(levels); ++k) levels[k] = pixels.levels[k % 4];
        // A channel the format does not store (no levels) keeps its byte: the store skips it.
        std::uint8_t written[HWY_MAX_BYTES / 2 + 4];
        for (std::size_t k = 0; k < std::size(written); ++k) written[k] = pixels.levels[k % 4] ? 0xFF : 0;
        const V16 whole_pixels = hn::LoadU(d, levels); // every vector's, when `step` is a multiple of 4
        const auto whole_written = hn::MaskFromVec(hn::LoadU(d8, written));
        for (; at + step <= count; at += step) {
            const V16 max = step % 4 == 0 ? whole_pixels : hn::LoadU(d, levels + at % 4);
            V16 code = divide_255<model == RoundingModel::Truncate ? RoundingModel::Truncate : RoundingModel::Exact>(
                d, hn::Mul(fragment(at), max));
            if constexpr (blend == FusedBlend::Add)
                code = hn::Min(max, hn::Add(hn::PromoteTo(d, hn::LoadU(d8, destination + at)), code));
            hn::BlendedStore(to_bytes(d8, code), step % 4 == 0 ? whole_written : hn::MaskFromVec(hn::LoadU(d8, written + at % 4)),
                             d8, destination + at);
        }
    } else if (pixels.words) {
        std::uint16_t* const words = pixels.words;
        for (; at + step <= count; at += step) {
            const V16 code = hn::Mul(fragment(at), hn::Set(d, 257));
            hn::StoreU(blend == FusedBlend::Add ? hn::SaturatedAdd(hn::LoadU(d, words + at), code) : code, d, words + at);
        }
    } else {
        float* const floats = pixels.floats;
        HWY_ALIGN std::uint16_t lanes[HWY_MAX_BYTES / 2];
        for (; at + step <= count; at += step) {
            hn::Store(fragment(at), d, lanes);
            store_codes_as_floats<blend == FusedBlend::Add>(lanes, step, floats + at);
        }
    }
    return at / 4;
}

// A fused pass (lane_kernels.hpp): unit 0's texel, times unit 1's as MODULATE forms it,
// blended onto the framebuffer's bytes, whole vectors of pixels at a time.
template <RoundingModel model, bool modulate, FusedBlend blend> std::size_t fused_span(const FusedPixels& pixels) {
    // Locals, not the struct's fields: the byte stores below may alias the struct.
    const std::uint8_t* const first = pixels.first;
    const std::uint8_t* const second = pixels.second;
    std::uint8_t* const destination = pixels.destination;
    const unsigned writes = pixels.writes;
    const bool luminance = pixels.luminance, previous_first = pixels.previous_first;
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    using V8 = hn::Vec<decltype(d8)>;
    const std::size_t step = hn::Lanes(d), count = std::size_t(pixels.count);
    const bool partial = luminance || writes != 15;
    std::size_t i = 0;
    if constexpr (blend != FusedBlend::Over) {
        if (pixels.levels || pixels.words || pixels.floats) return fused_codes<model, modulate, blend>(pixels);
    }
    if constexpr (!modulate && blend == FusedBlend::Add) {
        if (!partial) {
            // Whole codes added, saturating at 255: the bytes as they are.
            const hn::ScalableTag<std::uint8_t> bytes;
            const std::size_t byte_step = hn::Lanes(bytes); // a multiple of 4, or 1 (scalar)
            std::size_t at = 0;
            for (; at + byte_step <= 4 * count; at += byte_step)
                hn::StoreU(hn::SaturatedAdd(hn::LoadU(bytes, first + at), hn::LoadU(bytes, destination + at)),
                           bytes, destination + at);
            return at / 4;
        }
    }
    const V16 c255 = hn::Set(d, 255);
    if constexpr (blend != FusedBlend::Over) {
        if (!luminance || step >= 8) {
            // Every channel alike (no alpha read across the pixel): the bytes in order, no
            // transpose; `step` bytes a vector, a multiple of 4 or 1 (scalar). A channel the
            // format does not store keeps its byte: kept[k] is 0xFF where byte k is written.
            // Luminance copies each pixel's red result into its green and blue lanes (a byte
            // shuffle inside 128-bit blocks, so vectors of two pixels or more).
            std::uint8_t kept[HWY_MAX_BYTES + 4];
            for (std::size_t k = 0; k < sizeof kept; ++k) kept[k] = (writes >> (k % 4)) & 1u ? 0xFF : 0;
            std::size_t at = 0;
            for (; at + step <= 4 * count; at += step) {
                V16 value = hn::PromoteTo(d, hn::LoadU(d8, first + at));
                if constexpr (modulate) {
                    const V16 other = hn::PromoteTo(d, hn::LoadU(d8, second + at));
                    value = previous_first ? combine_vector<model, CombineFunction::Modulate>(d, value, other, other, 0)
                                           : combine_vector<model, CombineFunction::Modulate>(d, other, value, other, 0);
                }
                if constexpr (blend == FusedBlend::Add) // to_bytes saturates the sum at 255
                    value = hn::Add(value, hn::PromoteTo(d, hn::LoadU(d8, destination + at)));
                if (luminance) value = red_to_green_blue(d, value);
                V8 bytes = to_bytes(d8, value);
                if (partial)
                    bytes = hn::IfThenElse(hn::MaskFromVec(hn::LoadU(d8, kept + at % 4)), bytes, hn::LoadU(d8, destination + at));
                hn::StoreU(bytes, d8, destination + at);
            }
            return at / 4;
        }
    }
    for (; i + step <= count; i += step) {
        V8 t[4];
        hn::LoadInterleaved4(d8, first + 4 * i, t[0], t[1], t[2], t[3]);
        V16 source[4];
        for (int c = 0; c < 4; ++c) source[c] = hn::PromoteTo(d, t[c]);
        if constexpr (modulate) {
            V8 o[4];
            hn::LoadInterleaved4(d8, second + 4 * i, o[0], o[1], o[2], o[3]);
            for (int c = 0; c < 4; ++c) {
                const V16 other = hn::PromoteTo(d, o[c]);
                source[c] = previous_first
                                ? combine_vector<model, CombineFunction::Modulate>(d, source[c], other, other, 0)
                                : combine_vector<model, CombineFunction::Modulate>(d, other, source[c], other, 0);
            }
        }
        V8 stored[4];
        if (blend != FusedBlend::None || partial)
            hn::LoadInterleaved4(d8, destination + 4 * i, stored[0], stored[1], stored[2], stored[3]);
        V16 result[4];
        for (int c = 0; c < 4; ++c) {
            if constexpr (blend == FusedBlend::None) {
                result[c] = source[c];
            } else if constexpr (blend == FusedBlend::Add) {
                result[c] = hn::Min(hn::Add(source[c], hn::PromoteTo(d, stored[c])), c255);
            } else {
                const V16 x = hn::Add(hn::Mul(source[c], source[3]), hn::Mul(hn::PromoteTo(d, stored[c]), hn::Sub(c255, source[3])));
                result[c] = divide_255<model == RoundingModel::Truncate ? RoundingModel::Truncate : RoundingModel::Exact>(d, x);
            }
        }
        if (luminance) result[1] = result[2] = result[0];
        V8 out[4];
        for (int c = 0; c < 4; ++c) out[c] = (writes & (1u << c)) ? to_bytes(d8, result[c]) : stored[c];
        hn::StoreInterleaved4(out[0], out[1], out[2], out[3], d8, destination + 4 * i);
    }
    return i;
}

#if HWY_TARGET != HWY_SCALAR
HWY_INLINE V16 alpha_to_every_lane(D16 d, V16 value) {
    const hn::Repartition<std::uint8_t, D16> bytes;
    static constexpr std::uint8_t to_alpha[16] = {6, 7, 6, 7, 6, 7, 6, 7, 14, 15, 14, 15, 14, 15, 14, 15};
    return hn::BitCast(d, hn::TableLookupBytes(hn::BitCast(bytes, value), hn::LoadDup128(bytes, to_alpha)));
}

// A fused pass whose unit 1 is a FusedUnit, the lanes in the pixels' order (vectors of whole
// pixels: the one-lane instruction set leaves every pixel to the caller).
template <RoundingModel model, CombineFunction function, FusedBlend blend>
std::size_t fused_unit_span(const FusedPixels& pixels) {
    const std::uint8_t* const first = pixels.first;
    const std::uint8_t* const second = pixels.second;
    std::uint8_t* const destination = pixels.destination;
    const FusedUnit unit = *pixels.unit;
    const bool luminance = pixels.luminance;
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    const std::size_t step = hn::Lanes(d), count = 4 * std::size_t(pixels.count);
    if (step < 8) return 0;
    auto per_pixel = [&](const std::uint16_t (&values)[4]) {
        const std::uint16_t twice[8] = {values[0], values[1], values[2], values[3], values[0], values[1], values[2], values[3]};
        return hn::LoadDup128(d, twice);
    };
    const std::uint16_t alpha_lane[4] = {0, 0, 0, 0xFFFF};
    const auto alpha = hn::MaskFromVec(per_pixel(alpha_lane));
    std::uint16_t written[4];
    for (int c = 0; c < 4; ++c) written[c] = (pixels.writes >> c) & 1u ? 0xFFFF : 0;
    const auto kept = hn::MaskFromVec(hn::Not(per_pixel(written)));
    const bool partial = pixels.writes != 15;
    V16 constant[3], complement[3];
    for (int k = 0; k < 3; ++k) {
        constant[k] = per_pixel(unit.constant[k]);
        complement[k] = per_pixel(unit.complement[k]);
    }
    const bool alpha_differs = function == CombineFunction::Dot3Rgb ||
                               (function != CombineFunction::Dot3Rgba &&
                                (unit.alpha_function != function || unit.alpha_shift != unit.rgb_shift));
    const int used = function == CombineFunction::Interpolate || unit.alpha_function == CombineFunction::Interpolate ? 3
                     : function == CombineFunction::Replace && unit.alpha_function == CombineFunction::Replace ? 1
                                                                                                               : 2;
    const V16 c255 = hn::Set(d, 255);
    // A general blend's patterns.
    const FusedFactors factors = pixels.factors ? *pixels.factors : FusedFactors{};
    const V16 factor_constant[2] = {per_pixel(factors.constant[0]), per_pixel(factors.constant[1])};
    const V16 factor_complement[2] = {per_pixel(factors.complement[0]), per_pixel(factors.complement[1])};
    std::uint16_t absent_lanes[4], absent_value[4] = {0, 0, 0, 255};
    bool some_absent = false;
    for (int c = 0; c < 4; ++c) {
        absent_lanes[c] = factors.absent[c] ? 0xFFFF : 0;
        some_absent = some_absent || factors.absent[c];
    }
    const auto absent = hn::MaskFromVec(per_pixel(absent_lanes));
    const bool reads_alpha_across = factors.broadcast_alpha[0] || factors.broadcast_alpha[1] ||
                                    factors.colour_source[0] == 4 || factors.colour_source[1] == 4;
    const V16 absent_values = per_pixel(absent_value);
    // `K` vectors at lane `at`: what the loop decides per unit, argument and factor it decides
    // once for all of them.
    auto run = [&](auto K_constant, std::size_t at) {
        constexpr std::size_t K = decltype(K_constant)::value;
        V16 sources[2][K];
        for (std::size_t k = 0; k < K; ++k) {
            sources[0][k] = hn::PromoteTo(d, hn::LoadU(d8, first + at + k * step));
            sources[1][k] = second ? hn::PromoteTo(d, hn::LoadU(d8, second + at + k * step)) : sources[0][k];
        }
        V16 a[3][K];
        for (int j = 0; j < 3; ++j) {
            if (j >= used) {
                for (std::size_t k = 0; k < K; ++k) a[j][k] = a[0][k];
                continue;
            }
            const int colour = unit.colour_source[j], alpha_source = unit.alpha_source[j];
            // Chosen by value, not by indexing `sources` with the source: an index that is not
            // a constant would keep the sources in memory rather than in registers.
            auto source = [&](int which, std::size_t k) {
                return which == 0 ? sources[0][k] : which == 1 ? sources[1][k] : constant[j];
            };
            for (std::size_t k = 0; k < K; ++k) a[j][k] = source(colour, k);
            if (alpha_source != colour)
                for (std::size_t k = 0; k < K; ++k) a[j][k] = hn::IfThenElse(alpha, source(alpha_source, k), a[j][k]);
            for (std::size_t k = 0; k < K; ++k) a[j][k] = hn::Xor(a[j][k], complement[j]);
        }
        V16 value[K];
        auto rgb_half = [&](int shift) { // called with a literal 0 for the common scale, its shifts folded away
            for (std::size_t k = 0; k < K; ++k) {
                if constexpr (function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba)
                    value[k] = dot3_in_order<model>(d, a[0][k], a[1][k], shift, alpha);
                else
                    value[k] = combine_vector<model, function>(d, a[0][k], a[1][k], a[2][k], shift);
            }
        };
        if (unit.rgb_shift == 0) rgb_half(0);
        else rgb_half(unit.rgb_shift);
        if (alpha_differs) {
            V16 alpha_value[K];
            auto alpha_half = [&](auto function_constant) {
                for (std::size_t k = 0; k < K; ++k)
                    alpha_value[k] = combine_vector<model, decltype(function_constant)::value>(d, a[0][k], a[1][k], a[2][k],
                                                                                               unit.alpha_shift);
            };
            switch (unit.alpha_function) {
            case CombineFunction::Replace: alpha_half(std::integral_constant<CombineFunction, CombineFunction::Replace>{}); break;
            case CombineFunction::Add: alpha_half(std::integral_constant<CombineFunction, CombineFunction::Add>{}); break;
            case CombineFunction::AddSigned: alpha_half(std::integral_constant<CombineFunction, CombineFunction::AddSigned>{}); break;
            case CombineFunction::Subtract: alpha_half(std::integral_constant<CombineFunction, CombineFunction::Subtract>{}); break;
            case CombineFunction::Interpolate:
                alpha_half(std::integral_constant<CombineFunction, CombineFunction::Interpolate>{});
                break;
            default: alpha_half(std::integral_constant<CombineFunction, CombineFunction::Modulate>{}); break;
            }
            for (std::size_t k = 0; k < K; ++k) value[k] = hn::IfThenElse(alpha, alpha_value[k], value[k]);
        }
        const bool reads = blend != FusedBlend::None || partial;
        V16 stored[K];
        for (std::size_t k = 0; k < K; ++k) stored[k] = reads ? hn::PromoteTo(d, hn::LoadU(d8, destination + at + k * step)) : value[k];
        if constexpr (blend == FusedBlend::General) {
            V16 framebuffer[K], source_alpha[K], destination_alpha[K];
            for (std::size_t k = 0; k < K; ++k) {
                framebuffer[k] = some_absent ? hn::IfThenElse(absent, absent_values, stored[k]) : stored[k];
                source_alpha[k] = destination_alpha[k] = framebuffer[k];
            }
            if (reads_alpha_across) // a factor reads a pixel's alpha in its colour lanes
                for (std::size_t k = 0; k < K; ++k) {
                    source_alpha[k] = alpha_to_every_lane(d, value[k]);
                    destination_alpha[k] = alpha_to_every_lane(d, framebuffer[k]);
                }
            auto base = [&](int f, int source, bool broadcast, V16 (&out)[K]) {
                for (std::size_t k = 0; k < K; ++k) {
                    switch (source) {
                    case 1: out[k] = broadcast ? source_alpha[k] : value[k]; break;
                    case 2: out[k] = broadcast ? destination_alpha[k] : framebuffer[k]; break;
                    case 3: out[k] = factor_constant[f]; break;
                    case 4: out[k] = hn::Min(source_alpha[k], hn::Sub(c255, destination_alpha[k])); break;
                    default: out[k] = hn::Zero(d); break;
                    }
                }
            };
            V16 factor[2][K];
            for (int f = 0; f < 2; ++f) {
                base(f, factors.colour_source[f], factors.broadcast_alpha[f], factor[f]);
                if (factors.colour_source[f] != factors.alpha_source[f] || factors.broadcast_alpha[f]) {
                    V16 alpha_factor[K];
                    base(f, factors.alpha_source[f], false, alpha_factor);
                    for (std::size_t k = 0; k < K; ++k) factor[f][k] = hn::IfThenElse(alpha, alpha_factor[k], factor[f][k]);
                }
                for (std::size_t k = 0; k < K; ++k) factor[f][k] = hn::Xor(factor[f][k], factor_complement[f]);
            }
            auto apply = [&](BlendEquation equation, V16 (&out)[K]) {
                switch (equation) {
                case BlendEquation::Min:
                    for (std::size_t k = 0; k < K; ++k) out[k] = hn::Min(value[k], framebuffer[k]);
                    break;
                case BlendEquation::Max:
                    for (std::size_t k = 0; k < K; ++k) out[k] = hn::Max(value[k], framebuffer[k]);
                    break;
                default:
                    for (std::size_t k = 0; k < K; ++k)
                        out[k] = blend_vector<model>(d, equation, value[k], factor[0][k], framebuffer[k], factor[1][k]);
                    break;
                }
            };
            V16 blended[K];
            apply(factors.equation[0], blended);
            if (factors.equation[1] != factors.equation[0]) {
                V16 alpha_blended[K];
                apply(factors.equation[1], alpha_blended);
                for (std::size_t k = 0; k < K; ++k) blended[k] = hn::IfThenElse(alpha, alpha_blended[k], blended[k]);
            }
            for (std::size_t k = 0; k < K; ++k) value[k] = blended[k];
        } else if constexpr (blend == FusedBlend::Add) {
            for (std::size_t k = 0; k < K; ++k) value[k] = hn::Min(hn::Add(value[k], stored[k]), c255);
        } else if constexpr (blend == FusedBlend::Over) {
            for (std::size_t k = 0; k < K; ++k) {
                const V16 source_alpha = alpha_to_every_lane(d, value[k]);
                const V16 x = hn::Add(hn::Mul(value[k], source_alpha), hn::Mul(stored[k], hn::Sub(c255, source_alpha)));
                value[k] = divide_255<model == RoundingModel::Truncate ? RoundingModel::Truncate : RoundingModel::Exact>(d, x);
            }
        }
        for (std::size_t k = 0; k < K; ++k) {
            if (luminance) value[k] = red_to_green_blue(d, value[k]);
            if (partial) value[k] = hn::IfThenElse(kept, stored[k], value[k]);
            hn::StoreU(to_bytes(d8, value[k]), d8, destination + at + k * step);
        }
    };
    std::size_t at = 0;
    for (; at + 4 * step <= count; at += 4 * step) run(std::integral_constant<std::size_t, 4>{}, at);
    for (; at + step <= count; at += step) run(std::integral_constant<std::size_t, 1>{}, at);
    return at / 4;
}

template <RoundingModel model, FusedBlend blend> std::size_t fused_unit_function(const FusedPixels& pixels) {
    switch (pixels.unit->rgb_function) {
    case CombineFunction::Replace: return fused_unit_span<model, CombineFunction::Replace, blend>(pixels);
    case CombineFunction::Add: return fused_unit_span<model, CombineFunction::Add, blend>(pixels);
    case CombineFunction::AddSigned: return fused_unit_span<model, CombineFunction::AddSigned, blend>(pixels);
    case CombineFunction::Subtract: return fused_unit_span<model, CombineFunction::Subtract, blend>(pixels);
    case CombineFunction::Interpolate: return fused_unit_span<model, CombineFunction::Interpolate, blend>(pixels);
    case CombineFunction::Dot3Rgb: return fused_unit_span<model, CombineFunction::Dot3Rgb, blend>(pixels);
    case CombineFunction::Dot3Rgba: return fused_unit_span<model, CombineFunction::Dot3Rgba, blend>(pixels);
    case CombineFunction::Modulate: break;
    }
    return fused_unit_span<model, CombineFunction::Modulate, blend>(pixels);
}

template <RoundingModel model> std::size_t fused_unit(FusedBlend blend, const FusedPixels& pixels) {
    switch (blend) {
    case FusedBlend::General: return fused_unit_function<model, FusedBlend::General>(pixels);
    case FusedBlend::Add: return fused_unit_function<model, FusedBlend::Add>(pixels);
    case FusedBlend::Over: return fused_unit_function<model, FusedBlend::Over>(pixels);
    case FusedBlend::None: break;
    }
    return fused_unit_function<model, FusedBlend::None>(pixels);
}
#else
template <RoundingModel model> std::size_t fused_unit(FusedBlend, const FusedPixels&) { return 0; }
#endif

template <RoundingModel model, bool modulate> std::size_t fused_blend(FusedBlend blend, const FusedPixels& pixels) {
    switch (blend) {
    case FusedBlend::Add: return fused_span<model, modulate, FusedBlend::Add>(pixels);
    case FusedBlend::Over: return fused_span<model, modulate, FusedBlend::Over>(pixels);
    case FusedBlend::General: return 0; // only with a FusedUnit (fused_unit)
    case FusedBlend::None: break;
    }
    return fused_span<model, modulate, FusedBlend::None>(pixels);
}

template <RoundingModel model> std::size_t fused_model(FusedBlend blend, const FusedPixels& pixels) {
    if (pixels.unit) return fused_unit<model>(blend, pixels);
    return pixels.second ? fused_blend<model, true>(blend, pixels) : fused_blend<model, false>(blend, pixels);
}

int FusedPass(RoundingModel model, FusedBlend blend, const FusedPixels& pixels) {
    switch (model) {
    case RoundingModel::Truncate: return int(fused_model<RoundingModel::Truncate>(blend, pixels));
    case RoundingModel::Swrast: return int(fused_model<RoundingModel::Swrast>(blend, pixels));
    default: return int(fused_model<RoundingModel::Exact>(blend, pixels));
    }
}

// Stores channel c of `sources[c]` into the interleaved pixels where bit c of `channels` is
// set and the lane is alive (alive null: every lane); the other values stay as they were.
void StoreRgba16Masked(const std::uint16_t* const (&sources)[4], std::uint16_t* pixels, int count,
                       unsigned channels, const std::uint8_t* alive) {
    const D16 d;
    const hn::Rebind<std::uint8_t, D16> d8;
    const std::size_t step = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + step <= std::size_t(count); i += step) {
        V16 stored[4];
        hn::LoadInterleaved4(d, pixels + 4 * i, stored[0], stored[1], stored[2], stored[3]);
        const auto live = alive ? hn::Ne(hn::PromoteTo(d, hn::LoadU(d8, alive + i)), hn::Zero(d)) : hn::Eq(hn::Zero(d), hn::Zero(d));
        for (int channel = 0; channel < 4; ++channel)
            if (channels & (1u << channel))
                stored[channel] = hn::IfThenElse(live, hn::LoadU(d, sources[channel] + i), stored[channel]);
        hn::StoreInterleaved4(stored[0], stored[1], stored[2], stored[3], d, pixels + 4 * i);
    }
    for (; i < std::size_t(count); ++i) {
        if (alive && !alive[i]) continue;
        for (std::size_t channel = 0; channel < 4; ++channel)
            if (channels & (1u << channel)) pixels[4 * i + channel] = sources[channel][i];
    }
}

} // namespace passplan::runtime::lanes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace passplan::runtime::lanes {

HWY_EXPORT(Combine);
HWY_EXPORT(Dot3);
HWY_EXPORT(Complement);
HWY_EXPORT(BlendChannel);
HWY_EXPORT(StoreFrom8);
HWY_EXPORT(BlendInteger);
HWY_EXPORT(WidenRgba8);
HWY_EXPORT(DeinterleaveRgba16);
HWY_EXPORT(InterleaveRgba16);
HWY_EXPORT(StoreRgba16Masked);
HWY_EXPORT(NarrowRgba8);
HWY_EXPORT(StoreRgba8Masked);
HWY_EXPORT(FusedPass);

KernelTable chosen_kernel_table() {
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    const auto index = hwy::GetChosenTarget().GetIndex();
    return KernelTable{HWY_DISPATCH_TABLE(Combine)[index],         HWY_DISPATCH_TABLE(Dot3)[index],
                       HWY_DISPATCH_TABLE(Complement)[index],      HWY_DISPATCH_TABLE(BlendChannel)[index],
                       HWY_DISPATCH_TABLE(StoreFrom8)[index],      HWY_DISPATCH_TABLE(BlendInteger)[index],
                       HWY_DISPATCH_TABLE(WidenRgba8)[index],      HWY_DISPATCH_TABLE(DeinterleaveRgba16)[index],
                       HWY_DISPATCH_TABLE(InterleaveRgba16)[index],  HWY_DISPATCH_TABLE(StoreRgba16Masked)[index],
                       HWY_DISPATCH_TABLE(NarrowRgba8)[index],       HWY_DISPATCH_TABLE(FusedPass)[index],
                       HWY_DISPATCH_TABLE(StoreRgba8Masked)[index]};
}

std::string instruction_set() {
    // Better targets have lower bits: the list starts with the best one this machine runs.
    const auto targets = hwy::SupportedAndGeneratedTargets();
    return targets.empty() ? "scalar" : hwy::TargetName(targets.front());
}

std::vector<std::string> instruction_sets() {
    std::vector<std::string> names;
    for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) names.push_back(hwy::TargetName(target));
    return names;
}

void use_instruction_set(int index) {
    hwy::SetSupportedTargetsForTest(0);
    const auto targets = hwy::SupportedAndGeneratedTargets();
    if (index >= 0 && std::size_t(index) < targets.size()) hwy::SetSupportedTargetsForTest(targets[std::size_t(index)]);
    kernel_table() = chosen_kernel_table();
}

} // namespace passplan::runtime::lanes
#endif
