#include "scene/specialize.hpp"

#include "compiler/classic_modes.hpp"
#include "runtime/combine.hpp"
#include "runtime/executor.hpp"
#include "runtime/float_chain.hpp"
#include "runtime/framebuffer.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::scene {

std::optional<plan::Rgba8> constant_texel(const runtime::Texture& texture) {
    if (texture.texels.empty()) return std::nullopt;
    const plan::Rgba8 first = texture.texels.front();
    for (const plan::Rgba8& texel : texture.texels)
        if (texel != first) return std::nullopt;
    return first;
}

std::optional<plan::Rgba8> constant_vertex_color(const std::vector<std::array<double, 4>>& colors) {
    if (colors.empty()) return std::nullopt;
    for (const auto& color : colors)
        if (color != colors.front()) return std::nullopt;
    plan::Rgba8 code{};
    for (int channel = 0; channel < 4; ++channel) {
        const double scaled = std::clamp(colors.front()[std::size_t(channel)], 0.0, 1.0) * 255.0;
        const double nearest = std::floor(scaled + 0.5);
        // Interpolation reproduces the value to within a few ulps: far from a half, the
        // interpolated colour rounds to the same code.
        if (std::abs(scaled - nearest) > 0.25) return std::nullopt;
        code[std::size_t(channel)] = std::uint8_t(nearest);
    }
    return code;
}

std::optional<plan::Pass> fold_constant_pass(const plan::Pass& pass, const ConstantInputs& inputs,
                                             RoundingModel model) {
    if (pass.stages.empty()) return std::nullopt; // nothing per fragment to fold
    // The float models fog the unrounded colour of the chain, which a folded 8-bit colour is not.
    if (pass.fog && runtime::uses_float_chain(model)) return std::nullopt;
    // A one-pixel plan whose inputs are the constants computes the fragment colour.
    runtime::Bindings bindings;
    for (const plan::TextureStage& stage : pass.stages) {
        if (stage.texture.empty()) continue;
        const auto found = inputs.textures.find(stage.texture);
        if (found == inputs.textures.end()) return std::nullopt;
        const runtime::Texture& constant = *found->second;
        bindings.textures[stage.texture] = runtime::Texture{1, 1, constant.base_format, {constant.texels.front()}};
    }
    plan::Pass unblended = pass;
    unblended.blend = plan::BlendState{};
    unblended.alpha_test = plan::AlphaTest{};
    unblended.stencil = plan::StencilState{};
    unblended.depth = plan::DepthState{};
    unblended.scissor.reset();
    unblended.logic_op.reset();
    unblended.dither = false;
    unblended.color_mask = {true, true, true, true};
    unblended.fog.reset(); // the colour before fog, which the folded pass still applies
    if (!pass.primary_color) {
        if (!inputs.primary) return std::nullopt; // the colour varies per fragment
        unblended.primary_color = inputs.primary;
    }
    auto fragment_colour = [&](const plan::Pass& one) {
        plan::Plan plan;
        plan.rounding = model;
        plan.steps = {one};
        runtime::Framebuffer framebuffer = runtime::make_framebuffer(1, 1, PixelFormat::Rgba8888);
        runtime::ExecuteOptions options;
        options.rounding = model;
        options.fast_paths = false;
        runtime::execute(plan, bindings, framebuffer, options);
        return runtime::read_rgba8(framebuffer).texels.front();
    };
    const plan::Rgba8 colour = fragment_colour(unblended);
    plan::Pass folded = pass;
    folded.stages.clear();
    folded.primary_color = colour;
    return folded;
}

namespace {

// The combine stage a unit performs (classic modes rewritten for the texture's base format).
plan::TextureStage as_combine_stage(const plan::TextureStage& stage, const std::map<std::string, TextureFormat>& formats) {
    if (stage.mode == TexEnvMode::Combine) return stage;
    const auto found = formats.find(stage.texture);
    return classic_as_combine(stage, found == formats.end() ? TextureFormat::Rgba : found->second);
}

bool stage_reads(const plan::TextureStage& combine, CombineSource source) {
    for (const plan::Combiner* half : {&combine.rgb, &combine.alpha})
        for (int i = 0; i < runtime::argument_count(half->function); ++i)
            if (half->arguments[std::size_t(i)].source == source) return true;
    return false;
}

// Whether the unit's inputs other than PREVIOUS are all known constants.
bool inputs_constant_but_previous(const plan::TextureStage& stage, const plan::TextureStage& combine,
                                  const ConstantInputs& inputs) {
    if (stage_reads(combine, CombineSource::TextureUnit)) return false;
    if (stage_reads(combine, CombineSource::Texture) && !inputs.textures.contains(stage.texture)) return false;
    if (stage_reads(combine, CombineSource::PrimaryColor) && !inputs.primary) return false;
    return true;
}

// Runs `stage` over every PREVIOUS value (r = g = b = v, alpha u, for all 256² pairs) and
// tells whether it returns PREVIOUS unchanged.
bool unit_is_identity(const plan::TextureStage& stage, const plan::TextureStage& combine, const ConstantInputs& inputs,
                      RoundingModel model) {
    if (combine.rgb.function == CombineFunction::Dot3Rgb || combine.rgb.function == CombineFunction::Dot3Rgba) return false;
    if (!inputs_constant_but_previous(stage, combine, inputs)) return false;
    constexpr int size = 256;
    runtime::Bindings bindings;
    runtime::Texture previous;
    previous.width = previous.height = size;
    previous.texels.resize(std::size_t(size) * size);
    for (int u = 0; u < size; ++u)
        for (int v = 0; v < size; ++v)
            previous.at(v, u) = plan::Rgba8{std::uint8_t(v), std::uint8_t(v), std::uint8_t(v), std::uint8_t(u)};
    bindings.primary_color = previous;
    plan::Pass pass;
    plan::TextureStage unit = stage;
    if (!stage.texture.empty()) {
        const runtime::Texture& constant = *inputs.textures.at(stage.texture);
        runtime::Texture texture;
        texture.width = texture.height = size;
        texture.base_format = constant.base_format;
        texture.texels.assign(std::size_t(size) * size, constant.texels.front());
        bindings.textures[stage.texture] = texture;
    }
    // The unit reads the constant primary colour, if at all, as its TEXTURE_ENV_COLOR would.
    if (stage_reads(combine, CombineSource::PrimaryColor)) {
        unit = combine;
        unit.constant = *inputs.primary;
        for (plan::Combiner* half : {&unit.rgb, &unit.alpha})
            for (auto& argument : half->arguments) {
                if (argument.source == CombineSource::Constant) return false; // both in one unit: leave it
                if (argument.source == CombineSource::PrimaryColor) argument.source = CombineSource::Constant;
            }
    }
    pass.stages = {unit};
    plan::Plan plan;
    plan.rounding = model;
    plan.uses_primary_color = true;
    plan.steps = {pass};
    runtime::Framebuffer framebuffer = runtime::make_framebuffer(size, size, PixelFormat::Rgba8888);
    runtime::ExecuteOptions options;
    options.rounding = model;
    runtime::execute(plan, bindings, framebuffer, options);
    return runtime::read_rgba8(framebuffer).texels == previous.texels;
}

} // namespace

plan::Pass drop_constant_units(const plan::Pass& pass, const ConstantInputs& inputs,
                               const std::map<std::string, TextureFormat>& base_formats, RoundingModel model) {
    if (pass.fog && runtime::uses_float_chain(model)) return pass; // fog reads the float chain
    std::vector<plan::TextureStage> combines;
    for (const auto& stage : pass.stages) combines.push_back(as_combine_stage(stage, base_formats));
    bool numbered = false; // a unit reads another's texture by number: indices must stay
    for (const auto& combine : combines) numbered = numbered || stage_reads(combine, CombineSource::TextureUnit);
    if (numbered) return pass;

    plan::Pass out = pass;
    // A leading run of constant units is one colour, when nothing after it reads the primary colour.
    std::size_t constant_prefix = 0;
    while (constant_prefix < pass.stages.size() &&
           inputs_constant_but_previous(pass.stages[constant_prefix], combines[constant_prefix], inputs))
        ++constant_prefix;
    bool later_read_primary = false;
    for (std::size_t unit = constant_prefix; unit < combines.size(); ++unit)
        later_read_primary = later_read_primary || stage_reads(combines[unit], CombineSource::PrimaryColor);
    const bool primary_known = pass.primary_color || inputs.primary;
    if (constant_prefix > 0 && constant_prefix < pass.stages.size() && primary_known && !later_read_primary) {
        plan::Pass prefix = pass;
        prefix.stages.assign(pass.stages.begin(), pass.stages.begin() + std::ptrdiff_t(constant_prefix));
        if (auto folded = fold_constant_pass(prefix, inputs, model)) {
            out.primary_color = folded->primary_color;
            out.stages.erase(out.stages.begin(), out.stages.begin() + std::ptrdiff_t(constant_prefix));
            combines.erase(combines.begin(), combines.begin() + std::ptrdiff_t(constant_prefix));
        }
    }
    // Units that give back their PREVIOUS; the last one standing stays if it is the only one.
    for (std::size_t unit = out.stages.size(); unit-- > 0;) {
        if (out.stages.size() == 1) break;
        if (!unit_is_identity(out.stages[unit], combines[unit], inputs, model)) continue;
        out.stages.erase(out.stages.begin() + std::ptrdiff_t(unit));
        combines.erase(combines.begin() + std::ptrdiff_t(unit));
    }
    return out;
}

bool pass_is_identity(const plan::Pass& pass, PixelFormat format, RoundingModel model) {
    if (pass.depth.enabled && pass.depth.write) return false;
    const plan::StencilState& stencil = pass.stencil;
    const bool writes_stencil = stencil.write_mask != 0 && (stencil.fail != StencilOp::Keep ||
                                                            stencil.depth_fail != StencilOp::Keep ||
                                                            stencil.depth_pass != StencilOp::Keep);
    if (stencil.enabled && writes_stencil) return false; // a test alone decides only where the colour goes
    if (pass.fog) return false; // fog varies per fragment: never judged an identity
    if (!pass.stages.empty() || info(format).is_float) return false;
    // Every (colour, alpha) destination code pair, each at all 16 dither positions.
    const int block = pass.dither ? 4 : 1;
    const int size = 256 * block;
    runtime::Framebuffer framebuffer = runtime::make_framebuffer(size, size, format);
    const auto bits = info(format).bits;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const int colour = x / block, alpha = y / block;
            const std::size_t pixel = (std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4;
            for (int channel = 0; channel < 4; ++channel) {
                const int b = bits[std::size_t(channel)];
                if (b == 0) continue;
                const int max = (1 << b) - 1;
                const int value = channel == 3 ? alpha : colour;
                framebuffer.color.set(pixel + std::size_t(channel), std::uint32_t((value * max + 127) / 255));
            }
        }
    const runtime::ColorCodes before = framebuffer.color;
    plan::Pass unconditional = pass;
    unconditional.depth.enabled = false;
    unconditional.stencil = plan::StencilState{};
    plan::Plan plan;
    plan.rounding = model;
    plan.steps = {unconditional};
    runtime::ExecuteOptions options;
    options.rounding = model;
    runtime::execute(plan, runtime::Bindings{}, framebuffer, options);
    return framebuffer.color == before;
}

} // namespace passplan::scene
