#include "runtime/fast_paths.hpp"

#include "runtime/blend.hpp"
#include "runtime/lane_kernels.hpp"
#include "runtime/register_programs.hpp"
#include "runtime/rounding.hpp"
#include "runtime/unorm.hpp"

#include <algorithm>

namespace passplan::runtime {

namespace {

bool is_argument(const UnitArgument& argument, ArgumentSourceKind kind, int unit, CombineOperand operand) {
    return argument.kind == kind && (kind != ArgumentSourceKind::Texel || argument.unit == unit) &&
           argument.operand == operand;
}

bool replaces_with_texture(const UnitProgram& program) {
    return program.rgb.function == CombineFunction::Replace && program.rgb.scale_shift == 0 &&
           is_argument(program.rgb.arguments[0], ArgumentSourceKind::Texel, 0, CombineOperand::SrcColor) &&
           program.alpha.function == CombineFunction::Replace && program.alpha.scale_shift == 0 &&
           is_argument(program.alpha.arguments[0], ArgumentSourceKind::Texel, 0, CombineOperand::SrcAlpha);
}

// MODULATE(TEXTURE1, PREVIOUS) in either order at scale 1: which argument is PREVIOUS, if so.
std::optional<bool> modulates_previous(const UnitHalf& half, CombineOperand operand) {
    if (half.function != CombineFunction::Modulate || half.scale_shift != 0) return std::nullopt;
    const auto& first = half.arguments[0];
    const auto& second = half.arguments[1];
    if (is_argument(first, ArgumentSourceKind::Texel, 1, operand) &&
        is_argument(second, ArgumentSourceKind::Previous, 0, operand))
        return false;
    if (is_argument(second, ArgumentSourceKind::Texel, 1, operand) &&
        is_argument(first, ArgumentSourceKind::Previous, 0, operand))
        return true;
    return std::nullopt;
}

std::optional<FastBlend> fast_blend_of(const plan::Pass& pass) {
    const plan::BlendState& blend = pass.blend;
    if (!blend.enabled) return FastBlend::None;
    if (!adds_alike_in_every_channel(blend)) return std::nullopt;
    if (blend.source_rgb == BlendFactor::One && blend.destination_rgb == BlendFactor::One) return FastBlend::Add;
    if (blend.source_rgb == BlendFactor::SrcAlpha && blend.destination_rgb == BlendFactor::OneMinusSrcAlpha)
        return FastBlend::Over;
    return std::nullopt;
}

// The product of two codes as MODULATE forms it under each model: a0 is PREVIOUS's code
// when the unit reads PREVIOUS first (swrast's (a0·(a1 + 1)) >> 8 is not symmetric).
template <RoundingModel model> constexpr std::uint16_t product(std::uint16_t a0, std::uint16_t a1) {
    if constexpr (model == RoundingModel::Truncate) return std::uint16_t(div255_floor(std::uint32_t(a0) * a1));
    else if constexpr (model == RoundingModel::Swrast) return std::uint16_t(swrast_product(a0, a1));
    else return div255_round16(std::uint16_t(a0 * a1));
}

// One pixel, the scalar tail (same formulas as the general path).
template <RoundingModel model, bool modulate, FastBlend blend>
inline void fused_pixel(const Rgba8& first, const Rgba8* second, bool previous_first, const FastPathContext& context,
                        std::uint8_t* stored) {
    std::uint16_t destination[4] = {stored[0], stored[1], stored[2], stored[3]};
    std::uint16_t source[4];
    for (int channel = 0; channel < 4; ++channel) {
        source[channel] = first[std::size_t(channel)];
        if constexpr (modulate) {
            const std::uint16_t other = (*second)[std::size_t(channel)];
            source[channel] = previous_first ? product<model>(source[channel], other) : product<model>(other, source[channel]);
        }
    }
    for (int channel = 0; channel < 4; ++channel) {
        if constexpr (blend == FastBlend::None) destination[channel] = source[channel];
        if constexpr (blend == FastBlend::Add)
            destination[channel] = std::min(std::uint16_t(source[channel] + destination[channel]), std::uint16_t(255));
        if constexpr (blend == FastBlend::Over) {
            const auto x = std::uint32_t(source[channel] * source[3] + destination[channel] * std::uint16_t(255 - source[3]));
            destination[channel] = std::uint16_t(model == RoundingModel::Truncate ? div255_floor(x) : div255_round(x));
        }
    }
    // The channels the format stores: luminance keeps r in r, g and b.
    for (int channel = 0; channel < 4; ++channel)
        if ((context.writes >> channel) & 1u)
            stored[channel] = std::uint8_t(destination[context.luminance && channel < 3 ? 0 : channel]);
}

// One pixel of a general unit 1 (lanes::FusedUnit), the scalar tail.
template <RoundingModel model, FastBlend blend>
void general_pixel(const Rgba8& first, const Rgba8& second, const FastPathContext& context, std::uint8_t* stored) {
    const lanes::FusedUnit& unit = context.unit;
    std::uint32_t a[3][4];
    for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 4; ++c) {
            const int source = c == 3 ? unit.alpha_source[k] : unit.colour_source[k];
            const std::uint32_t value = source == 2 ? unit.constant[k][c] : (source == 0 ? first : second)[std::size_t(c)];
            a[k][c] = value ^ unit.complement[k][c];
        }
    using Arithmetic = CombineArithmetic<model>;
    std::uint32_t value[4];
    if (unit.rgb_function == CombineFunction::Dot3Rgb || unit.rgb_function == CombineFunction::Dot3Rgba) {
        const std::uint32_t dot = Arithmetic::dot3_channels(std::int32_t(a[0][0]), std::int32_t(a[0][1]), std::int32_t(a[0][2]),
                                                            std::int32_t(a[1][0]), std::int32_t(a[1][1]), std::int32_t(a[1][2]),
                                                            unit.rgb_shift);
        value[0] = value[1] = value[2] = dot;
        value[3] = unit.rgb_function == CombineFunction::Dot3Rgba
                       ? dot
                       : Arithmetic::apply(unit.alpha_function, a[0][3], a[1][3], a[2][3], unit.alpha_shift);
    } else {
        for (int c = 0; c < 4; ++c)
            value[c] = c == 3 ? Arithmetic::apply(unit.alpha_function, a[0][3], a[1][3], a[2][3], unit.alpha_shift)
                              : Arithmetic::apply(unit.rgb_function, a[0][c], a[1][c], a[2][c], unit.rgb_shift);
    }
    std::uint32_t result[4];
    if constexpr (blend == FastBlend::General) {
        const lanes::FusedFactors& factors = context.factors;
        std::uint32_t framebuffer[4];
        for (int c = 0; c < 4; ++c) framebuffer[c] = factors.absent[c] ? (c == 3 ? 255u : 0u) : stored[c];
        auto base = [&](int f, int source, int channel) -> std::uint32_t {
            switch (source) {
            case 1: return value[channel];
            case 2: return framebuffer[channel];
            case 3: return factors.constant[f][channel];
            case 4: return std::min(value[3], 255 - framebuffer[3]);
            default: break;
            }
            return 0;
        };
        for (int c = 0; c < 4; ++c) {
            std::uint32_t factor[2];
            for (int f = 0; f < 2; ++f)
                factor[f] = (c == 3 ? base(f, factors.alpha_source[f], 3)
                                    : base(f, factors.colour_source[f], factors.broadcast_alpha[f] ? 3 : c)) ^
                            factors.complement[f][c];
            result[c] = BlendArithmetic<model>::apply(factors.equation[c == 3 ? 1 : 0], value[c], factor[0], framebuffer[c],
                                                      factor[1]);
        }
    }
    for (int c = 0; c < 4; ++c) {
        const std::uint32_t d = stored[c];
        if constexpr (blend == FastBlend::None) result[c] = value[c];
        if constexpr (blend == FastBlend::Add) result[c] = std::min<std::uint32_t>(value[c] + d, 255);
        if constexpr (blend == FastBlend::Over) {
            const std::uint32_t x = value[c] * value[3] + d * (255 - value[3]);
            result[c] = model == RoundingModel::Truncate ? div255_floor(x) : div255_round(x);
        }
    }
    for (int c = 0; c < 4; ++c)
        if ((context.writes >> c) & 1u) stored[c] = std::uint8_t(result[context.luminance && c < 3 ? 0 : c]);
}

// One pixel into the other formats' codes, the scalar tail: store_from_8 and the integer
// accumulation (blend.cpp) for narrow codes, 257·v for 16-bit codes, blend_float for floats.
template <RoundingModel model, bool modulate, FastBlend blend>
void fused_code_pixel(const Rgba8& first, const Rgba8* second, bool previous_first, const FastPathContext& context,
                      std::size_t at) {
    Framebuffer& framebuffer = *context.framebuffer;
    for (int channel = 0; channel < 4; ++channel) {
        std::uint16_t value = first[std::size_t(channel)];
        if constexpr (modulate) {
            const std::uint16_t other = (*second)[std::size_t(channel)];
            value = previous_first ? product<model>(value, other) : product<model>(other, value);
        }
        const std::size_t index = at + std::size_t(channel);
        switch (context.codes) {
        case FastPathContext::Codes::Narrow: {
            const std::uint32_t levels = context.levels[channel];
            if (levels == 0) break;
            const Quantization quantization = model == RoundingModel::Truncate ? Quantization::Floor : Quantization::Nearest;
            std::uint32_t code = quantize_over_255(value * levels, quantization, 0);
            if constexpr (blend == FastBlend::Add) code = std::min(levels, framebuffer.color[index] + code);
            framebuffer.color.set(index, code);
            break;
        }
        case FastPathContext::Codes::Words: {
            std::uint32_t code = 257u * value;
            if constexpr (blend == FastBlend::Add) code = std::min<std::uint32_t>(65535, framebuffer.color[index] + code);
            framebuffer.color.set(index, code);
            break;
        }
        case FastPathContext::Codes::Floats: {
            double x = value / 255.0;
            if constexpr (blend == FastBlend::Add)
                x = std::clamp(x + std::clamp(double(framebuffer.color_float[index]), 0.0, 1.0), 0.0, 1.0);
            framebuffer.color_float[index] = float(x);
            break;
        }
        case FastPathContext::Codes::Bytes8: break;
        }
    }
}

template <RoundingModel model, bool modulate, FastBlend blend> void fused_pass(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const FastPathContext*>(opaque);
    const Rgba8* first = &context.first->texels[span.first_pixel];
    const Rgba8* second = modulate && context.second ? &context.second->texels[span.first_pixel] : nullptr;
    Framebuffer& framebuffer = *context.framebuffer;
    const std::size_t at = span.first_pixel * 4;
    const bool previous_first = context.previous_first;
    lanes::FusedPixels pixels;
    pixels.first = reinterpret_cast<const std::uint8_t*>(first);
    pixels.second = reinterpret_cast<const std::uint8_t*>(second);
    pixels.count = span.count;
    pixels.previous_first = previous_first;
    pixels.writes = context.writes;
    pixels.luminance = context.luminance;
    switch (context.codes) {
    case FastPathContext::Codes::Bytes8: pixels.destination = framebuffer.color.bytes() + at; break;
    case FastPathContext::Codes::Narrow:
        pixels.destination = framebuffer.color.bytes() + at;
        pixels.levels = context.levels;
        break;
    case FastPathContext::Codes::Words: pixels.words = framebuffer.color.words() + at; break;
    case FastPathContext::Codes::Floats: pixels.floats = framebuffer.color_float.data() + at; break;
    }
    if (context.general) pixels.unit = &context.unit;
    if constexpr (blend == FastBlend::General) pixels.factors = &context.factors;
    int i = lanes::fused_pass(model, blend, pixels);
    for (; i < span.count; ++i) {
        if (context.general)
            general_pixel<model, blend>(first[i], second ? second[i] : first[i], context, pixels.destination + std::size_t(i) * 4);
        else if (context.codes == FastPathContext::Codes::Bytes8)
            fused_pixel<model, modulate, blend>(first[i], modulate ? second + i : nullptr, previous_first, context,
                                                pixels.destination + std::size_t(i) * 4);
        else
            fused_code_pixel<model, modulate, blend>(first[i], modulate ? second + i : nullptr, previous_first, context,
                                                     at + std::size_t(i) * 4);
    }
}

template <RoundingModel model, bool modulate> StageFunction fused_function(FastBlend blend) {
    switch (blend) {
    case FastBlend::Add: return &fused_pass<model, modulate, FastBlend::Add>;
    case FastBlend::Over: return &fused_pass<model, modulate, FastBlend::Over>;
    case FastBlend::General: return &fused_pass<model, true, FastBlend::General>; // with a general unit
    case FastBlend::None: break;
    }
    return &fused_pass<model, modulate, FastBlend::None>;
}

template <RoundingModel model> StageFunction fused_function(bool modulate, FastBlend blend) {
    return modulate ? fused_function<model, true>(blend) : fused_function<model, false>(blend);
}

} // namespace

namespace {

// Unit 1 as a lanes::FusedUnit, after a unit 0 that REPLACEs with its texel: its arguments
// read unit 0's texel (TEXTURE0 or PREVIOUS), its own, or its constant, and a texel's colour
// operand reads its own channel.
bool general_unit(const UnitProgram& program, lanes::FusedUnit& unit) {
    unit = lanes::FusedUnit{};
    unit.rgb_function = program.rgb.function;
    unit.alpha_function = program.rgb.function == CombineFunction::Dot3Rgba ? CombineFunction::Replace : program.alpha.function;
    unit.rgb_shift = program.rgb.scale_shift;
    unit.alpha_shift = program.alpha.scale_shift;
    auto source_of = [](const UnitArgument& argument) -> int {
        switch (argument.kind) {
        case ArgumentSourceKind::Texel: return argument.unit == 0 ? 0 : argument.unit == 1 ? 1 : -1;
        case ArgumentSourceKind::Previous: return 0;
        case ArgumentSourceKind::Constant: return 2;
        case ArgumentSourceKind::Primary: break;
        }
        return -1;
    };
    auto reads_alpha = [](CombineOperand operand) {
        return operand == CombineOperand::SrcAlpha || operand == CombineOperand::OneMinusSrcAlpha;
    };
    auto complemented = [](CombineOperand operand) {
        return operand == CombineOperand::OneMinusSrcColor || operand == CombineOperand::OneMinusSrcAlpha;
    };
    const bool alpha_evaluated = program.rgb.function != CombineFunction::Dot3Rgba;
    for (int k = 0; k < 3; ++k) {
        const UnitArgument& colour = program.rgb.arguments[std::size_t(k)];
        const UnitArgument& alpha = program.alpha.arguments[std::size_t(k)];
        const bool colour_read = k < argument_count(program.rgb.function);
        const bool alpha_read = alpha_evaluated && k < argument_count(program.alpha.function);
        const int colour_source = colour_read ? source_of(colour) : 0;
        const int alpha_source = alpha_read ? source_of(alpha) : 0;
        if (colour_source < 0 || alpha_source < 0) return false;
        if (colour_read && colour_source != 2 && reads_alpha(colour.operand)) return false;
        unit.colour_source[k] = std::uint8_t(colour_source);
        unit.alpha_source[k] = std::uint8_t(alpha_source);
        for (int c = 0; c < 4; ++c) {
            const bool alpha_lane = c == 3;
            const UnitArgument& argument = alpha_lane ? alpha : colour;
            if (!(alpha_lane ? alpha_read : colour_read)) continue;
            if ((alpha_lane ? alpha_source : colour_source) == 2) {
                const std::uint16_t value = program.constant->channel[reads_alpha(argument.operand) ? 3 : c][0];
                unit.constant[k][c] = complemented(argument.operand) ? std::uint16_t(255 - value) : value;
            } else {
                unit.complement[k][c] = complemented(argument.operand) ? 255 : 0;
            }
        }
    }
    return true;
}

// Any blend of 8-bit values as a lanes::FusedFactors.
lanes::FusedFactors general_factors(const plan::BlendState& state, const FormatLayout& layout) {
    lanes::FusedFactors factors;
    factors.equation[0] = state.equation_rgb;
    factors.equation[1] = state.equation_alpha;
    struct Part {
        std::uint8_t source;
        bool broadcast;
        bool complemented;
    };
    auto part = [](BlendFactor factor, bool alpha_half) -> Part {
        switch (factor) {
        case BlendFactor::Zero: return {0, false, false};
        case BlendFactor::One: return {0, false, true};
        case BlendFactor::SrcColor: return {1, false, false};
        case BlendFactor::OneMinusSrcColor: return {1, false, true};
        case BlendFactor::SrcAlpha: return {1, true, false};
        case BlendFactor::OneMinusSrcAlpha: return {1, true, true};
        case BlendFactor::DstAlpha: return {2, true, false};
        case BlendFactor::OneMinusDstAlpha: return {2, true, true};
        case BlendFactor::DstColor: return {2, false, false};
        case BlendFactor::OneMinusDstColor: return {2, false, true};
        case BlendFactor::SrcAlphaSaturate: return alpha_half ? Part{0, false, true} : Part{4, false, false};
        case BlendFactor::ConstantColor: return {3, false, false};
        case BlendFactor::OneMinusConstantColor: return {3, false, true};
        case BlendFactor::ConstantAlpha: return {3, true, false};
        case BlendFactor::OneMinusConstantAlpha: return {3, true, true};
        }
        return {0, false, false};
    };
    const BlendFactor colour_factors[2] = {state.source_rgb, state.destination_rgb};
    const BlendFactor alpha_factors[2] = {state.source_alpha, state.destination_alpha};
    for (int f = 0; f < 2; ++f) {
        const Part colour = part(colour_factors[f], false), alpha = part(alpha_factors[f], true);
        factors.colour_source[f] = colour.source;
        factors.alpha_source[f] = alpha.source;
        for (int c = 0; c < 4; ++c) {
            const Part& lane = c == 3 ? alpha : colour;
            if (lane.source == 3) { // the constant as read, complement applied
                const std::uint16_t value = state.constant[std::size_t(lane.broadcast ? 3 : c)];
                factors.constant[f][c] = lane.complemented ? std::uint16_t(255 - value) : value;
            } else {
                factors.complement[f][c] = lane.complemented ? 255 : 0;
            }
        }
        factors.broadcast_alpha[f] = colour.broadcast && colour.source != 3;
    }
    for (int c = 0; c < 4; ++c) factors.absent[c] = layout.bits[std::size_t(c)] == 0;
    return factors;
}

// Unit 0 REPLACE of its texel alone as a lanes::FusedUnit.
lanes::FusedUnit replace_unit() {
    lanes::FusedUnit unit;
    unit.rgb_function = unit.alpha_function = CombineFunction::Replace;
    return unit;
}

std::optional<Stage> find_byte_fast_path(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context) {
    const plan::Pass& pass = *shape.pass;
    const auto& units = shape.units;
    const auto& textures = shape.textures;
    // Every 8-bit format: the others store codes of other widths. An absent destination
    // channel (alpha of rgb888 and l8, colour of a8) feeds only the result of its own
    // channel, which is not stored; l8's g and b hold L, and only r's result is stored.
    const FormatLayout& layout = layout_of(framebuffer.format);
    auto blend = fast_blend_of(pass);
    // Other formats: exact and truncate store and accumulate as the kernel does; narrow codes
    // are not dithered there.
    if (!layout.all_8_bit) {
        const bool modelled = shape.model == RoundingModel::Exact || shape.model == RoundingModel::Truncate;
        const bool narrow = !layout.is_float && !has_wide_codes(framebuffer.format);
        if (!modelled || !blend || *blend == FastBlend::Over || (narrow && shape.dither)) return std::nullopt;
        context.codes = layout.is_float ? FastPathContext::Codes::Floats
                        : narrow        ? FastPathContext::Codes::Narrow
                                        : FastPathContext::Codes::Words;
        for (int channel = 0; channel < 4; ++channel)
            context.levels[channel] = std::uint16_t(code_max(layout.bits[std::size_t(channel)]));
    } else {
        context.codes = FastPathContext::Codes::Bytes8;
    }
    // Dithering changes OVER's rounding; ADD and no blending produce whole codes.
    // Any other blend of integer units into 8-bit codes, undithered, is a general blend
    // (swrast's OVER too, which rounds each product).
    const bool integer_units = shape.model == RoundingModel::Exact || shape.model == RoundingModel::Truncate ||
                               shape.model == RoundingModel::Swrast;
    const bool over_as_modelled = shape.model == RoundingModel::Exact || shape.model == RoundingModel::Truncate;
    if (layout.all_8_bit && integer_units && !shape.dither && pass.blend.enabled &&
        (!blend || (*blend == FastBlend::Over && !over_as_modelled))) {
        blend = FastBlend::General;
        context.factors = general_factors(pass.blend, layout);
    }
    if (!blend || (shape.dither && *blend == FastBlend::Over)) return std::nullopt;
    // The float chains of llvmpipe and softpipe compute one texel or one product of two
    // exactly as `exact` rounds it (a product of codes over 255 never ties), and adding whole
    // codes is the same everywhere; their OVER is not exact's, nor is swrast's.
    if (*blend == FastBlend::Over && !over_as_modelled) return std::nullopt;
    if (units.empty() || units.size() > 2) return std::nullopt;
    for (std::size_t unit = 0; unit < units.size(); ++unit)
        if (!textures[unit] || shape.base_formats[unit] != TextureFormat::Rgba) return std::nullopt;
    if (!replaces_with_texture(units[0])) return std::nullopt;
    const bool modulate = units.size() == 2;
    bool previous_first = true;
    const bool general_blend = *blend == FastBlend::General;
    context.general = general_blend;
    if (general_blend && !modulate) context.unit = replace_unit();
    if (modulate) {
        const auto rgb = modulates_previous(units[1].rgb, CombineOperand::SrcColor);
        const auto alpha = modulates_previous(units[1].alpha, CombineOperand::SrcAlpha);
        if (rgb && alpha && *rgb == *alpha && !general_blend) {
            previous_first = *rgb;
        } else {
            // Any other unit 1 of integer units into 8-bit codes, if its arguments have the shape.
            if (!integer_units || context.codes != FastPathContext::Codes::Bytes8 || !general_unit(units[1], context.unit))
                return std::nullopt;
            context.general = true;
        }
    }
    context.first = textures[0];
    context.second = modulate ? textures[1] : nullptr;
    context.framebuffer = &framebuffer;
    context.blend = *blend;
    context.previous_first = previous_first;
    context.luminance = layout.luminance;
    // A format with fewer channels than rgba8888 (rgb888, l8, a8) keeps what it does not store.
    context.writes = 0;
    for (int channel = 0; channel < 4; ++channel)
        if (layout.bits[std::size_t(channel)] > 0) context.writes |= 1u << channel;
    StageFunction function = nullptr;
    switch (shape.model) {
    case RoundingModel::Truncate: function = fused_function<RoundingModel::Truncate>(modulate, *blend); break;
    case RoundingModel::Swrast: function = fused_function<RoundingModel::Swrast>(modulate, *blend); break;
    default: function = fused_function<RoundingModel::Exact>(modulate, *blend); break; // exact and the float chains
    }
    return Stage{function, &context};
}

} // namespace

std::optional<Stage> find_fast_path(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context) {
    const plan::Pass& pass = *shape.pass;
    if (shape.tests_active || pass.logic_op) return std::nullopt;
    if (!std::all_of(pass.color_mask.begin(), pass.color_mask.end(), [](bool write) { return write; }))
        return std::nullopt;
    if (auto fused = find_byte_fast_path(shape, framebuffer, context)) return fused;
    return find_register_program(shape, framebuffer, context);
}

} // namespace passplan::runtime
