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

template <RoundingModel model, bool modulate, FastBlend blend> void fused_pass(SpanState& span, const void* opaque) {
    const auto& context = *static_cast<const FastPathContext*>(opaque);
    const Rgba8* first = &context.first->texels[span.first_pixel];
    const Rgba8* second = modulate ? &context.second->texels[span.first_pixel] : nullptr;
    std::uint8_t* destination = context.framebuffer->color.bytes() + span.first_pixel * 4;
    const bool previous_first = context.previous_first;
    lanes::FusedPixels pixels;
    pixels.first = reinterpret_cast<const std::uint8_t*>(first);
    pixels.second = reinterpret_cast<const std::uint8_t*>(second);
    pixels.destination = destination;
    pixels.count = span.count;
    pixels.previous_first = previous_first;
    pixels.writes = context.writes;
    pixels.luminance = context.luminance;
    int i = lanes::fused_pass(model, blend, pixels);
    for (; i < span.count; ++i)
        fused_pixel<model, modulate, blend>(first[i], modulate ? second + i : nullptr, previous_first, context,
                                            destination + std::size_t(i) * 4);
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

std::optional<Stage> find_fast_path(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context) {
    const plan::Pass& pass = *shape.pass;
    const auto& units = shape.units;
    const auto& textures = shape.textures;
    // Every 8-bit format: the others store codes of other widths. An absent destination
    // channel (alpha of rgb888 and l8, colour of a8) feeds only the result of its own
    // channel, which is not stored; l8's g and b hold L, and only r's result is stored.
    const FormatLayout& layout = layout_of(framebuffer.format);
    if (!layout.all_8_bit) return std::nullopt;
    if (shape.tests_active || pass.logic_op) return std::nullopt;
    if (!std::all_of(pass.color_mask.begin(), pass.color_mask.end(), [](bool write) { return write; }))
        return std::nullopt;
    const auto blend = fast_blend_of(pass);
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

} // namespace passplan::runtime
