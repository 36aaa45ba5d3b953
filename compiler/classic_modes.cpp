#include "compiler/classic_modes.hpp"
#include "compiler/base_format.hpp"

#include <initializer_list>

namespace passplan {

namespace {

plan::CombineArgument argument(CombineSource source, CombineOperand operand) {
    return plan::CombineArgument{source, 0, operand};
}

plan::Combiner combiner(CombineFunction function, std::initializer_list<plan::CombineArgument> arguments) {
    plan::Combiner result;
    result.function = function;
    std::size_t index = 0;
    for (const auto& each : arguments) result.arguments[index++] = each;
    return result;
}

} // namespace

plan::TextureStage classic_as_combine(const plan::TextureStage& stage, TextureFormat base_format) {
    if (stage.mode == TexEnvMode::Combine) return stage;
    using enum CombineFunction;
    const auto texture_color = argument(CombineSource::Texture, CombineOperand::SrcColor);
    const auto previous_color = argument(CombineSource::Previous, CombineOperand::SrcColor);
    const auto texture_alpha = argument(CombineSource::Texture, CombineOperand::SrcAlpha);
    const auto previous_alpha = argument(CombineSource::Previous, CombineOperand::SrcAlpha);
    const auto constant_color = argument(CombineSource::Constant, CombineOperand::SrcColor);

    const bool alpha_format = base_format == TextureFormat::Alpha;
    // Formats whose alpha the texture does not supply: the unit passes Ap through.
    const bool opaque_format = !reads_texel_alpha(base_format);

    const plan::Combiner pass_color = combiner(Replace, {previous_color});
    const plan::Combiner pass_alpha = combiner(Replace, {previous_alpha});
    const plan::Combiner modulate_alpha =
        opaque_format ? pass_alpha : combiner(Modulate, {texture_alpha, previous_alpha});

    plan::TextureStage result = stage;
    result.mode = TexEnvMode::Combine;
    switch (stage.mode) {
    case TexEnvMode::Replace:
        result.rgb = alpha_format ? pass_color : combiner(Replace, {texture_color});
        result.alpha = opaque_format ? pass_alpha : combiner(Replace, {texture_alpha});
        break;
    case TexEnvMode::Modulate:
        result.rgb = alpha_format ? pass_color : combiner(Modulate, {texture_color, previous_color});
        result.alpha = modulate_alpha;
        break;
    case TexEnvMode::Decal:
        // Undefined for ALPHA, LUMINANCE and LUMINANCE_ALPHA; Mesa passes Cp through.
        if (base_format == TextureFormat::Rgb) result.rgb = combiner(Replace, {texture_color});
        else if (base_format == TextureFormat::Rgba)
            result.rgb = combiner(Interpolate, {texture_color, previous_color, texture_alpha});
        else result.rgb = pass_color;
        result.alpha = pass_alpha;
        break;
    case TexEnvMode::Blend:
        result.rgb = alpha_format ? pass_color
                                  : combiner(Interpolate, {constant_color, previous_color, texture_color});
        result.alpha = modulate_alpha;
        break;
    case TexEnvMode::Add:
        result.rgb = alpha_format ? pass_color : combiner(Add, {texture_color, previous_color});
        result.alpha = modulate_alpha;
        break;
    case TexEnvMode::Combine: break;
    }
    result.rgb.scale = 1; // RGB_SCALE and ALPHA_SCALE act only in COMBINE mode
    result.alpha.scale = 1;
    return result;
}

} // namespace passplan
