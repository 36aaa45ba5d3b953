// reference_clamped: a plan evaluated in real arithmetic, clamping where the units clamp.

#include "runtime/reference.hpp"

#include "compiler/base_format.hpp"
#include "runtime/exact_fragment_ops.hpp"
#include "runtime/fog.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <map>

namespace passplan::runtime {

using ir::Vec4;

namespace {

double clamp01(double value) { return std::clamp(value, 0.0, 1.0); }



Vec4 operand_value(const Vec4& color, CombineOperand operand) {
    switch (operand) {
    case CombineOperand::SrcColor: return color;
    case CombineOperand::OneMinusSrcColor: return {1 - color[0], 1 - color[1], 1 - color[2], 1 - color[3]};
    case CombineOperand::SrcAlpha: return {color[3], color[3], color[3], color[3]};
    case CombineOperand::OneMinusSrcAlpha: {
        double a = 1 - color[3];
        return {a, a, a, a};
    }
    }
    return color;
}

// F of a COMBINE function on one channel (DOT3 handled by the caller).
double combine_channel(CombineFunction function, double a0, double a1, double a2) {
    switch (function) {
    case CombineFunction::Replace: return a0;
    case CombineFunction::Modulate: return a0 * a1;
    case CombineFunction::Add: return a0 + a1;
    case CombineFunction::AddSigned: return a0 + a1 - 0.5;
    case CombineFunction::Interpolate: return a0 * a2 + a1 * (1 - a2);
    case CombineFunction::Subtract: return a0 - a1;
    default: return a0;
    }
}

struct StageSources {
    const std::vector<Vec4>* unit_texels; // Cs/As of every unit at this pixel
    Vec4 primary;
    Vec4 previous;
    Vec4 constant;
};

Vec4 source_value(const plan::CombineArgument& argument, int unit, const StageSources& sources) {
    switch (argument.source) {
    case CombineSource::Texture: return (*sources.unit_texels)[std::size_t(unit)];
    case CombineSource::TextureUnit: return (*sources.unit_texels)[std::size_t(argument.unit)];
    case CombineSource::Constant: return sources.constant;
    case CombineSource::PrimaryColor: return sources.primary;
    case CombineSource::Previous: return sources.previous;
    }
    return sources.previous;
}

Vec4 run_combine(const plan::TextureStage& stage, int unit, const StageSources& sources) {
    Vec4 rgb_args[3], alpha_args[3];
    for (int i = 0; i < 3; ++i) {
        rgb_args[i] = operand_value(source_value(stage.rgb.arguments[std::size_t(i)], unit, sources),
                                    stage.rgb.arguments[std::size_t(i)].operand);
        alpha_args[i] = operand_value(source_value(stage.alpha.arguments[std::size_t(i)], unit, sources),
                                      stage.alpha.arguments[std::size_t(i)].operand);
    }
    Vec4 out;
    if (stage.rgb.function == CombineFunction::Dot3Rgb || stage.rgb.function == CombineFunction::Dot3Rgba) {
        double d = 4 * ((rgb_args[0][0] - 0.5) * (rgb_args[1][0] - 0.5) + (rgb_args[0][1] - 0.5) * (rgb_args[1][1] - 0.5) +
                        (rgb_args[0][2] - 0.5) * (rgb_args[1][2] - 0.5));
        for (int c = 0; c < 3; ++c) out[c] = clamp01(d * stage.rgb.scale);
    } else {
        for (int c = 0; c < 3; ++c)
            out[c] = clamp01(stage.rgb.scale * combine_channel(stage.rgb.function, rgb_args[0][c], rgb_args[1][c], rgb_args[2][c]));
    }
    if (stage.rgb.function == CombineFunction::Dot3Rgba) {
        out[3] = out[0]; // the dot product, scaled by RGB_SCALE as Mesa does
    } else {
        // Alpha operands are SRC_ALPHA or ONE_MINUS_SRC_ALPHA: every channel holds the alpha.
        out[3] = clamp01(stage.alpha.scale *
                         combine_channel(stage.alpha.function, alpha_args[0][3], alpha_args[1][3], alpha_args[2][3]));
    }
    return out;
}

Vec4 run_classic(const plan::TextureStage& stage, TextureFormat format, const Vec4& texel, const StageSources& sources) {
    const Vec4& p = sources.previous;
    const Vec4& c = sources.constant;
    const Vec4& t = texel;
    Vec4 out = p;
    switch (stage.mode) {
    case TexEnvMode::Replace:
        if (format == TextureFormat::Alpha) out = {p[0], p[1], p[2], t[3]};
        else if (!reads_texel_alpha(format)) out = {t[0], t[1], t[2], p[3]};
        else out = t;
        break;
    case TexEnvMode::Modulate:
    case TexEnvMode::Blend:
    case TexEnvMode::Add: {
        bool colour = format != TextureFormat::Alpha;
        for (int k = 0; k < 3 && colour; ++k) {
            if (stage.mode == TexEnvMode::Modulate) out[k] = p[k] * t[k];
            else if (stage.mode == TexEnvMode::Blend) out[k] = p[k] * (1 - t[k]) + c[k] * t[k];
            else out[k] = clamp01(p[k] + t[k]);
        }
        out[3] = p[3] * t[3]; // RGB and L formats read As = 1
        break;
    }
    case TexEnvMode::Decal:
        if (format == TextureFormat::Rgba)
            for (int k = 0; k < 3; ++k) out[k] = p[k] * (1 - t[3]) + t[k] * t[3];
        else if (format == TextureFormat::Rgb)
            for (int k = 0; k < 3; ++k) out[k] = t[k];
        break;
    case TexEnvMode::Combine: break;
    }
    return out;
}

} // namespace

ImageF reference_clamped(const plan::Plan& plan, const Bindings& bindings, int width, int height) {
    return reference_clamped_rows(plan, bindings, width, height, 0, height);
}

// Every pixel is computed from the texels at its own position alone (a copy writes the
// temporary texel the same pixel reads), so a band of rows is computed as in the whole image.
ImageF reference_clamped_rows(const plan::Plan& plan, const Bindings& bindings, int width, int height, int row_begin,
                              int row_end) {
    const std::size_t pixels = std::size_t(width) * std::size_t(row_end - row_begin);
    const bool stores_alpha = has_alpha(plan.framebuffer);
    std::vector<Vec4> framebuffer(pixels, Vec4{0, 0, 0, stores_alpha ? 0.0 : 1.0});
    std::map<std::string, std::vector<Vec4>> temporaries;
    std::map<std::string, TextureFormat> temporary_formats;

    auto texture_texels = [&](const std::string& name) -> std::vector<Vec4> {
        if (auto found = temporaries.find(name); found != temporaries.end()) return found->second;
        const Texture& input = bound_texture(bindings, name, width, height);
        std::vector<Vec4> texels(pixels);
        for (int y = row_begin; y < row_end; ++y)
            for (int x = 0; x < width; ++x)
                texels[std::size_t(y - row_begin) * std::size_t(width) + std::size_t(x)] = texel_value(input, x, y);
        return texels;
    };
    auto format_of = [&](const std::string& name) {
        if (auto found = temporary_formats.find(name); found != temporary_formats.end()) return found->second;
        return bindings.textures.at(name).base_format;
    };

    for (const plan::Step& step : plan.steps) {
        if (const auto* clear = std::get_if<plan::Clear>(&step)) {
            if (clear->color)
                for (auto& pixel : framebuffer)
                    for (int k = 0; k < 4; ++k) pixel[k] = (*clear->color)[std::size_t(k)] / 255.0;
            if (!stores_alpha)
                for (auto& pixel : framebuffer) pixel[3] = 1.0;
            continue;
        }
        if (const auto* copy = std::get_if<plan::Copy>(&step)) {
            std::vector<Vec4> texels = framebuffer;
            for (auto& texel : texels) texel = texel_as_read(copy->format, texel, 0.0, 1.0);
            temporaries[copy->temporary] = std::move(texels);
            temporary_formats[copy->temporary] = copy->format;
            continue;
        }
        const auto& pass = std::get<plan::Pass>(step);
        std::vector<std::vector<Vec4>> unit_textures;
        std::vector<TextureFormat> unit_formats;
        for (const auto& stage : pass.stages) {
            unit_textures.push_back(stage.texture.empty() ? std::vector<Vec4>(pixels, Vec4{1, 1, 1, 1}) : texture_texels(stage.texture));
            unit_formats.push_back(stage.texture.empty() ? TextureFormat::Rgba : format_of(stage.texture));
        }
        const Texture* primary_texture = nullptr;
        if (!pass.primary_color) {
            bool reads_primary = false;
            for (const auto& stage : pass.stages) {
                for (const plan::Combiner* combiner : {&stage.rgb, &stage.alpha})
                    for (const auto& argument : combiner->arguments)
                        reads_primary |= argument.source == CombineSource::PrimaryColor;
            }
            if (!pass.stages.empty() && pass.stages[0].mode != TexEnvMode::Replace) reads_primary = true;
            if (reads_primary && bindings.primary_color) primary_texture = &*bindings.primary_color;
        }
        std::vector<Vec4> at_pixel(pass.stages.size());
        for (int y = row_begin; y < row_end; ++y) {
            const int window_y = height - 1 - y;
            for (int x = 0; x < width; ++x) {
                if (pass.scissor && (x < pass.scissor->x || x >= pass.scissor->x + pass.scissor->width ||
                                     window_y < pass.scissor->y || window_y >= pass.scissor->y + pass.scissor->height))
                    continue;
                const std::size_t index = std::size_t(y - row_begin) * std::size_t(width) + std::size_t(x);
                Vec4 primary{1, 1, 1, 1};
                if (pass.primary_color)
                    for (int k = 0; k < 4; ++k) primary[k] = (*pass.primary_color)[std::size_t(k)] / 255.0;
                else if (primary_texture)
                    primary = texel_value(*primary_texture, x, y);
                for (std::size_t u = 0; u < pass.stages.size(); ++u) at_pixel[u] = unit_textures[u][index];
                Vec4 value = primary;
                for (std::size_t u = 0; u < pass.stages.size(); ++u) {
                    const auto& stage = pass.stages[u];
                    StageSources sources{&at_pixel, primary, value,
                                         Vec4{stage.constant[0] / 255.0, stage.constant[1] / 255.0,
                                              stage.constant[2] / 255.0, stage.constant[3] / 255.0}};
                    value = stage.mode == TexEnvMode::Combine ? run_combine(stage, int(u), sources)
                                                              : run_classic(stage, unit_formats[u], at_pixel[u], sources);
                }
                if (pass.fog) {
                    const double f = fog_factor(*pass.fog, fog_coordinate_at(bindings, width, height, x, y));
                    for (int k = 0; k < 3; ++k) value[k] = fog_blend(f, value[k], pass.fog->color[std::size_t(k)] / 255.0);
                }
                if (pass.alpha_test.enabled &&
                    !alpha_test_passes(pass.alpha_test.function, value[3], pass.alpha_test.reference / 255.0))
                    continue;
                Vec4& destination = framebuffer[index];
                const Vec4 result = pass.blend.enabled && !pass.logic_op ? blend_exact(pass.blend, value, destination) : value;
                for (int k = 0; k < 4; ++k)
                    if (pass.color_mask[std::size_t(k)]) destination[k] = clamp01(result[k]);
                if (!stores_alpha) destination[3] = 1.0;
            }
        }
    }

    ImageF image{width, row_end - row_begin, std::vector<double>(pixels * 4)};
    for (std::size_t i = 0; i < pixels; ++i)
        for (int k = 0; k < 4; ++k) image.rgba[i * 4 + std::size_t(k)] = framebuffer[i][k];
    return image;
}

} // namespace passplan::runtime
