#include "runtime/combine.hpp"

#include "compiler/base_format.hpp"
#include "compiler/classic_modes.hpp"

#include "runtime/lane_io.hpp"
#include "runtime/lane_kernels.hpp"
#include "runtime/rounding.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cstring>

namespace passplan::runtime {


plan::TextureStage as_combine(const plan::TextureStage& stage, TextureFormat base_format) {
    return classic_as_combine(stage, base_format);
}

namespace {

int scale_shift_of(int scale, std::string_view where, std::string_view half) {
    switch (scale) {
    case 1: return 0;
    case 2: return 1;
    case 4: return 2;
    default:
        throw InputError(std::string(where) + ": " + std::string(half) + " scale " + std::to_string(scale) +
                         " is not 1, 2 or 4");
    }
}

UnitArgument resolve_argument(const plan::CombineArgument& argument, int unit,
                              const std::vector<std::optional<TextureFormat>>& base_formats,
                              std::string_view where) {
    UnitArgument resolved;
    resolved.operand = argument.operand;
    switch (argument.source) {
    case CombineSource::Texture:
        if (!base_formats[std::size_t(unit)])
            throw InputError(std::string(where) + ": reads TEXTURE but the stage names no texture");
        resolved.kind = ArgumentSourceKind::Texel;
        resolved.unit = unit;
        break;
    case CombineSource::TextureUnit:
        if (argument.unit < 0 || std::size_t(argument.unit) >= base_formats.size() ||
            !base_formats[std::size_t(argument.unit)])
            throw InputError(std::string(where) + ": reads TEXTURE" + std::to_string(argument.unit) +
                             " but that unit has no texture");
        resolved.kind = ArgumentSourceKind::Texel;
        resolved.unit = argument.unit;
        break;
    case CombineSource::Constant: resolved.kind = ArgumentSourceKind::Constant; break;
    case CombineSource::PrimaryColor: resolved.kind = ArgumentSourceKind::Primary; break;
    case CombineSource::Previous: resolved.kind = ArgumentSourceKind::Previous; break;
    }
    return resolved;
}

UnitHalf resolve_half(const plan::Combiner& combiner, bool is_alpha, int unit,
                      const std::vector<std::optional<TextureFormat>>& base_formats, std::string_view where) {
    const std::string_view half = is_alpha ? "alpha" : "RGB";
    if (is_alpha && (combiner.function == CombineFunction::Dot3Rgb || combiner.function == CombineFunction::Dot3Rgba))
        throw InputError(std::string(where) + ": " + std::string(name_of(combiner.function)) +
                         " is not an alpha function");
    UnitHalf resolved;
    resolved.function = combiner.function;
    resolved.scale_shift = scale_shift_of(combiner.scale, where, half);
    for (int index = 0; index < argument_count(combiner.function); ++index) {
        const auto& argument = combiner.arguments[std::size_t(index)];
        if (is_alpha && argument.operand != CombineOperand::SrcAlpha &&
            argument.operand != CombineOperand::OneMinusSrcAlpha)
            throw InputError(std::string(where) + ": alpha operand " + std::to_string(index) + " is " +
                             std::string(name_of(argument.operand)) +
                             ", not SRC_ALPHA or ONE_MINUS_SRC_ALPHA");
        resolved.arguments[std::size_t(index)] = resolve_argument(argument, unit, base_formats, where);
    }
    return resolved;
}

} // namespace

UnitProgram resolve_unit(const plan::TextureStage& stage, int unit,
                         const std::vector<std::optional<TextureFormat>>& base_formats, std::string_view where) {
    const auto& base_format = base_formats[std::size_t(unit)];
    if (stage.mode != TexEnvMode::Combine && !base_format)
        throw InputError(std::string(where) + ": TEXTURE_ENV_MODE " + std::string(name_of(stage.mode)) +
                         " needs a texture but the stage names none");
    const plan::TextureStage combine = base_format ? as_combine(stage, *base_format) : stage;
    UnitProgram program;
    program.rgb = resolve_half(combine.rgb, false, unit, base_formats, where);
    // DOT3_RGBA writes alpha itself; the alpha combiner is not evaluated.
    if (combine.rgb.function != CombineFunction::Dot3Rgba)
        program.alpha = resolve_half(combine.alpha, true, unit, base_formats, where);
    if (unit_reads(program, ArgumentSourceKind::Constant))
        program.constant = constant_lanes(stage.constant[0], stage.constant[1], stage.constant[2], stage.constant[3]);
    return program;
}

bool unit_reads(const UnitProgram& program, ArgumentSourceKind kind, int unit) {
    auto half_reads = [&](const UnitHalf& half) {
        for (int index = 0; index < argument_count(half.function); ++index) {
            const UnitArgument& argument = half.arguments[std::size_t(index)];
            if (argument.kind == kind && (unit < 0 || argument.unit == unit)) return true;
        }
        return false;
    };
    return half_reads(program.rgb) || (program.rgb.function != CombineFunction::Dot3Rgba && half_reads(program.alpha));
}

bool replaces_with_own_texel(const UnitProgram& program) {
    auto replaces = [](const UnitHalf& half, CombineOperand operand) {
        const UnitArgument& argument = half.arguments[0];
        return half.function == CombineFunction::Replace && half.scale_shift == 0 &&
               argument.kind == ArgumentSourceKind::Texel && argument.unit == 0 && argument.operand == operand;
    };
    return replaces(program.rgb, CombineOperand::SrcColor) && replaces(program.alpha, CombineOperand::SrcAlpha);
}

namespace {

const Lanes& source_lanes(const SpanState& span, const UnitProgram& program, const UnitArgument& argument) {
    switch (argument.kind) {
    case ArgumentSourceKind::Texel: return span.texel[std::size_t(argument.unit)];
    case ArgumentSourceKind::Constant: return *program.constant;
    case ArgumentSourceKind::Primary: return span.primary;
    case ArgumentSourceKind::Previous: break;
    }
    return span.previous;
}

// The lanes of one operand for one channel: straight from the source when the operand is
// SRC_COLOR / SRC_ALPHA, materialised in `scratch` for 1 − x.
const std::uint16_t* operand_lanes(SpanState& span, const UnitProgram& program, const UnitArgument& argument,
                                   int channel, std::uint16_t* scratch) {
    const Lanes& source = source_lanes(span, program, argument);
    const bool reads_alpha =
        argument.operand == CombineOperand::SrcAlpha || argument.operand == CombineOperand::OneMinusSrcAlpha;
    const std::uint16_t* lanes = source.channel[reads_alpha ? 3 : channel];
    if (argument.operand == CombineOperand::SrcColor || argument.operand == CombineOperand::SrcAlpha) return lanes;
    lanes::complement(lanes, scratch, 1, span.count);
    return scratch;
}

template <RoundingModel model>
void combine_lanes(CombineFunction function, const std::uint16_t* a0, const std::uint16_t* a1,
                   const std::uint16_t* a2, std::uint16_t* out, int count, int shift) {
    if constexpr (lanes::has_combine_kernel(model)) {
        if (function == CombineFunction::Replace && shift == 0) {
            if (out != a0) std::memcpy(out, a0, sizeof(std::uint16_t) * std::size_t(count));
        } else {
            lanes::combine(model, function, shift, a0, a1, a2, out, count);
        }
        return;
    }
    // llvmpipe's integer units (its passes run as float chains; this serves the tests).
    using Arithmetic = CombineArithmetic<model>;
    switch (function) {
    case CombineFunction::Replace:
        if (shift == 0) {
            if (out != a0) std::memcpy(out, a0, sizeof(std::uint16_t) * std::size_t(count));
            break;
        }
        for (int i = 0; i < count; ++i) out[i] = std::uint16_t(Arithmetic::replace(a0[i], shift));
        break;
    case CombineFunction::Modulate:
        if constexpr (model == RoundingModel::Exact || model == RoundingModel::Llvmpipe) {
            if (shift == 0) {
                // a·b ≤ 255² and the rounding fit 16-bit lanes: 8 products per SSE2 step.
                for (int i = 0; i < count; ++i) out[i] = div255_round16(std::uint16_t(a0[i] * a1[i]));
                break;
            }
        }
        for (int i = 0; i < count; ++i) out[i] = std::uint16_t(Arithmetic::modulate(a0[i], a1[i], shift));
        break;
    case CombineFunction::Add:
        for (int i = 0; i < count; ++i) out[i] = std::uint16_t(Arithmetic::add(a0[i], a1[i], shift));
        break;
    case CombineFunction::AddSigned:
        for (int i = 0; i < count; ++i) out[i] = std::uint16_t(Arithmetic::add_signed(a0[i], a1[i], shift));
        break;
    case CombineFunction::Subtract:
        for (int i = 0; i < count; ++i) out[i] = std::uint16_t(Arithmetic::subtract(a0[i], a1[i], shift));
        break;
    case CombineFunction::Interpolate:
        for (int i = 0; i < count; ++i)
            out[i] = std::uint16_t(Arithmetic::interpolate(a0[i], a1[i], a2[i], shift));
        break;
    case CombineFunction::Dot3Rgb:
    case CombineFunction::Dot3Rgba: break; // whole-vector: see run_unit
    }
}

template <RoundingModel model> void run_unit(SpanState& span, const void* context) {
    const auto& program = *static_cast<const UnitProgram*>(context);
    const int count = span.count;
    const UnitHalf& rgb = program.rgb;
    const bool dot3 = rgb.function == CombineFunction::Dot3Rgb || rgb.function == CombineFunction::Dot3Rgba;
    if (dot3) {
        const std::uint16_t* a0[3];
        const std::uint16_t* a1[3];
        for (int channel = 0; channel < 3; ++channel) {
            a0[channel] = operand_lanes(span, program, rgb.arguments[0], channel, span.scratch[0].channel[channel]);
            a1[channel] = operand_lanes(span, program, rgb.arguments[1], channel, span.scratch[1].channel[channel]);
        }
        std::uint16_t* result = span.next.channel[0];
        if constexpr (lanes::has_combine_kernel(model)) {
            lanes::dot3(model, rgb.scale_shift, a0, a1, result, count);
        } else {
            for (int i = 0; i < count; ++i)
                result[i] = std::uint16_t(CombineArithmetic<model>::dot3_channels(
                    a0[0][i], a0[1][i], a0[2][i], a1[0][i], a1[1][i], a1[2][i], rgb.scale_shift));
        }
        for (int channel = 0; channel < 3; ++channel)
            std::memcpy(span.previous.channel[channel], result, sizeof(std::uint16_t) * std::size_t(count));
    } else if constexpr (lanes::has_combine_kernel(model)) {
        // All three channels in one call: a colour operand's channels are span_capacity
        // apart, an alpha operand is the same lanes for each.
        lanes::Operands operands;
        for (int index = 0; index < argument_count(rgb.function); ++index) {
            const UnitArgument& argument = rgb.arguments[std::size_t(index)];
            const bool reads_alpha =
                argument.operand == CombineOperand::SrcAlpha || argument.operand == CombineOperand::OneMinusSrcAlpha;
            const std::uint16_t* source = source_lanes(span, program, argument).channel[reads_alpha ? 3 : 0];
            if (argument.operand == CombineOperand::OneMinusSrcColor || argument.operand == CombineOperand::OneMinusSrcAlpha) {
                std::uint16_t* scratch = span.scratch[index].channel[0];
                lanes::complement(source, scratch, reads_alpha ? 1 : 3, count);
                source = scratch;
            }
            operands.lanes[index] = source;
            operands.stride[index] = reads_alpha ? 0 : std::size_t(span_capacity);
        }
        if (rgb.function == CombineFunction::Replace && rgb.scale_shift == 0 && operands.stride[0] != 0) {
            if (operands.lanes[0] != span.previous.channel[0])
                for (int channel = 0; channel < 3; ++channel)
                    std::memcpy(span.previous.channel[channel], operands.lanes[0] + channel * span_capacity,
                                sizeof(std::uint16_t) * std::size_t(count));
        } else {
            lanes::combine(model, rgb.function, rgb.scale_shift, operands, span.previous.channel[0], 3, count);
        }
    } else {
        const int used = argument_count(rgb.function);
        for (int channel = 0; channel < 3; ++channel) {
            const std::uint16_t* lanes[3] = {nullptr, nullptr, nullptr};
            for (int index = 0; index < used; ++index)
                lanes[index] = operand_lanes(span, program, rgb.arguments[std::size_t(index)], channel,
                                             span.scratch[index].channel[channel]);
            combine_lanes<model>(rgb.function, lanes[0], lanes[1], lanes[2], span.previous.channel[channel], count,
                                 rgb.scale_shift);
        }
    }
    if (rgb.function == CombineFunction::Dot3Rgba) {
        std::memcpy(span.previous.channel[3], span.previous.channel[0], sizeof(std::uint16_t) * std::size_t(count));
    } else {
        const UnitHalf& alpha = program.alpha;
        const std::uint16_t* lanes[3] = {nullptr, nullptr, nullptr};
        for (int index = 0; index < argument_count(alpha.function); ++index)
            lanes[index] = operand_lanes(span, program, alpha.arguments[std::size_t(index)], 3,
                                         span.scratch[index].channel[3]);
        combine_lanes<model>(alpha.function, lanes[0], lanes[1], lanes[2], span.previous.channel[3], count,
                             alpha.scale_shift);
    }
}

// Table 3.14: what a unit reads of a texture of each base format.
template <TextureFormat base_format> void map_base_format(Lanes& out, int count) {
    const auto bytes = sizeof(std::uint16_t) * std::size_t(count);
    if constexpr (base_format == TextureFormat::Alpha) {
        for (int channel = 0; channel < 3; ++channel) std::memset(out.channel[channel], 0, bytes);
    }
    if constexpr (base_format == TextureFormat::Luminance || base_format == TextureFormat::LuminanceAlpha) {
        std::memcpy(out.channel[1], out.channel[0], bytes); // L is the red texel
        std::memcpy(out.channel[2], out.channel[0], bytes);
    }
    if constexpr (!reads_texel_alpha(base_format)) {
        std::fill_n(out.channel[3], count, std::uint16_t(255));
    }
}

template <TextureFormat base_format> void sample(SpanState& span, const void* context) {
    const auto& sample_context = *static_cast<const SampleContext*>(context);
    const Texture& texture = *sample_context.texture;
    const Rgba8* texels = &texture.texels[std::size_t(span.row) * std::size_t(texture.width) + std::size_t(span.x)];
    Lanes& out = sample_context.into_previous ? span.previous : span.texel[std::size_t(sample_context.unit)];
    widen_rgba8(texels, out, span.count);
    map_base_format<base_format>(out, span.count);
}

template <TextureFormat base_format> void map_sampled(SpanState& span, const void* context) {
    const auto& sample_context = *static_cast<const SampleContext*>(context);
    map_base_format<base_format>(span.texel[std::size_t(sample_context.unit)], span.count);
}

} // namespace

StageFunction unit_stage(RoundingModel model) {
    return with_rounding_model(model, [](auto constant) -> StageFunction { return &run_unit<decltype(constant)::value>; });
}

StageFunction sample_stage(TextureFormat base_format) {
    switch (base_format) {
    case TextureFormat::Alpha: return &sample<TextureFormat::Alpha>;
    case TextureFormat::Rgb: return &sample<TextureFormat::Rgb>;
    case TextureFormat::Luminance: return &sample<TextureFormat::Luminance>;
    case TextureFormat::LuminanceAlpha: return &sample<TextureFormat::LuminanceAlpha>;
    case TextureFormat::Rgba: break;
    }
    return &sample<TextureFormat::Rgba>;
}

StageFunction texel_format_stage(TextureFormat base_format) {
    switch (base_format) {
    case TextureFormat::Alpha: return &map_sampled<TextureFormat::Alpha>;
    case TextureFormat::Rgb: return &map_sampled<TextureFormat::Rgb>;
    case TextureFormat::Luminance: return &map_sampled<TextureFormat::Luminance>;
    case TextureFormat::LuminanceAlpha: return &map_sampled<TextureFormat::LuminanceAlpha>;
    case TextureFormat::Rgba: break;
    }
    return &map_sampled<TextureFormat::Rgba>;
}

void primary_to_previous(SpanState& span, const void*) {
    for (int channel = 0; channel < 4; ++channel)
        std::memcpy(span.previous.channel[channel], span.primary.channel[channel],
                    sizeof(std::uint16_t) * std::size_t(span.count));
}

void load_primary(SpanState& span, const void* context) {
    const auto& primary = *static_cast<const PrimaryContext*>(context);
    if (primary.image) {
        const Texture& image = *primary.image;
        widen_rgba8(&image.texels[std::size_t(span.row) * std::size_t(image.width) + std::size_t(span.x)], span.primary,
                    span.count);
    } else {
        for (int channel = 0; channel < 4; ++channel)
            std::fill_n(span.primary.channel[channel], span.count, primary.constant[std::size_t(channel)]);
    }
    if (!primary.to_previous) return;
    for (int channel = 0; channel < 4; ++channel)
        std::memcpy(span.previous.channel[channel], span.primary.channel[channel],
                    sizeof(std::uint16_t) * std::size_t(span.count));
}

} // namespace passplan::runtime
