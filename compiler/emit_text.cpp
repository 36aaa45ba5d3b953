#include "compiler/emit_text.hpp"

#include "support/wording.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace passplan::plan {
namespace {

constexpr std::size_t label_width = 14; // values start in this column
constexpr std::size_t channel_width = 6; // "alpha "

std::string pad(std::string text, std::size_t width) {
    if (text.size() < width) text.append(width - text.size(), ' ');
    return text;
}

std::string row(const std::string& label, const std::string& value) {
    return pad("  " + label, label_width) + value + "\n";
}

std::string colour_text(const Rgba8& colour) {
    return "(" + std::to_string(colour[0]) + ", " + std::to_string(colour[1]) + ", " +
           std::to_string(colour[2]) + ", " + std::to_string(colour[3]) + ")";
}

std::string number_text(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    // The shortest form that reads back the same, so 0.5 stays 0.5 and 1/3 shows in full.
    for (int precision = 1; precision <= 17; ++precision) {
        char shorter[32];
        std::snprintf(shorter, sizeof shorter, "%.*g", precision, value);
        if (std::strtod(shorter, nullptr) == value) return shorter;
    }
    return buffer;
}

std::string hex_text(std::uint32_t value) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "0x%x", value);
    return buffer;
}

std::string source_text(const CombineArgument& argument) {
    if (argument.source == CombineSource::TextureUnit) return "TEXTURE" + std::to_string(argument.unit);
    return std::string(name_of(argument.source));
}

std::string argument_text(const CombineArgument& argument, bool is_alpha) {
    std::string source = source_text(argument);
    switch (argument.operand) {
    case CombineOperand::SrcColor: return source;
    case CombineOperand::OneMinusSrcColor: return "1-" + source;
    case CombineOperand::SrcAlpha: return is_alpha ? source : source + ".a";
    case CombineOperand::OneMinusSrcAlpha: return is_alpha ? "1-" + source : "1-" + source + ".a";
    }
    return source;
}

std::string combiner_text(const Combiner& combiner, bool is_alpha) {
    std::string text = std::string(name_of(combiner.function)) + "(";
    for (int i = 0; i < combine_argument_count(combiner.function); ++i) {
        if (i > 0) text += ", ";
        text += argument_text(combiner.arguments[std::size_t(i)], is_alpha);
    }
    text += ")";
    if (combiner.scale != 1) text += " ×" + std::to_string(combiner.scale);
    return text;
}

CombineOperand alpha_counterpart(CombineOperand operand) {
    switch (operand) {
    case CombineOperand::SrcColor:
    case CombineOperand::SrcAlpha: return CombineOperand::SrcAlpha;
    default: return CombineOperand::OneMinusSrcAlpha;
    }
}

// Whether the alpha combiner does to alpha what the rgb combiner does to colour, so that one
// `rgba` line says both.
bool alpha_mirrors_rgb(const Combiner& rgb, const Combiner& alpha) {
    if (rgb.function != alpha.function || rgb.scale != alpha.scale) return false;
    for (int i = 0; i < combine_argument_count(rgb.function); ++i) {
        const auto& colour_argument = rgb.arguments[std::size_t(i)];
        const auto& alpha_argument = alpha.arguments[std::size_t(i)];
        if (colour_argument.source != alpha_argument.source || colour_argument.unit != alpha_argument.unit ||
            alpha_counterpart(colour_argument.operand) != alpha_argument.operand)
            return false;
    }
    return true;
}

bool reads_constant(const Combiner& combiner) {
    for (int i = 0; i < combine_argument_count(combiner.function); ++i)
        if (combiner.arguments[std::size_t(i)].source == CombineSource::Constant) return true;
    return false;
}

std::string stage_text(const TextureStage& stage, int unit, std::size_t texture_width) {
    const std::string lead = pad("  unit " + std::to_string(unit), label_width) +
                             pad(stage.texture.empty() ? "-" : stage.texture, texture_width) + "  ";
    const std::string continuation(lead.size(), ' ');
    std::vector<std::pair<std::string, std::string>> lines; // channel label, what it computes
    bool uses_constant = false;
    if (stage.mode != TexEnvMode::Combine) {
        lines.emplace_back("texenv", std::string(name_of(stage.mode)));
        uses_constant = stage.mode == TexEnvMode::Blend;
    } else if (stage.rgb.function == CombineFunction::Dot3Rgba) {
        // DOT3_RGBA writes alpha too: the alpha combiner's result is thrown away.
        lines.emplace_back("rgba", combiner_text(stage.rgb, false));
        uses_constant = reads_constant(stage.rgb);
    } else if (alpha_mirrors_rgb(stage.rgb, stage.alpha)) {
        lines.emplace_back("rgba", combiner_text(stage.rgb, false));
        uses_constant = reads_constant(stage.rgb);
    } else {
        lines.emplace_back("rgb", combiner_text(stage.rgb, false));
        lines.emplace_back("alpha", combiner_text(stage.alpha, true));
        uses_constant = reads_constant(stage.rgb) || reads_constant(stage.alpha);
    }
    if (uses_constant || stage.constant != Rgba8{0, 0, 0, 0})
        lines.emplace_back("const", colour_text(stage.constant));
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i)
        text += (i == 0 ? lead : continuation) + pad(lines[i].first, channel_width) + " " + lines[i].second + "\n";
    return text;
}

std::string blend_formula(BlendFactor source, BlendFactor destination, BlendEquation equation) {
    std::string src = "src·" + std::string(name_of(source));
    std::string dst = "dst·" + std::string(name_of(destination));
    switch (equation) {
    case BlendEquation::Add: return src + " + " + dst;
    case BlendEquation::Subtract: return src + " - " + dst;
    case BlendEquation::ReverseSubtract: return dst + " - " + src;
    case BlendEquation::Min: return "min(src, dst)";
    case BlendEquation::Max: return "max(src, dst)";
    }
    return src + " ? " + dst;
}

std::string blend_text(const BlendState& blend) {
    std::string rgb = blend_formula(blend.source_rgb, blend.destination_rgb, blend.equation_rgb);
    std::string alpha = blend_formula(blend.source_alpha, blend.destination_alpha, blend.equation_alpha);
    std::string text;
    if (rgb == alpha) {
        text = row("blend", rgb);
    } else {
        text = row("blend", pad("rgb", channel_width) + " " + rgb);
        text += row("", pad("alpha", channel_width) + " " + alpha);
    }
    bool uses_constant = is_constant_blend_factor(blend.source_rgb) || is_constant_blend_factor(blend.destination_rgb) ||
                         is_constant_blend_factor(blend.source_alpha) || is_constant_blend_factor(blend.destination_alpha);
    if (uses_constant || blend.constant != Rgba8{0, 0, 0, 0})
        text += row("", pad("const", channel_width) + " " + colour_text(blend.constant));
    return text;
}

std::string stencil_text(const StencilState& stencil) {
    std::string text = std::string(name_of(stencil.function)) + " ref " + std::to_string(stencil.reference);
    if (stencil.value_mask != 0xFFFFFFFFu) text += " mask " + hex_text(stencil.value_mask);
    text += ", fail " + std::string(name_of(stencil.fail)) + ", zfail " + std::string(name_of(stencil.depth_fail)) +
            ", zpass " + std::string(name_of(stencil.depth_pass));
    if (stencil.write_mask != 0xFFFFFFFFu) text += ", write " + hex_text(stencil.write_mask);
    return text;
}

std::string depth_text(const DepthState& depth) {
    std::string text = std::string(name_of(depth.function)) + ", z " + number_text(depth.quad_depth);
    if (!depth.write) text += ", no write";
    if (depth.offset_factor != 0.0 || depth.offset_units != 0.0)
        text += ", offset " + number_text(depth.offset_factor) + " " + number_text(depth.offset_units);
    return text;
}

std::string fog_text(const FogState& fog) {
    const std::string mode(name_of(fog.mode));
    const std::string colour = ", colour " + colour_text(fog.color);
    if (fog.mode == FogMode::Linear) return mode + " from " + number_text(fog.start) + " to " + number_text(fog.end) + colour;
    return mode + " density " + number_text(fog.density) + colour;
}

std::string mask_text(const std::array<bool, 4>& mask) {
    std::string text;
    for (std::size_t i = 0; i < 4; ++i) text += mask[i] ? "rgba"[i] : '-';
    return text;
}

std::string pass_text(const Pass& pass, int number, std::size_t texture_width) {
    std::string text = "pass " + std::to_string(number) + " → framebuffer\n";
    for (std::size_t unit = 0; unit < pass.stages.size(); ++unit)
        text += stage_text(pass.stages[unit], int(unit), texture_width);
    if (pass.stages.empty()) text += row("units", "none (primary colour only)");
    if (pass.primary_color) text += row("primary", colour_text(*pass.primary_color));
    if (pass.fog) text += row("fog", fog_text(*pass.fog));
    if (pass.scissor)
        text += row("scissor", std::to_string(pass.scissor->width) + "×" + std::to_string(pass.scissor->height) +
                                   " at (" + std::to_string(pass.scissor->x) + ", " +
                                   std::to_string(pass.scissor->y) + ")");
    if (pass.alpha_test.enabled)
        text += row("alpha test", std::string(name_of(pass.alpha_test.function)) + " " +
                                      std::to_string(pass.alpha_test.reference));
    if (pass.stencil.enabled) text += row("stencil", stencil_text(pass.stencil));
    if (pass.depth.enabled) text += row("depth", depth_text(pass.depth));
    if (pass.blend.enabled) text += blend_text(pass.blend);
    if (pass.dither) text += row("dither", "on");
    if (pass.logic_op)
        text += row("logic op", std::string(name_of(*pass.logic_op)) +
                                    (pass.blend.enabled ? " (replaces blending)" : ""));
    if (pass.color_mask != std::array<bool, 4>{true, true, true, true})
        text += row("color mask", mask_text(pass.color_mask));
    text += row("result", pass.result);
    return text;
}

std::string copy_text(const Copy& copy, int number) {
    return "copy " + std::to_string(number) + " → " + copy.temporary + " (" + std::string(name_of(copy.format)) +
           ")\n" + row("result", copy.result);
}

std::string clear_text(const Clear& clear) {
    std::string text = "clear\n";
    if (clear.color) text += row("color", colour_text(*clear.color));
    if (clear.depth) text += row("depth", number_text(*clear.depth));
    if (clear.stencil) text += row("stencil", std::to_string(*clear.stencil));
    if (!clear.color && !clear.depth && !clear.stencil) text += row("", "nothing");
    return text;
}

std::string header_text(const Plan& plan) {
    std::string buffers = std::string(info(plan.framebuffer).name);
    if (plan.depth_bits > 0) buffers += ", depth " + std::to_string(plan.depth_bits);
    if (plan.stencil_bits > 0) buffers += ", stencil " + std::to_string(plan.stencil_bits);
    buffers += ", " + std::string(name_of(plan.rounding)) + " rounding";
    std::string inputs;
    for (const auto& texture : plan.textures) {
        inputs += (inputs.empty() ? "" : ", ") + texture;
        if (auto format = plan.texture_formats.find(texture); format != plan.texture_formats.end())
            inputs += " (bound " + std::string(name_of(format->second)) + ")";
    }
    if (plan.uses_primary_color) inputs += inputs.empty() ? "color" : ", color";
    return pad("expression", label_width) + plan.expression + "\n" +
           pad("target", label_width) + (plan.target.empty() ? "-" : plan.target) + " (" + buffers + ")\n" +
           pad("inputs", label_width) + (inputs.empty() ? "none" : inputs) + "\n";
}

} // namespace

std::string emit_text(const Plan& plan) {
    std::size_t texture_width = 1;
    for (const auto& step : plan.steps)
        if (const auto* pass = std::get_if<Pass>(&step))
            for (const auto& stage : pass->stages) texture_width = std::max(texture_width, stage.texture.size());

    std::string text = header_text(plan);
    int passes = 0, copies = 0;
    for (const auto& step : plan.steps) {
        text += "\n";
        if (const auto* pass = std::get_if<Pass>(&step)) text += pass_text(*pass, ++passes, texture_width);
        else if (const auto* copy = std::get_if<Copy>(&step)) text += copy_text(*copy, ++copies);
        else text += clear_text(std::get<Clear>(step));
    }
    PlanSummary summary = summarize(plan);
    text += "\n" + counted(summary.passes, "pass", "passes") + ", " + counted(summary.copies, "copy", "copies") +
            ", " + counted(summary.stages, "stage", "stages") + ", " +
            counted(summary.sync_points, "sync point", "sync points") + "\n";
    return text;
}

} // namespace passplan::plan
