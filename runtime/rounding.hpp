#pragma once
// Rounding models: how each fixed-function unit turns its real result into an 8-bit code.
//
// A model is a compile-time parameter of the arithmetic below, so the executor's span loops
// are instantiated once per model and carry no per-pixel branch on it. docs/precision.md
// ("Rounding models") gives the same formulas in prose; the exhaustive tests in
// tests/runtime/rounding_test.cpp check every one of them against real arithmetic.
//
// Texture-stage functions take 8-bit codes (k = k/255) and the scale as a shift
// (0, 1, 2 for RGB_SCALE 1, 2, 4). Blending of 8-bit values is split into terms
// (value × factor) that an equation combines and `finish` rounds.

#include "compiler/gl_enums.hpp"
#include "runtime/unorm.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace passplan::runtime {

// Calls f(std::integral_constant<RoundingModel, model>{}) for the model chosen at run time.
template <class Function> decltype(auto) with_rounding_model(RoundingModel model, Function&& function) {
    switch (model) {
    case RoundingModel::Llvmpipe:
        return function(std::integral_constant<RoundingModel, RoundingModel::Llvmpipe>{});
    case RoundingModel::Truncate:
        return function(std::integral_constant<RoundingModel, RoundingModel::Truncate>{});
    case RoundingModel::Swrast:
        return function(std::integral_constant<RoundingModel, RoundingModel::Swrast>{});
    case RoundingModel::Softpipe: // its float stages (float_chain.hpp, blend_softpipe) replace these
    case RoundingModel::Exact: break;
    }
    return function(std::integral_constant<RoundingModel, RoundingModel::Exact>{});
}

// llvmpipe's float → unorm8 conversion (lp_build_clamped_float_to_unsigned_norm): the value,
// already clamped to [0,1], is multiplied by 255/256 and added to 2^15 in float, so that the
// float addition rounds value·255 to nearest, ties to even, into the low 8 mantissa bits.
inline std::uint32_t llvmpipe_float_to_unorm8(float value) {
    const float scaled = value * (255.0f / 256.0f);
    const float biased = scaled + 32768.0f;
    std::uint32_t bits = 0;
    std::memcpy(&bits, &biased, sizeof bits);
    return bits & 0xFFu;
}

// ADD_SIGNED as llvmpipe computes it: (a0/255 − 0.5) + a1/255 in float, times the scale,
// clamped, converted as above.
inline std::uint32_t llvmpipe_add_signed(std::uint32_t a0, std::uint32_t a1, int scale_shift) {
    constexpr float inverse_255 = float(1.0 / 255.0);
    float value = (float(a0) * inverse_255 - 0.5f) + float(a1) * inverse_255;
    value *= float(1 << scale_shift);
    value = std::clamp(value, 0.0f, 1.0f);
    return llvmpipe_float_to_unorm8(value);
}

// --- texture stages (GL_COMBINE functions, ES 1.1 Table 3.17) ---------------------------

template <RoundingModel model> struct CombineArithmetic {
    static constexpr bool floors = model == RoundingModel::Truncate;
    static constexpr bool swrast = model == RoundingModel::Swrast;

    // x is the result times 255² (a product of two codes); already clamped to [0, 255²].
    static constexpr std::uint32_t round_product(std::uint32_t x) {
        return floors ? div255_floor(x) : div255_round(x);
    }

    static constexpr std::uint32_t replace(std::uint32_t a0, int shift) {
        return std::min<std::uint32_t>(a0 << shift, 255);
    }

    static constexpr std::uint32_t modulate(std::uint32_t a0, std::uint32_t a1, int shift) {
        if constexpr (swrast) return std::min<std::uint32_t>(swrast_product(a0, a1) << shift, 255);
        return round_product(std::min<std::uint32_t>((a0 * a1) << shift, unorm8_one_squared));
    }

    static constexpr std::uint32_t add(std::uint32_t a0, std::uint32_t a1, int shift) {
        return std::min<std::uint32_t>((a0 + a1) << shift, 255);
    }

    static constexpr std::uint32_t subtract(std::uint32_t a0, std::uint32_t a1, int shift) {
        return a0 > a1 ? std::min<std::uint32_t>((a0 - a1) << shift, 255) : 0;
    }

    // (a0 + a1 − 127.5)·scale. At scale 1 every result is a tie: exact and llvmpipe's float
    // aside, `exact` rounds half up (a0 + a1 − 127), `truncate` and `swrast` floor
    // (a0 + a1 − 128, which is also what 8-bit software rasterisers computed with ½ = 128).
    static std::uint32_t add_signed(std::uint32_t a0, std::uint32_t a1, int shift) {
        if constexpr (model == RoundingModel::Llvmpipe) {
            return llvmpipe_add_signed(a0, a1, shift);
        } else {
            const std::int32_t twice = (2 * std::int32_t(a0 + a1) - 255) * (1 << shift);
            const std::int32_t rounded = (floors || swrast) ? (twice >> 1) : ((twice + 1) >> 1);
            return saturate8(rounded);
        }
    }

    // a0·a2 + a1·(1 − a2).
    static constexpr std::uint32_t interpolate(std::uint32_t a0, std::uint32_t a1, std::uint32_t a2,
                                               int shift) {
        if constexpr (swrast) {
            const std::uint32_t sum = swrast_product(a0, a2) + swrast_product(a1, 255 - a2);
            return std::min<std::uint32_t>(sum << shift, 255);
        }
        const std::uint32_t x = a0 * a2 + a1 * (255 - a2);
        return round_product(std::min<std::uint32_t>(x << shift, unorm8_one_squared));
    }

    // 4·Σ(a0−½)(a1−½) over r, g, b, times the scale: N·scale/255 codes with
    // N = Σ(2a0−255)(2a1−255), which is odd, so no result ties.
    // The same from the three channel pairs directly (the executor's loop).
    static constexpr std::uint32_t dot3_channels(std::int32_t r0, std::int32_t g0, std::int32_t b0, std::int32_t r1,
                                                 std::int32_t g1, std::int32_t b1, int shift) {
        const std::int32_t r = (2 * r0 - 255) * (2 * r1 - 255);
        const std::int32_t g = (2 * g0 - 255) * (2 * g1 - 255);
        const std::int32_t b = (2 * b0 - 255) * (2 * b1 - 255);
        if constexpr (swrast) {
            return saturate8(((r >> 8) + (g >> 8) + (b >> 8)) * (1 << shift));
        } else {
            const std::int32_t sum = r + g + b;
            if (sum <= 0) return 0;
            return round_product(std::min<std::uint32_t>(std::uint32_t(sum) << shift, unorm8_one_squared));
        }
    }

    // Any function but DOT3, chosen at run time.
    static std::uint32_t apply(CombineFunction function, std::uint32_t a0, std::uint32_t a1, std::uint32_t a2,
                               int shift) {
        switch (function) {
        case CombineFunction::Replace: return replace(a0, shift);
        case CombineFunction::Add: return add(a0, a1, shift);
        case CombineFunction::AddSigned: return add_signed(a0, a1, shift);
        case CombineFunction::Subtract: return subtract(a0, a1, shift);
        case CombineFunction::Interpolate: return interpolate(a0, a1, a2, shift);
        default: break;
        }
        return modulate(a0, a1, shift);
    }

    static constexpr std::uint32_t dot3(const std::uint32_t (&a0)[3], const std::uint32_t (&a1)[3],
                                        int shift) {
        if constexpr (swrast) {
            // Each signed product by an arithmetic shift instead of a division by 255.
            std::int32_t sum = 0;
            for (int c = 0; c < 3; ++c)
                sum += ((2 * std::int32_t(a0[c]) - 255) * (2 * std::int32_t(a1[c]) - 255)) >> 8;
            return saturate8(sum * (1 << shift));
        } else {
            std::int32_t sum = 0;
            for (int c = 0; c < 3; ++c)
                sum += (2 * std::int32_t(a0[c]) - 255) * (2 * std::int32_t(a1[c]) - 255);
            if (sum <= 0) return 0;
            return round_product(std::min<std::uint32_t>(std::uint32_t(sum) << shift, unorm8_one_squared));
        }
    }
};

// --- blending in an 8-bit blender -------------------------------------------------------
//
// A term is value × factor at the scale `one`; `add`/`subtract` combine two terms with
// saturation to [0, one]; `finish` turns the combined value into the stored 8-bit code.
// exact and truncate keep the full product (one = 255²) and round once; llvmpipe and swrast
// round every product to 8 bits first (one = 255) and only add.

template <RoundingModel model> struct BlendArithmetic {
    static constexpr bool rounds_each_product =
        model == RoundingModel::Llvmpipe || model == RoundingModel::Swrast;
    static constexpr std::uint32_t one = rounds_each_product ? 255u : unorm8_one_squared;

    static constexpr std::uint32_t term(std::uint32_t value, std::uint32_t factor) {
        if constexpr (model == RoundingModel::Llvmpipe) return mul_norm(value, factor);
        else if constexpr (model == RoundingModel::Swrast) return swrast_product(value, factor);
        else return value * factor;
    }
    // A value by itself (factor 1), for MIN and MAX, which ignore the factors.
    static constexpr std::uint32_t whole(std::uint32_t value) {
        return rounds_each_product ? value : value * 255u;
    }
    static constexpr std::uint32_t add(std::uint32_t first, std::uint32_t second) {
        return std::min<std::uint32_t>(first + second, one);
    }
    static constexpr std::uint32_t subtract(std::uint32_t first, std::uint32_t second) {
        return first > second ? first - second : 0;
    }
    static constexpr std::uint32_t finish(std::uint32_t combined) {
        if constexpr (rounds_each_product) return combined;
        else if constexpr (model == RoundingModel::Truncate) return div255_floor(combined);
        else return div255_round(combined);
    }
    // One channel of the blend without dithering: equation(s·S, d·D) finished, or min / max
    // of the values.
    static constexpr std::uint32_t apply(BlendEquation equation, std::uint32_t s, std::uint32_t S, std::uint32_t d,
                                         std::uint32_t D) {
        switch (equation) {
        case BlendEquation::Min: return std::min(s, d);
        case BlendEquation::Max: return std::max(s, d);
        case BlendEquation::Subtract: return finish(subtract(term(s, S), term(d, D)));
        case BlendEquation::ReverseSubtract: return finish(subtract(term(d, D), term(s, S)));
        case BlendEquation::Add: break;
        }
        return finish(add(term(s, S), term(d, D)));
    }
    // With dithering (exact and truncate only; see pixel_convert.hpp): the code is floor(c)
    // plus one when frac(c) > (threshold + ½)/16, c = combined/255.
    static constexpr std::uint32_t finish_dithered(std::uint32_t combined, std::uint32_t threshold) {
        if constexpr (rounds_each_product) {
            (void)threshold;
            return combined;
        } else {
            const std::uint32_t whole_part = div255_floor(combined);
            const std::uint32_t remainder = combined - whole_part * 255;
            return whole_part + (32 * remainder > 255 * (2 * threshold + 1) ? 1u : 0u);
        }
    }
};

} // namespace passplan::runtime
