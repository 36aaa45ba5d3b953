// The kernel of register_kernels.hpp. Highway compiles this file once per instruction set
// (foreach_target re-includes it); the part under HWY_ONCE, compiled once, dispatches to the
// instruction set in use (the one lane_kernels.hpp chose, or the one a test picked).
//
// Pixels stay interleaved: a vector of 16-bit lanes holds every channel of a quarter as many
// pixels, loaded from the bytes as they lie and stored back the same way. What differs per
// channel is a pattern repeated every four lanes (which lane is alpha, the complement of
// each half, the levels of each stored channel); reading a pixel's alpha in its colour lanes
// is a byte shuffle inside each 128-bit block; DOT3 sums each pixel's three products with a
// multiply-add of 16-bit pairs into 32-bit lanes and one swap of neighbouring 32-bit lanes.
// Every value fits 16 bits as in lane_kernels.cpp.
//
// The portable one-lane instruction set has no vector of four channels: there the program
// runs pixel by pixel with the scalar formulas of runtime/rounding.hpp.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "runtime/register_kernels.cpp"
#include <hwy/foreach_target.h> // before highway.h

#include <hwy/highway.h>

#include "runtime/lane_arithmetic-inl.h"
#include "runtime/register_kernels.hpp"

#include <algorithm>
#include <cstring>

namespace passplan::runtime::lanes {
// Pixel by pixel, for instruction sets of one lane (defined under HWY_ONCE below).
void run_register_program_per_pixel(const RegisterProgram& program, const RegisterSpan& span);
} // namespace passplan::runtime::lanes

HWY_BEFORE_NAMESPACE();
namespace passplan::runtime::lanes::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR

using D8 = hn::Rebind<std::uint8_t, D16>;      // one byte per 16-bit lane
using DB = hn::Repartition<std::uint8_t, D16>; // the vector's bytes, for shuffles
using M16 = hn::Mask<D16>;
constexpr std::size_t max_lanes = HWY_MAX_BYTES / 2;

// Every slot of register_slots: one vector each.
using Bank = std::uint16_t[register_slots::count][8 * max_lanes]; // `block` vectors a slot (below)

// What is the same for every vector of a program: lane patterns and shuffles.
struct Patterns {
    M16 alpha;            // the alpha lane of each pixel
    hn::Vec<DB> to_alpha; // byte indices: every lane of a pixel reads its alpha
    hn::Vec<DB> to_red;   // byte indices: r, g and b read r; alpha stays
};

HWY_INLINE Patterns make_patterns(D16 d) {
    const DB db;
    static constexpr std::uint16_t alpha[8] = {0, 0, 0, 0xFFFF, 0, 0, 0, 0xFFFF};
    static constexpr std::uint8_t to_alpha[16] = {6, 7, 6, 7, 6, 7, 6, 7, 14, 15, 14, 15, 14, 15, 14, 15};
    static constexpr std::uint8_t to_red[16] = {0, 1, 0, 1, 0, 1, 6, 7, 8, 9, 8, 9, 8, 9, 14, 15};
    return Patterns{hn::MaskFromVec(hn::LoadDup128(d, alpha)), hn::LoadDup128(db, to_alpha), hn::LoadDup128(db, to_red)};
}

HWY_INLINE V16 shuffle(D16 d, V16 v, hn::Vec<DB> indices) {
    return hn::BitCast(d, hn::TableLookupBytes(hn::BitCast(DB(), v), indices));
}

// Four values repeated over every pixel of a vector.
HWY_INLINE V16 per_pixel(D16 d, const std::uint16_t (&values)[4]) {
    const std::uint16_t twice[8] = {values[0], values[1], values[2], values[3],
                                    values[0], values[1], values[2], values[3]};
    return hn::LoadDup128(d, twice);
}

// A block: `block` vectors in a row, so that what the kernel decides per unit or per operand
// is decided once for that many pixels.
constexpr std::size_t block = 8;
using Block = V16[block];

// The slots of RGBA texels are read from the texture itself (no mapping, no copy): direct[slot]
// is the texels' bytes, null for slots in the bank.
using Direct = const std::uint8_t* [register_slots::count];

HWY_INLINE V16 slot_vector(D16 d, const Bank& bank, const Direct& direct, int slot, std::size_t k) {
    const std::size_t n = hn::Lanes(d);
    if (direct[slot]) return hn::PromoteTo(d, hn::LoadU(D8(), direct[slot] + k * n));
    return hn::Load(d, bank[slot] + k * n);
}

HWY_INLINE void operand_values(D16 d, const Bank& bank, const Direct& direct, const RegisterOperand& operand,
                               const Patterns& patterns, Block& out) {
    for (std::size_t k = 0; k < block; ++k) out[k] = slot_vector(d, bank, direct, operand.colour_slot, k);
    if (operand.broadcast_alpha)
        for (std::size_t k = 0; k < block; ++k) out[k] = shuffle(d, out[k], patterns.to_alpha);
    if (operand.alpha_slot != operand.colour_slot)
        for (std::size_t k = 0; k < block; ++k)
            out[k] = hn::IfThenElse(patterns.alpha, slot_vector(d, bank, direct, operand.alpha_slot, k), out[k]);
    if (!operand.complemented) return;
    const V16 complement = hn::LoadDup128(d, operand.complement);
    for (std::size_t k = 0; k < block; ++k) out[k] = hn::Xor(out[k], complement);
}

template <RoundingModel model, CombineFunction function>
HWY_INLINE void combine_block(D16 d, const Block (&a)[3], int shift, Block& out) {
    if (shift == 0) // the common scale, its shifts folded away
        for (std::size_t k = 0; k < block; ++k) out[k] = combine_vector<model, function>(d, a[0][k], a[1][k], a[2][k], 0);
    else
        for (std::size_t k = 0; k < block; ++k) out[k] = combine_vector<model, function>(d, a[0][k], a[1][k], a[2][k], shift);
}

template <RoundingModel model>
HWY_INLINE void combine_any(D16 d, CombineFunction function, const Block (&a)[3], int shift, Block& out) {
    switch (function) {
    case CombineFunction::Replace: return combine_block<model, CombineFunction::Replace>(d, a, shift, out);
    case CombineFunction::Add: return combine_block<model, CombineFunction::Add>(d, a, shift, out);
    case CombineFunction::AddSigned: return combine_block<model, CombineFunction::AddSigned>(d, a, shift, out);
    case CombineFunction::Subtract: return combine_block<model, CombineFunction::Subtract>(d, a, shift, out);
    case CombineFunction::Interpolate: return combine_block<model, CombineFunction::Interpolate>(d, a, shift, out);
    default: break; // MODULATE (DOT3 is dot3_in_order)
    }
    combine_block<model, CombineFunction::Modulate>(d, a, shift, out);
}

// One unit into `result`, and into its slot when `keep` (a later unit or the blend reads it).
template <RoundingModel model>
HWY_INLINE void run_unit(D16 d, Bank& bank, const Direct& direct, const RegisterUnit& unit, const RegisterUnitSteps& steps,
                         const Patterns& patterns, Block& result, bool keep) {
    const std::size_t n = hn::Lanes(d);
    const int used = std::max(combine_argument_count(unit.rgb.function), combine_argument_count(unit.alpha.function));
    Block a[3];
    for (int index = 0; index < 3; ++index)
        if (index < used) operand_values(d, bank, direct, steps.arguments[index], patterns, a[index]);
        else for (std::size_t k = 0; k < block; ++k) a[index][k] = a[0][k];
    const RegisterHalf& rgb = unit.rgb;
    const RegisterHalf& alpha = unit.alpha;
    const bool dot3 = rgb.function == CombineFunction::Dot3Rgb || rgb.function == CombineFunction::Dot3Rgba;
    if (dot3)
        for (std::size_t k = 0; k < block; ++k) result[k] = dot3_in_order<model>(d, a[0][k], a[1][k], rgb.shift, patterns.alpha);
    else
        combine_any<model>(d, rgb.function, a, rgb.shift, result);
    if (rgb.function != CombineFunction::Dot3Rgba && (dot3 || alpha.function != rgb.function || alpha.shift != rgb.shift)) {
        Block alpha_result;
        combine_any<model>(d, alpha.function, a, alpha.shift, alpha_result);
        for (std::size_t k = 0; k < block; ++k) result[k] = hn::IfThenElse(patterns.alpha, alpha_result[k], result[k]);
    }
    if (keep)
        for (std::size_t k = 0; k < block; ++k) hn::Store(result[k], d, bank[steps.output] + k * n);
}

// The lane patterns of the store, per program.
struct StorePatterns {
    V16 levels;    // 2^b − 1 per channel (narrow formats)
    M16 written;   // the channels the format stores
    bool every_channel = true;
    M16 absent;    // 8-bit formats: channels not stored, read as alpha 1, colour 0
    V16 absent_values;
    bool some_absent = false;
};

HWY_INLINE StorePatterns make_store_patterns(D16 d, const RegisterProgram& program) {
    StorePatterns patterns;
    std::uint16_t levels[4], written[4], absent[4], absent_values[4] = {0, 0, 0, 255};
    for (int c = 0; c < 4; ++c) {
        const int bits = program.bits[c];
        levels[c] = std::uint16_t(bits > 0 && bits < 16 ? (1u << bits) - 1 : 0);
        written[c] = bits > 0 ? 0xFFFF : 0;
        absent[c] = bits > 0 ? 0 : 0xFFFF;
        patterns.every_channel = patterns.every_channel && bits > 0;
    }
    patterns.some_absent = !patterns.every_channel;
    patterns.levels = per_pixel(d, levels);
    patterns.written = hn::MaskFromVec(per_pixel(d, written));
    patterns.absent = hn::MaskFromVec(per_pixel(d, absent));
    patterns.absent_values = per_pixel(d, absent_values);
    return patterns;
}

// One block of lanes at `texels` (per unit) and `destination`.
template <RoundingModel model, RegisterStore store, bool narrow, bool blending>
HWY_INLINE void program_block(const RegisterProgram& program, Bank& bank, const Patterns& patterns,
                              const StorePatterns& store_patterns, const std::uint8_t* const (&texels)[max_texture_units],
                              void* destination) {
    const D16 d;
    const D8 d8;
    const std::size_t n = hn::Lanes(d);
    const V16 c255 = hn::Set(d, 255);
    Direct direct = {};
    for (int unit = 0; unit < program.unit_count; ++unit) {
        if (!(program.sampled & (1u << unit))) continue;
        if (program.texel_formats[unit] == TextureFormat::Rgba) {
            direct[register_slots::texel + unit] = texels[unit];
            continue;
        }
        // Mapped by base format as the sample stage maps texels (combine.hpp).
        std::uint16_t* slot = bank[register_slots::texel + unit];
        const std::uint8_t* source = texels[unit];
        auto map = [&](auto mapping) {
            for (std::size_t k = 0; k < block; ++k) hn::Store(mapping(hn::PromoteTo(d, hn::LoadU(d8, source + k * n))), d, slot + k * n);
        };
        switch (program.texel_formats[unit]) {
        case TextureFormat::Alpha: map([&](V16 t) { return hn::IfThenElseZero(patterns.alpha, t); }); break;
        case TextureFormat::Luminance:
            map([&](V16 t) { return hn::IfThenElse(patterns.alpha, c255, shuffle(d, t, patterns.to_red)); });
            break;
        case TextureFormat::LuminanceAlpha: map([&](V16 t) { return shuffle(d, t, patterns.to_red); }); break;
        case TextureFormat::Rgb: map([&](V16 t) { return hn::IfThenElse(patterns.alpha, c255, t); }); break;
        case TextureFormat::Rgba: break;
        }
    }
    // The fragment colour: the last unit's result as it leaves the unit, or a slot.
    Block value;
    bool computed = false;
    for (int unit = 0; unit < program.unit_count; ++unit) {
        if (program.steps[unit].skipped) continue;
        const bool last = program.steps[unit].output == program.fragment && unit == program.unit_count - 1;
        run_unit<model>(d, bank, direct, program.units[unit], program.steps[unit], patterns, value, !last || blending);
        computed = last;
    }
    if (!computed)
        for (std::size_t k = 0; k < block; ++k) value[k] = slot_vector(d, bank, direct, program.fragment, k);
    if (blending && direct[program.fragment]) // a texel as it is: into the bank for the blend factors
        for (std::size_t k = 0; k < block; ++k) hn::Store(value[k], d, bank[program.fragment] + k * n);

    if constexpr (store == RegisterStore::Bytes) {
        auto* bytes = static_cast<std::uint8_t*>(destination);
        const bool read = blending || !store_patterns.every_channel || program.luminance;
        Block stored, result;
        for (std::size_t k = 0; k < block; ++k) stored[k] = read ? hn::PromoteTo(d, hn::LoadU(d8, bytes + k * n)) : value[k];
        if constexpr (narrow) {
            // Codes of M = 2^b − 1 levels: Q(v·M/255), or min(M, d + Q(v·M/255)) for ONE + ONE.
            for (std::size_t k = 0; k < block; ++k) {
                result[k] = divide_255<model>(d, hn::Mul(value[k], store_patterns.levels));
                if constexpr (blending) result[k] = hn::Min(store_patterns.levels, hn::Add(stored[k], result[k]));
            }
        } else if constexpr (blending) {
            std::uint16_t* framebuffer = bank[register_slots::destination];
            for (std::size_t k = 0; k < block; ++k) {
                const V16 loaded = store_patterns.some_absent
                                       ? hn::IfThenElse(store_patterns.absent, store_patterns.absent_values, stored[k])
                                       : stored[k];
                hn::Store(loaded, d, framebuffer + k * n);
                if (program.saturates)
                    hn::Store(hn::Min(shuffle(d, value[k], patterns.to_alpha), shuffle(d, hn::Xor(loaded, c255), patterns.to_alpha)),
                              d, bank[register_slots::saturate] + k * n);
            }
            Block S, D;
            operand_values(d, bank, direct, program.source_factor_operand, patterns, S);
            operand_values(d, bank, direct, program.destination_factor_operand, patterns, D);
            const bool separate = program.equation[1] != program.equation[0];
            for (std::size_t k = 0; k < block; ++k) {
                const V16 loaded = hn::Load(d, framebuffer + k * n);
                result[k] = blend_vector<model>(d, program.equation[0], value[k], S[k], loaded, D[k]);
                if (separate)
                    result[k] = hn::IfThenElse(patterns.alpha, blend_vector<model>(d, program.equation[1], value[k], S[k], loaded, D[k]),
                                               result[k]);
            }
        } else {
            for (std::size_t k = 0; k < block; ++k) result[k] = value[k];
        }
        for (std::size_t k = 0; k < block; ++k) {
            if (program.luminance) result[k] = shuffle(d, result[k], patterns.to_red);
            if (!store_patterns.every_channel) result[k] = hn::IfThenElse(store_patterns.written, result[k], stored[k]);
            hn::StoreU(to_bytes(d8, result[k]), d8, bytes + k * n);
        }
    } else if constexpr (store == RegisterStore::Words) {
        // 16-bit codes: 257·v, or d + 257·v saturated for ONE + ONE.
        auto* words = static_cast<std::uint16_t*>(destination);
        for (std::size_t k = 0; k < block; ++k) {
            const V16 code = hn::Mul(value[k], hn::Set(d, 257));
            if constexpr (blending) hn::StoreU(hn::SaturatedAdd(hn::LoadU(d, words + k * n), code), d, words + k * n);
            else hn::StoreU(code, d, words + k * n);
        }
    } else {
        // Floats: v/255, or clamp(v/255 + clamp(d, 0, 1), 0, 1) for ONE + ONE.
        HWY_ALIGN std::uint16_t fragment[block * max_lanes];
        for (std::size_t k = 0; k < block; ++k) hn::Store(value[k], d, fragment + k * n);
        store_codes_as_floats<blending>(fragment, block * n, static_cast<float*>(destination));
    }
}

template <RoundingModel model, RegisterStore store, bool narrow, bool blending>
void run_program(const RegisterProgram& program, const RegisterSpan& span) {
    constexpr std::size_t element = store == RegisterStore::Bytes ? 1 : store == RegisterStore::Words ? 2 : 4;
    const D16 d;
    const std::size_t step = block * hn::Lanes(d);
    const std::size_t lanes = 4 * std::size_t(span.count); // four channels a pixel
    auto* destination = static_cast<std::uint8_t*>(span.destination);
    const Patterns patterns = make_patterns(d);
    const StorePatterns store_patterns = make_store_patterns(d, program);
    // The slots that hold the same values for every pixel.
    HWY_ALIGN Bank bank;
    auto fill = [&](int slot, V16 value) {
        for (std::size_t k = 0; k < block; ++k) hn::Store(value, d, bank[slot] + k * hn::Lanes(d));
    };
    fill(register_slots::primary, per_pixel(d, program.primary));
    for (int unit = 0; unit < program.unit_count; ++unit) fill(register_slots::constant + unit, per_pixel(d, program.units[unit].constant));
    fill(register_slots::blend_constant, per_pixel(d, program.blend_constant));
    fill(register_slots::zero, hn::Zero(d));
    std::size_t i = 0;
    for (; i + step <= lanes; i += step) {
        const std::uint8_t* texels[max_texture_units] = {};
        for (int unit = 0; unit < program.unit_count; ++unit)
            if (span.texels[unit]) texels[unit] = span.texels[unit] + i;
        program_block<model, store, narrow, blending>(program, bank, patterns, store_patterns, texels,
                                                        destination + element * i);
    }
    if (i == lanes) return;
    // The last partial block: its pixels copied into a whole one, run, and copied back.
    const std::size_t rest = lanes - i;
    HWY_ALIGN std::uint8_t padded_texels[max_texture_units][block * max_lanes] = {};
    HWY_ALIGN std::uint8_t padded_destination[4 * block * max_lanes] = {};
    const std::uint8_t* texels[max_texture_units] = {};
    for (int unit = 0; unit < program.unit_count; ++unit)
        if (span.texels[unit]) {
            std::memcpy(padded_texels[unit], span.texels[unit] + i, rest);
            texels[unit] = padded_texels[unit];
        }
    std::memcpy(padded_destination, destination + element * i, element * rest);
    program_block<model, store, narrow, blending>(program, bank, patterns, store_patterns, texels, padded_destination);
    std::memcpy(destination + element * i, padded_destination, element * rest);
}

template <RoundingModel model, RegisterStore store, bool narrow>
void run_blending(const RegisterProgram& program, const RegisterSpan& span) {
    if (program.blending) return run_program<model, store, narrow, true>(program, span);
    run_program<model, store, narrow, false>(program, span);
}

template <RoundingModel model> void run_model(const RegisterProgram& program, const RegisterSpan& span) {
    switch (program.store) {
    case RegisterStore::Words: return run_blending<model, RegisterStore::Words, false>(program, span);
    case RegisterStore::Floats: return run_blending<model, RegisterStore::Floats, false>(program, span);
    case RegisterStore::Bytes: break;
    }
    const bool narrow = std::any_of(std::begin(program.bits), std::end(program.bits), [](int bits) { return bits > 0 && bits < 8; });
    if (narrow) return run_blending<model, RegisterStore::Bytes, true>(program, span);
    run_blending<model, RegisterStore::Bytes, false>(program, span);
}

void RunRegisterProgram(const RegisterProgram& program, const RegisterSpan& span) {
    switch (program.model) {
    case RoundingModel::Truncate: return run_model<RoundingModel::Truncate>(program, span);
    case RoundingModel::Swrast: return run_model<RoundingModel::Swrast>(program, span);
    default: return run_model<RoundingModel::Exact>(program, span);
    }
}

#else // HWY_SCALAR

void RunRegisterProgram(const RegisterProgram& program, const RegisterSpan& span) {
    run_register_program_per_pixel(program, span);
}

#endif

} // namespace passplan::runtime::lanes::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "runtime/pixel_convert.hpp"
#include "runtime/rounding.hpp"

#include <cmath>

namespace passplan::runtime::lanes {

HWY_EXPORT(RunRegisterProgram);

void run_register_program(const RegisterProgram& program, const RegisterSpan& span) {
    HWY_DYNAMIC_DISPATCH(RunRegisterProgram)(program, span);
}

namespace {

// Channel c of an operand, from each slot's four channels.
std::uint32_t operand_channel(const std::uint32_t (&bank)[register_slots::count][4], const RegisterOperand& operand,
                              int c) {
    const std::uint32_t value = c == 3 ? bank[operand.alpha_slot][3] : bank[operand.colour_slot][operand.broadcast_alpha ? 3 : c];
    return value ^ operand.complement[c];
}

template <RoundingModel model> void per_pixel(const RegisterProgram& program, const RegisterSpan& span) {
    std::uint32_t bank[register_slots::count][4] = {};
    for (int c = 0; c < 4; ++c) {
        bank[register_slots::primary][c] = program.primary[c];
        for (int unit = 0; unit < program.unit_count; ++unit) bank[register_slots::constant + unit][c] = program.units[unit].constant[c];
        bank[register_slots::blend_constant][c] = program.blend_constant[c];
    }
    for (std::size_t pixel = 0; pixel < std::size_t(span.count); ++pixel) {
        for (int unit = 0; unit < program.unit_count; ++unit) {
            if (!span.texels[unit]) continue;
            std::uint32_t (&texel)[4] = bank[register_slots::texel + unit];
            for (int c = 0; c < 4; ++c) texel[c] = span.texels[unit][4 * pixel + std::size_t(c)];
            switch (program.texel_formats[unit]) {
            case TextureFormat::Alpha: texel[0] = texel[1] = texel[2] = 0; break;
            case TextureFormat::Luminance: texel[3] = 255; [[fallthrough]];
            case TextureFormat::LuminanceAlpha: texel[1] = texel[2] = texel[0]; break;
            case TextureFormat::Rgb: texel[3] = 255; break;
            case TextureFormat::Rgba: break;
            }
        }
        for (int unit = 0; unit < program.unit_count; ++unit) {
            const RegisterUnitSteps& steps = program.steps[unit];
            if (steps.skipped) continue;
            const RegisterUnit& source = program.units[unit];
            std::uint32_t a[3][4];
            for (int index = 0; index < 3; ++index)
                for (int c = 0; c < 4; ++c) a[index][c] = operand_channel(bank, steps.arguments[index], c);
            std::uint32_t (&out)[4] = bank[steps.output];
            const CombineFunction function = source.rgb.function;
            if (function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba) {
                const std::uint32_t dot = CombineArithmetic<model>::dot3_channels(
                    std::int32_t(a[0][0]), std::int32_t(a[0][1]), std::int32_t(a[0][2]), std::int32_t(a[1][0]),
                    std::int32_t(a[1][1]), std::int32_t(a[1][2]), source.rgb.shift);
                out[0] = out[1] = out[2] = dot;
                out[3] = function == CombineFunction::Dot3Rgba
                             ? dot
                             : CombineArithmetic<model>::apply(source.alpha.function, a[0][3], a[1][3], a[2][3], source.alpha.shift);
            } else {
                for (int c = 0; c < 4; ++c) {
                    const RegisterHalf& half = c == 3 ? source.alpha : source.rgb;
                    out[c] = CombineArithmetic<model>::apply(half.function, a[0][c], a[1][c], a[2][c], half.shift);
                }
            }
        }
        const std::uint32_t (&value)[4] = bank[program.fragment];
        const std::size_t at = 4 * pixel;
        if (program.store == RegisterStore::Floats) {
            float* floats = static_cast<float*>(span.destination) + at;
            for (int c = 0; c < 4; ++c) {
                double x = value[c] / 255.0;
                if (program.blending) x = std::clamp(x + std::clamp(double(floats[c]), 0.0, 1.0), 0.0, 1.0);
                floats[c] = float(x);
            }
            continue;
        }
        if (program.store == RegisterStore::Words) {
            std::uint16_t* words = static_cast<std::uint16_t*>(span.destination) + at;
            for (int c = 0; c < 4; ++c)
                words[c] = std::uint16_t(std::min<std::uint32_t>(65535, (program.blending ? words[c] : 0) + 257 * value[c]));
            continue;
        }
        std::uint8_t* bytes = static_cast<std::uint8_t*>(span.destination) + at;
        std::uint32_t result[4];
        const bool narrow = std::any_of(std::begin(program.bits), std::end(program.bits), [](int bits) { return bits > 0 && bits < 8; });
        if (narrow) {
            const Quantization quantization = model == RoundingModel::Truncate ? Quantization::Floor : Quantization::Nearest;
            for (int c = 0; c < 4; ++c) {
                const std::uint32_t levels = program.bits[c] > 0 ? code_max(program.bits[c]) : 0;
                result[c] = quantize_over_255(value[c] * levels, quantization, 0);
                if (program.blending) result[c] = std::min(levels, bytes[c] + result[c]);
            }
        } else if (program.blending) {
            std::uint32_t (&framebuffer)[4] = bank[register_slots::destination];
            for (int c = 0; c < 4; ++c) framebuffer[c] = program.bits[c] > 0 ? bytes[c] : (c == 3 ? 255 : 0);
            for (int c = 0; c < 3; ++c) bank[register_slots::saturate][c] = std::min(value[3], 255 - framebuffer[3]);
            for (int c = 0; c < 4; ++c) {
                const std::uint32_t S = operand_channel(bank, program.source_factor_operand, c);
                const std::uint32_t D = operand_channel(bank, program.destination_factor_operand, c);
                result[c] = BlendArithmetic<model>::apply(program.equation[c == 3 ? 1 : 0], value[c], S, framebuffer[c], D);
            }
        } else {
            for (int c = 0; c < 4; ++c) result[c] = value[c];
        }
        if (program.luminance) result[1] = result[2] = result[0];
        for (int c = 0; c < 4; ++c)
            if (program.bits[c] > 0) bytes[c] = std::uint8_t(result[c]);
    }
}

RegisterOperand operand_in(int colour_slot, CombineOperand colour, int alpha_slot, CombineOperand alpha) {
    RegisterOperand operand;
    operand.colour_slot = std::uint8_t(colour_slot);
    operand.alpha_slot = std::uint8_t(alpha_slot);
    operand.broadcast_alpha = colour == CombineOperand::SrcAlpha || colour == CombineOperand::OneMinusSrcAlpha;
    const std::uint16_t colour_complement =
        colour == CombineOperand::OneMinusSrcColor || colour == CombineOperand::OneMinusSrcAlpha ? 255 : 0;
    for (int lane = 0; lane < 8; ++lane)
        operand.complement[lane] = lane % 4 == 3 ? (alpha == CombineOperand::OneMinusSrcAlpha ? 255 : 0) : colour_complement;
    operand.complemented = colour_complement != 0 || alpha == CombineOperand::OneMinusSrcAlpha;
    return operand;
}

int slot_of(const RegisterArgument& argument, int unit, int previous) {
    switch (argument.source) {
    case RegisterSource::Texel: return register_slots::texel + argument.unit;
    case RegisterSource::Constant: return register_slots::constant + unit;
    case RegisterSource::Primary: return register_slots::primary;
    case RegisterSource::Previous: break;
    }
    return previous;
}

// A blend factor as an operand: its slot and whether it reads alpha or 1 − x, per half.
struct FactorPart {
    int slot;
    CombineOperand operand;
};
FactorPart factor_part(BlendFactor factor, bool alpha_half, int fragment) {
    using namespace register_slots;
    const CombineOperand colour = alpha_half ? CombineOperand::SrcAlpha : CombineOperand::SrcColor;
    const CombineOperand colour_complement = alpha_half ? CombineOperand::OneMinusSrcAlpha : CombineOperand::OneMinusSrcColor;
    switch (factor) {
    case BlendFactor::Zero: return {zero, colour};
    case BlendFactor::One: return {zero, colour_complement};
    case BlendFactor::SrcColor: return {fragment, colour};
    case BlendFactor::OneMinusSrcColor: return {fragment, colour_complement};
    case BlendFactor::SrcAlpha: return {fragment, CombineOperand::SrcAlpha};
    case BlendFactor::OneMinusSrcAlpha: return {fragment, CombineOperand::OneMinusSrcAlpha};
    case BlendFactor::DstAlpha: return {destination, CombineOperand::SrcAlpha};
    case BlendFactor::OneMinusDstAlpha: return {destination, CombineOperand::OneMinusSrcAlpha};
    case BlendFactor::DstColor: return {destination, colour};
    case BlendFactor::OneMinusDstColor: return {destination, colour_complement};
    case BlendFactor::SrcAlphaSaturate: return alpha_half ? FactorPart{zero, colour_complement} : FactorPart{saturate, colour};
    case BlendFactor::ConstantColor: return {blend_constant, colour};
    case BlendFactor::OneMinusConstantColor: return {blend_constant, colour_complement};
    case BlendFactor::ConstantAlpha: return {blend_constant, CombineOperand::SrcAlpha};
    case BlendFactor::OneMinusConstantAlpha: return {blend_constant, CombineOperand::OneMinusSrcAlpha};
    }
    return {zero, colour};
}

RegisterOperand factor_operand(BlendFactor colour, BlendFactor alpha, int fragment) {
    const FactorPart colour_part = factor_part(colour, false, fragment);
    const FactorPart alpha_part = factor_part(alpha, true, fragment);
    return operand_in(colour_part.slot, colour_part.operand, alpha_part.slot, alpha_part.operand);
}

} // namespace

void run_register_program_per_pixel(const RegisterProgram& program, const RegisterSpan& span) {
    switch (program.model) {
    case RoundingModel::Truncate: return per_pixel<RoundingModel::Truncate>(program, span);
    case RoundingModel::Swrast: return per_pixel<RoundingModel::Swrast>(program, span);
    default: return per_pixel<RoundingModel::Exact>(program, span);
    }
}

void prepare_register_program(RegisterProgram& program) {
    int previous = register_slots::primary;
    for (int unit = 0; unit < program.unit_count; ++unit) {
        RegisterUnitSteps& steps = program.steps[unit];
        const RegisterUnit& source = program.units[unit];
        for (int index = 0; index < 3; ++index) {
            const RegisterArgument& colour = source.rgb.arguments[index];
            const RegisterArgument& alpha = source.alpha.arguments[index];
            steps.arguments[index] =
                operand_in(slot_of(colour, unit, previous), colour.operand, slot_of(alpha, unit, previous), alpha.operand);
        }
        // REPLACE of one slot's colour and alpha as they are is that slot.
        const RegisterOperand& first = steps.arguments[0];
        steps.skipped = source.rgb.function == CombineFunction::Replace && source.rgb.shift == 0 &&
                        source.alpha.function == CombineFunction::Replace && source.alpha.shift == 0 &&
                        !first.broadcast_alpha && first.complement[0] == 0 && first.complement[3] == 0 &&
                        first.alpha_slot == first.colour_slot;
        if (steps.skipped)
            steps.output = first.colour_slot;
        else
            steps.output = std::uint8_t(previous == register_slots::result ? register_slots::result + 1 : register_slots::result);
        previous = steps.output;
    }
    program.fragment = std::uint8_t(previous);
    program.source_factor_operand = factor_operand(program.source_factor[0], program.source_factor[1], previous);
    program.destination_factor_operand = factor_operand(program.destination_factor[0], program.destination_factor[1], previous);
    program.saturates = program.source_factor[0] == BlendFactor::SrcAlphaSaturate ||
                        program.destination_factor[0] == BlendFactor::SrcAlphaSaturate;
}

} // namespace passplan::runtime::lanes
#endif
