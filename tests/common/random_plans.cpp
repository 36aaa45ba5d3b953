#include "tests/common/random_plans.hpp"

#include "compiler/base_format.hpp"
#include "compiler/gl_enums.hpp"

#include <string>
#include <utility>
#include <vector>

namespace passplan::test_support {

runtime::Texture random_texture(Random& random, int size, TextureFormat format) {
    runtime::Texture texture;
    texture.width = texture.height = size;
    texture.base_format = format;
    texture.texels.resize(std::size_t(size) * std::size_t(size));
    for (auto& texel : texture.texels) texel = {random.code(), random.code(), random.code(), random.code()};
    return texture;
}

namespace {

void add_depth_stencil(Random& random, plan::Pass& pass) {
    static constexpr CompareFunction compares[] = {CompareFunction::Never,   CompareFunction::Less,
                                                   CompareFunction::Equal,   CompareFunction::Lequal,
                                                   CompareFunction::Greater, CompareFunction::Notequal,
                                                   CompareFunction::Gequal,  CompareFunction::Always};
    static constexpr StencilOp ops[] = {StencilOp::Keep, StencilOp::Zero,     StencilOp::Replace,  StencilOp::Incr,
                                        StencilOp::Decr, StencilOp::Invert,   StencilOp::IncrWrap, StencilOp::DecrWrap};
    static constexpr double depths[] = {0.0, 0.25, 0.5, 0.75, 1.0};
    if (random.chance(0.3)) {
        pass.stencil.enabled = true;
        pass.stencil.function = random.pick(compares);
        pass.stencil.reference = random.code();
        pass.stencil.value_mask = random.chance(0.7) ? 0xFFu : random.code();
        pass.stencil.write_mask = random.chance(0.7) ? 0xFFu : random.code();
        pass.stencil.fail = random.pick(ops);
        pass.stencil.depth_fail = random.pick(ops);
        pass.stencil.depth_pass = random.pick(ops);
    }
    if (random.chance(0.3)) {
        pass.depth.enabled = true;
        pass.depth.function = random.pick(compares);
        pass.depth.write = random.chance(0.7);
        pass.depth.quad_depth = random.pick(depths);
    }
}

} // namespace

// A random plan over textures A, B, C (and the temporaries its copies make).
// Fog of every mode: LINEAR over a random part of [−0.25, 1.25] (either direction, sometimes
// narrow), EXP and EXP2 of densities up to 6, a random fog colour.
plan::FogState random_fog(Random& random) {
    static constexpr FogMode modes[] = {FogMode::Linear, FogMode::Exp, FogMode::Exp2};
    plan::FogState fog;
    fog.mode = random.pick(modes);
    auto coordinate = [&] { return -0.25 + 1.5 * random.below(1025) / 1024.0; };
    fog.start = coordinate();
    fog.end = random.chance(0.2) ? fog.start + (random.chance(0.5) ? 1 : -1) / 512.0 : coordinate();
    if (fog.end == fog.start) fog.end = fog.start + 0.5;
    fog.density = random.chance(0.1) ? 0.0 : 6.0 * random.below(1025) / 1024.0;
    fog.color = {random.code(), random.code(), random.code(), random.code()};
    return fog;
}

plan::Plan random_plan(Random& random, PixelFormat format, const RandomPlanOptions& options) {
    static constexpr CombineFunction rgb_functions[] = {
        CombineFunction::Replace,  CombineFunction::Modulate,    CombineFunction::Add,     CombineFunction::AddSigned,
        CombineFunction::Interpolate, CombineFunction::Subtract, CombineFunction::Dot3Rgb, CombineFunction::Dot3Rgba};
    static constexpr CombineFunction alpha_functions[] = {CombineFunction::Replace,   CombineFunction::Modulate,
                                                          CombineFunction::Add,       CombineFunction::AddSigned,
                                                          CombineFunction::Interpolate, CombineFunction::Subtract};
    static constexpr CombineOperand rgb_operands[] = {CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor,
                                                      CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha};
    static constexpr CombineOperand alpha_operands[] = {CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha};
    static constexpr TexEnvMode classic_modes[] = {TexEnvMode::Replace, TexEnvMode::Modulate, TexEnvMode::Decal,
                                                   TexEnvMode::Blend, TexEnvMode::Add};
    static constexpr BlendFactor factors[] = {
        BlendFactor::Zero,          BlendFactor::One,           BlendFactor::SrcColor,
        BlendFactor::OneMinusSrcColor, BlendFactor::SrcAlpha,   BlendFactor::OneMinusSrcAlpha,
        BlendFactor::DstAlpha,      BlendFactor::OneMinusDstAlpha, BlendFactor::DstColor,
        BlendFactor::OneMinusDstColor, BlendFactor::SrcAlphaSaturate, BlendFactor::ConstantColor,
        BlendFactor::OneMinusConstantColor, BlendFactor::ConstantAlpha, BlendFactor::OneMinusConstantAlpha};
    static constexpr BlendEquation equations[] = {BlendEquation::Add, BlendEquation::Add, BlendEquation::Subtract,
                                                  BlendEquation::ReverseSubtract, BlendEquation::Min,
                                                  BlendEquation::Max};
    static constexpr CompareFunction compares[] = {CompareFunction::Less,    CompareFunction::Greater,
                                                   CompareFunction::Gequal,  CompareFunction::Lequal,
                                                   CompareFunction::Notequal, CompareFunction::Always};
    static constexpr TextureFormat copy_formats[] = {TextureFormat::Rgba, TextureFormat::Rgb, TextureFormat::Alpha,
                                                     TextureFormat::Luminance, TextureFormat::LuminanceAlpha};
    static constexpr LogicOp logic_ops[] = {LogicOp::Copy, LogicOp::Xor, LogicOp::Clear, LogicOp::Noop};

    plan::Plan plan;
    plan.framebuffer = format;
    if (options.depth_stencil) {
        plan.depth_bits = 24;
        plan.stencil_bits = 8;
    }
    plan.uses_primary_color = true;
    plan.textures = {"A", "B", "C"};
    std::vector<std::string> textures = plan.textures;
    if (random.chance(0.2)) plan.steps.push_back(plan::Clear{plan::Rgba8{random.code(), random.code(), random.code(), random.code()}, {}, {}});
    const int passes = 1 + int(random.below(4));
    for (int p = 0; p < passes; ++p) {
        if (p > 0 && random.chance(0.3)) {
            TextureFormat copy_format = random.pick(copy_formats);
            if (!can_copy(format, copy_format)) copy_format = format == PixelFormat::A8 ? TextureFormat::Alpha : TextureFormat::Luminance;
            const std::string name = "$t" + std::to_string(p);
            plan.steps.push_back(plan::Copy{name, copy_format, ""});
            textures.push_back(name);
        }
        plan::Pass pass;
        const int units = int(random.below(4));
        for (int u = 0; u < units; ++u) {
            plan::TextureStage stage;
            if (random.chance(0.85)) stage.texture = textures[random.below(std::uint32_t(textures.size()))];
            stage.constant = {random.code(), random.code(), random.code(), random.code()};
            if (!stage.texture.empty() && random.chance(0.2)) {
                stage.mode = random.pick(classic_modes);
            } else {
                stage.mode = TexEnvMode::Combine;
                auto argument = [&](bool alpha) {
                    plan::CombineArgument a;
                    std::vector<CombineSource> sources{CombineSource::Constant, CombineSource::PrimaryColor,
                                                       CombineSource::Previous};
                    if (!stage.texture.empty()) sources.push_back(CombineSource::Texture);
                    std::vector<int> others;
                    for (int k = 0; k < u; ++k)
                        if (!pass.stages[std::size_t(k)].texture.empty()) others.push_back(k);
                    if (!others.empty()) sources.push_back(CombineSource::TextureUnit);
                    a.source = sources[random.below(std::uint32_t(sources.size()))];
                    if (a.source == CombineSource::TextureUnit) a.unit = others[random.below(std::uint32_t(others.size()))];
                    a.operand = alpha ? random.pick(alpha_operands) : random.pick(rgb_operands);
                    return a;
                };
                stage.rgb.function = random.pick(rgb_functions);
                stage.alpha.function = random.pick(alpha_functions);
                for (auto& a : stage.rgb.arguments) a = argument(false);
                for (auto& a : stage.alpha.arguments) a = argument(true);
                const int scales[] = {1, 1, 2, 4};
                stage.rgb.scale = random.pick(scales);
                stage.alpha.scale = random.pick(scales);
            }
            pass.stages.push_back(stage);
        }
        if (random.chance(0.5)) pass.primary_color = plan::Rgba8{random.code(), random.code(), random.code(), random.code()};
        if (random.chance(0.65)) {
            pass.blend.enabled = true;
            auto factor = [&](bool destination) {
                BlendFactor picked = random.pick(factors);
                while (options.es_blend_factors && (is_constant_blend_factor(picked) ||
                                                    (destination && picked == BlendFactor::SrcAlphaSaturate)))
                    picked = random.pick(factors);
                return picked;
            };
            pass.blend.source_rgb = factor(false);
            pass.blend.destination_rgb = factor(true);
            pass.blend.source_alpha = random.chance(0.5) ? pass.blend.source_rgb : factor(false);
            pass.blend.destination_alpha = random.chance(0.5) ? pass.blend.destination_rgb : factor(true);
            pass.blend.equation_rgb = random.pick(equations);
            pass.blend.equation_alpha = random.chance(0.5) ? pass.blend.equation_rgb : random.pick(equations);
            pass.blend.constant = {random.code(), random.code(), random.code(), random.code()};
        }
        pass.dither = random.chance(0.3);
        if (random.chance(0.1)) for (auto& write : pass.color_mask) write = random.chance(0.6);
        if (random.chance(0.1)) {
            pass.alpha_test.enabled = true;
            pass.alpha_test.function = random.pick(compares);
            pass.alpha_test.reference = random.code();
        }
        if (random.chance(0.1)) pass.scissor = plan::Scissor{int(random.below(8)), int(random.below(8)), 4, 6};
        if (random.chance(0.04) && format != PixelFormat::Float32) pass.logic_op = random.pick(logic_ops);
        if (options.depth_stencil) add_depth_stencil(random, pass);
        if (options.fog && random.chance(0.3)) pass.fog = random_fog(random);
        plan.steps.push_back(std::move(pass));
    }
    return plan;
}


} // namespace passplan::test_support
