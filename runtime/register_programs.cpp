#include "runtime/register_programs.hpp"

#include "runtime/blend.hpp"
#include "runtime/lane_kernels.hpp"

namespace passplan::runtime {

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

} // namespace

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
            program.texel_formats[unit] = *shape.base_formats[unit];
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

} // namespace passplan::runtime
