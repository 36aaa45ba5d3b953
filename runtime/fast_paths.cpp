#include "runtime/fast_paths.hpp"

#include "runtime/blend.hpp"
#include "runtime/lane_kernels.hpp"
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
    const Rgba8* second = modulate ? &context.second->texels[span.first_pixel] : nullptr;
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
    int i = lanes::fused_pass(model, blend, pixels);
    for (; i < span.count; ++i) {
        if (context.codes == FastPathContext::Codes::Bytes8)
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
    case FastBlend::None: break;
    }
    return &fused_pass<model, modulate, FastBlend::None>;
}

template <RoundingModel model> StageFunction fused_function(bool modulate, FastBlend blend) {
    return modulate ? fused_function<model, true>(blend) : fused_function<model, false>(blend);
}

} // namespace

namespace {

lanes::RegisterArgument register_argument(const UnitArgument& argument) {
    lanes::RegisterArgument result;
    switch (argument.kind) {
    case ArgumentSourceKind::Texel: result.source = lanes::RegisterSource::Texel; break;
    case ArgumentSourceKind::Constant: result.source = lanes::RegisterSource::Constant; break;
    case ArgumentSourceKind::Primary: result.source = lanes::RegisterSource::Primary; break;
    case ArgumentSourceKind::Previous: result.source = lanes::RegisterSource::Previous; break;
    }
    result.unit = std::uint8_t(argument.unit);
    result.operand = argument.operand;
    return result;
}

lanes::RegisterHalf register_half(const UnitHalf& half) {
    lanes::RegisterHalf result;
    result.function = half.function;
    result.shift = half.scale_shift;
    for (int index = 0; index < 3; ++index) result.arguments[index] = register_argument(half.arguments[std::size_t(index)]);
    return result;
}

// A register program over one row (a fused stage's span is a whole row of the tile).
void register_pass(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const FastPathContext*>(opaque);
    lanes::RegisterSpan row;
    for (int unit = 0; unit < context.program.unit_count; ++unit)
        if (const Texture* texture = context.unit_textures[std::size_t(unit)])
            row.texels[unit] = reinterpret_cast<const std::uint8_t*>(texture->texels.data() + span.first_pixel);
    Framebuffer& framebuffer = *context.framebuffer;
    const std::size_t first = span.first_pixel * 4;
    switch (context.program.store) {
    case lanes::RegisterStore::Bytes: row.destination = framebuffer.color.bytes() + first; break;
    case lanes::RegisterStore::Words: row.destination = framebuffer.color.words() + first; break;
    case lanes::RegisterStore::Floats: row.destination = framebuffer.color_float.data() + first; break;
    }
    row.count = span.count;
    lanes::run_register_program(context.program, row);
}

// Whether the register program blends `pass` into `layout` as the stage list does.
bool register_blend_allowed(const plan::Pass& pass, const FormatLayout& layout, RoundingModel model, bool dither) {
    const plan::BlendState& blend = pass.blend;
    const bool narrow = !layout.all_8_bit && !layout.is_float && !has_wide_codes(layout.format);
    // swrast drops bits into narrow formats (pixel_convert.hpp); the program rounds as exact does.
    if (narrow && model == RoundingModel::Swrast) return false;
    if (!blend.enabled) return !narrow || !dither;
    const bool add_one_one = adds_alike_in_every_channel(blend) && blend.source_rgb == BlendFactor::One &&
                             blend.destination_rgb == BlendFactor::One;
    if (layout.is_float) return add_one_one;
    if (layout.all_8_bit) return add_one_one || !dither;
    // rgba16 and the narrow formats: integer accumulation under exact and truncate.
    return add_one_one && model != RoundingModel::Swrast && !(narrow && dither);
}

// The register program of a pass, when it has that shape (fast_paths.hpp).
std::optional<Stage> find_register_program(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context) {
    const plan::Pass& pass = *shape.pass;
    const FormatLayout& layout = layout_of(framebuffer.format);
    if (!lanes::has_combine_kernel(shape.model)) return std::nullopt;
    if (!register_blend_allowed(pass, layout, shape.model, shape.dither)) return std::nullopt;
    lanes::RegisterProgram& program = context.program;
    program = lanes::RegisterProgram{};
    program.model = shape.model;
    program.unit_count = int(shape.units.size());
    bool reads_primary = shape.units.empty();
    for (std::size_t unit = 0; unit < shape.units.size(); ++unit) {
        const UnitProgram& source = shape.units[unit];
        lanes::RegisterUnit& target = program.units[unit];
        target.rgb = register_half(source.rgb);
        target.alpha = register_half(source.alpha);
        if (source.constant)
            for (int channel = 0; channel < 4; ++channel) target.constant[channel] = source.constant->channel[channel][0];
        context.unit_textures[unit] = shape.textures[unit];
        if (shape.textures[unit]) {
            program.sampled |= 1u << unit;
            program.texel_formats[unit] = shape.textures[unit]->base_format;
        }
        reads_primary = reads_primary || unit_reads(source, ArgumentSourceKind::Primary) ||
                        (unit == 0 && unit_reads(source, ArgumentSourceKind::Previous));
    }
    if (reads_primary) {
        if (!shape.primary || shape.primary->image) return std::nullopt;
        for (int channel = 0; channel < 4; ++channel) program.primary[channel] = shape.primary->constant[std::size_t(channel)];
    }
    const plan::BlendState& blend = pass.blend;
    program.blending = blend.enabled;
    program.equation[0] = blend.equation_rgb;
    program.equation[1] = blend.equation_alpha;
    program.source_factor[0] = blend.source_rgb;
    program.source_factor[1] = blend.source_alpha;
    program.destination_factor[0] = blend.destination_rgb;
    program.destination_factor[1] = blend.destination_alpha;
    for (int channel = 0; channel < 4; ++channel) program.blend_constant[channel] = blend.constant[std::size_t(channel)];
    program.store = layout.is_float ? lanes::RegisterStore::Floats
                    : has_wide_codes(framebuffer.format) ? lanes::RegisterStore::Words
                                                         : lanes::RegisterStore::Bytes;
    for (int channel = 0; channel < 4; ++channel) program.bits[channel] = layout.bits[std::size_t(channel)];
    program.luminance = layout.luminance;
    lanes::prepare_register_program(program);
    context.framebuffer = &framebuffer;
    return Stage{&register_pass, &context};
}

std::optional<Stage> find_byte_fast_path(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context) {
    const plan::Pass& pass = *shape.pass;
    const auto& units = shape.units;
    const auto& textures = shape.textures;
    // Every 8-bit format: the others store codes of other widths. An absent destination
    // channel (alpha of rgb888 and l8, colour of a8) feeds only the result of its own
    // channel, which is not stored; l8's g and b hold L, and only r's result is stored.
    const FormatLayout& layout = layout_of(framebuffer.format);
    const auto blend = fast_blend_of(pass);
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
    if (!blend || (shape.dither && *blend == FastBlend::Over)) return std::nullopt;
    // The float chains of llvmpipe and softpipe compute one texel or one product of two
    // exactly as `exact` rounds it (a product of codes over 255 never ties), and adding whole
    // codes is the same everywhere; their OVER is not exact's, nor is swrast's.
    const bool over_as_modelled = shape.model == RoundingModel::Exact || shape.model == RoundingModel::Truncate;
    if (*blend == FastBlend::Over && !over_as_modelled) return std::nullopt;
    if (units.empty() || units.size() > 2) return std::nullopt;
    for (std::size_t unit = 0; unit < units.size(); ++unit)
        if (!textures[unit] || textures[unit]->base_format != TextureFormat::Rgba) return std::nullopt;
    if (!replaces_with_texture(units[0])) return std::nullopt;
    const bool modulate = units.size() == 2;
    bool previous_first = true;
    if (modulate) {
        const auto rgb = modulates_previous(units[1].rgb, CombineOperand::SrcColor);
        const auto alpha = modulates_previous(units[1].alpha, CombineOperand::SrcAlpha);
        if (!rgb || !alpha || *rgb != *alpha) return std::nullopt;
        previous_first = *rgb;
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
