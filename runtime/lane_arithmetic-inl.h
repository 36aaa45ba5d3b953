// The vector arithmetic the SIMD kernels share (lane_kernels.cpp, register_kernels.cpp): one
// unit's combine function on 16-bit lanes under each integer rounding model, the division
// by 255 each model rounds, and codes to bytes. Each file that includes it is compiled once
// per instruction set (Highway's foreach_target), so this header is too: the guard below
// toggles with HWY_TARGET_TOGGLE, as Highway's own -inl.h headers do.

#if defined(PASSPLAN_RUNTIME_LANE_ARITHMETIC_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PASSPLAN_RUNTIME_LANE_ARITHMETIC_INL_H_
#undef PASSPLAN_RUNTIME_LANE_ARITHMETIC_INL_H_
#else
#define PASSPLAN_RUNTIME_LANE_ARITHMETIC_INL_H_
#endif

#include <hwy/highway.h>

#include "compiler/gl_enums.hpp"

#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace passplan::runtime::lanes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D16 = hn::ScalableTag<std::uint16_t>;
using V16 = hn::Vec<D16>;
using DI16 = hn::ScalableTag<std::int16_t>;

// round(x/255) or floor(x/255) for x ≤ 65025: (x + b + ((x + b) >> 8)) >> 8, b = 128 or 1.
template <RoundingModel model> HWY_INLINE V16 divide_255(D16 d, V16 x) {
    const V16 biased = hn::Add(x, hn::Set(d, model == RoundingModel::Truncate ? 1 : 128));
    return hn::ShiftRight<8>(hn::Add(biased, hn::ShiftRight<8>(biased)));
}

// min(x·2^shift, 255²) for x ≤ 255²: x·2^shift wraps in 16 bits exactly when it exceeds the limit.
HWY_INLINE V16 scale_product(D16 d, V16 x, int shift) {
    if (shift == 0) return x;
    const V16 one = hn::Set(d, std::uint16_t(255 * 255));
    return hn::IfThenElse(hn::Gt(x, hn::Set(d, std::uint16_t((255 * 255) >> shift))), one, hn::ShiftLeftSame(x, shift));
}

// The old software rasterisers' product (a·(b + 1)) >> 8.
HWY_INLINE V16 swrast_product(D16 d, V16 a, V16 b) { return hn::ShiftRight<8>(hn::Mul(a, hn::Add(b, hn::Set(d, 1)))); }

template <RoundingModel model, CombineFunction function>
HWY_INLINE V16 combine_vector(D16 d, V16 a0, V16 a1, V16 a2, int shift) {
    const V16 max = hn::Set(d, 255);
    constexpr bool swrast = model == RoundingModel::Swrast;
    if constexpr (function == CombineFunction::Replace) {
        return hn::Min(hn::ShiftLeftSame(a0, shift), max);
    } else if constexpr (function == CombineFunction::Modulate) {
        if constexpr (swrast) return hn::Min(hn::ShiftLeftSame(swrast_product(d, a0, a1), shift), max);
        return divide_255<model>(d, scale_product(d, hn::Mul(a0, a1), shift));
    } else if constexpr (function == CombineFunction::Add) {
        return hn::Min(hn::ShiftLeftSame(hn::Add(a0, a1), shift), max);
    } else if constexpr (function == CombineFunction::Subtract) {
        return hn::Min(hn::ShiftLeftSame(hn::SaturatedSub(a0, a1), shift), max);
    } else if constexpr (function == CombineFunction::AddSigned) {
        // (2(a0 + a1) − 255)·2^shift halved: rounded half up by exact, floored by the others.
        const DI16 di;
        const auto twice = hn::ShiftLeftSame(
            hn::Sub(hn::BitCast(di, hn::ShiftLeft<1>(hn::Add(a0, a1))), hn::Set(di, 255)), shift);
        const auto rounded = model == RoundingModel::Exact ? hn::ShiftRight<1>(hn::Add(twice, hn::Set(di, 1)))
                                                           : hn::ShiftRight<1>(twice);
        return hn::BitCast(d, hn::Min(hn::Max(rounded, hn::Zero(di)), hn::Set(di, 255)));
    } else { // Interpolate: a0·a2 + a1·(1 − a2)
        const V16 inverse = hn::Sub(max, a2);
        if constexpr (swrast)
            return hn::Min(hn::ShiftLeftSame(hn::Add(swrast_product(d, a0, a2), swrast_product(d, a1, inverse)), shift),
                           max);
        return divide_255<model>(d, scale_product(d, hn::Add(hn::Mul(a0, a2), hn::Mul(a1, inverse)), shift));
    }
}

// Codes ≤ 255 as bytes (Highway 1.0 demotes signed 16-bit lanes to bytes, saturating).
template <class D8> HWY_INLINE hn::Vec<D8> to_bytes(D8 d8, V16 codes) { return hn::DemoteTo(d8, hn::BitCast(DI16(), codes)); }

// DOT3's last step in 32-bit lanes, as CombineArithmetic<model>::dot3_channels: the sum N of
// the three signed products (swrast: of each product shifted by 8) times the scale, clamped
// to [0, 255²] and rounded or floored over 255 (swrast: clamped to [0, 255]).
template <RoundingModel model, class D32> HWY_INLINE hn::Vec<D32> dot3_finish(D32 d32, hn::Vec<D32> sum, int shift) {
    if constexpr (model == RoundingModel::Swrast) {
        return hn::Min(hn::Max(hn::ShiftLeftSame(sum, shift), hn::Zero(d32)), hn::Set(d32, 255));
    } else {
        const auto clamped = hn::Min(hn::ShiftLeftSame(hn::Max(sum, hn::Zero(d32)), shift), hn::Set(d32, 255 * 255));
        const auto biased = hn::Add(clamped, hn::Set(d32, model == RoundingModel::Truncate ? 1 : 128));
        return hn::ShiftRight<8>(hn::Add(biased, hn::ShiftRight<8>(biased)));
    }
}

// DOT3 of three channel pairs in 32-bit lanes: N = Σ(2a0 − 255)(2a1 − 255), then dot3_finish.
template <RoundingModel model, class D32>
HWY_INLINE hn::Vec<D32> dot3_vector(D32 d32, const hn::Vec<D32> (&first)[3], const hn::Vec<D32> (&second)[3], int shift) {
    const auto c255 = hn::Set(d32, 255);
    auto signed_term = [&](hn::Vec<D32> value) { return hn::Sub(hn::ShiftLeft<1>(value), c255); };
    auto sum = hn::Zero(d32);
    for (int channel = 0; channel < 3; ++channel) {
        const auto product = hn::Mul(signed_term(first[channel]), signed_term(second[channel]));
        sum = hn::Add(sum, model == RoundingModel::Swrast ? hn::ShiftRight<8>(product) : product);
    }
    return dot3_finish<model>(d32, sum, shift);
}

// The 8-bit blender of BlendArithmetic<model> without dithering, as blend_span (lane_kernels.cpp).
template <RoundingModel model>
HWY_INLINE V16 blend_vector(D16 d, BlendEquation equation, V16 s, V16 S, V16 destination, V16 D) {
    constexpr bool rounds_each_product = model == RoundingModel::Swrast;
    if (equation == BlendEquation::Min) return hn::Min(s, destination);
    if (equation == BlendEquation::Max) return hn::Max(s, destination);
    auto term = [&](V16 value, V16 factor) {
        if constexpr (rounds_each_product) return swrast_product(d, value, factor);
        else return hn::Mul(value, factor);
    };
    const V16 source_term = term(s, S), destination_term = term(destination, D);
    V16 combined;
    if (equation == BlendEquation::Add)
        combined = hn::Min(hn::SaturatedAdd(source_term, destination_term), hn::Set(d, rounds_each_product ? 255 : 255 * 255));
    else if (equation == BlendEquation::Subtract)
        combined = hn::SaturatedSub(source_term, destination_term);
    else
        combined = hn::SaturatedSub(destination_term, source_term);
    if constexpr (rounds_each_product) return combined;
    else return divide_255<model>(d, combined);
}

#if HWY_TARGET != HWY_SCALAR
// DOT3 of each pixel's r, g, b in every lane of the pixel (lanes in the pixels' order): the
// signed terms' products summed in pairs into 32-bit lanes (alpha's zeroed), each 32-bit lane
// added to its neighbour, finished as dot3_finish and copied into both 16-bit halves.
template <RoundingModel model> HWY_INLINE V16 dot3_in_order(D16 d, V16 a0, V16 a1, int shift, hn::Mask<D16> alpha) {
    const hn::Repartition<std::int32_t, D16> d32;
    auto signed_term = [&](V16 v) { return hn::Sub(hn::BitCast(DI16(), hn::ShiftLeft<1>(v)), hn::Set(DI16(), 255)); };
    const auto first = signed_term(a0), second = signed_term(a1);
    const auto colour = hn::BitCast(DI16(), hn::IfThenZeroElse(alpha, hn::Set(d, 0xFFFF)));
    auto unused = hn::Zero(d32);
    hn::Vec<decltype(d32)> pairs;
    if constexpr (model == RoundingModel::Swrast) {
        // Each product shifted by 8 first: (high << 8) | (low >> 8) of the 32-bit product.
        const V16 low = hn::BitCast(d, hn::Mul(first, second));
        const V16 high = hn::BitCast(d, hn::MulHigh(first, second));
        const auto shifted = hn::BitCast(DI16(), hn::Or(hn::ShiftLeft<8>(high), hn::ShiftRight<8>(low)));
        pairs = hn::ReorderWidenMulAccumulate(d32, hn::And(shifted, colour), hn::Set(DI16(), 1), hn::Zero(d32), unused);
    } else {
        pairs = hn::ReorderWidenMulAccumulate(d32, first, hn::And(second, colour), hn::Zero(d32), unused);
    }
    // x86 sums each pair of products into one lane; other targets (Highway's EMU128 for one)
    // leave the odd products in the second accumulator, which RearrangeToOddPlusEven adds back.
    pairs = hn::RearrangeToOddPlusEven(pairs, unused);
    const auto result = dot3_finish<model>(d32, hn::Add(pairs, hn::Shuffle2301(pairs)), shift);
    return hn::BitCast(d, hn::Or(result, hn::ShiftLeft<16>(result)));
}

#endif

// v/255 in double for codes v of 0 to 255, as the division rounds it. Where the instruction set
// has fused multiply-add this is v·h + v·l, with h + l equal to 1/255 to 106 bits, rounded once:
// it equals the quotient for each of the 256 codes (a property of these two constants, worked
// out exactly when they were chosen), at a fraction of a division's cost. Elsewhere it is the
// division. tests/runtime/fast_paths_test.cpp checks the stored floats of every code and of
// every sum of two codes on every instruction set.
template <class D> HWY_INLINE hn::Vec<D> codes_over_255(D dd, hn::Vec<D> v) {
#if HWY_NATIVE_FMA
    const auto high = hn::Set(dd, 0x1.0101010101010p-8), low = hn::Set(dd, 0x1.0101010101010p-64);
    return hn::MulAdd(v, high, hn::Mul(v, low));
#else
    return hn::Div(v, hn::Set(dd, 255.0));
#endif
}

// 8-bit codes into a float32 framebuffer: each of `count` aligned lanes (a whole number of
// double vectors) as v/255, or with `add` clamp(v/255 + clamp(f, 0, 1), 0, 1) over the float f
// stored there, in double and rounded to float once, as blend_float and convert_float
// (blend.cpp) compute them.
template <bool add> HWY_INLINE void store_codes_as_floats(const std::uint16_t* codes, std::size_t count, float* floats) {
    const hn::ScalableTag<double> dd;
    const hn::Rebind<float, decltype(dd)> df;
    const hn::Rebind<std::int32_t, decltype(dd)> di;
    const hn::Rebind<std::uint16_t, decltype(dd)> du;
    const auto zero = hn::Zero(dd), one = hn::Set(dd, 1.0);
    auto clamp = [&](hn::Vec<decltype(dd)> x) {
        return hn::IfThenElse(hn::Lt(x, zero), zero, hn::IfThenElse(hn::Lt(one, x), one, x));
    };
    for (std::size_t j = 0; j < count; j += hn::Lanes(dd)) {
        auto x = codes_over_255(dd, hn::PromoteTo(dd, hn::PromoteTo(di, hn::Load(du, codes + j))));
        if constexpr (add) x = clamp(hn::Add(x, clamp(hn::PromoteTo(dd, hn::LoadU(df, floats + j)))));
        hn::StoreU(hn::DemoteTo(df, x), df, floats + j);
    }
}

} // namespace passplan::runtime::lanes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
