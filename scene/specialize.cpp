#include "scene/specialize.hpp"

#include "runtime/executor.hpp"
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
    // A one-pixel plan whose inputs are the constants computes the fragment colour.
    runtime::Bindings bindings;
    for (const plan::TextureStage& stage : pass.stages) {
        if (stage.texture.empty()) continue;
        const auto found = inputs.textures.find(stage.texture);
        if (found == inputs.textures.end()) return std::nullopt;
        runtime::Texture texel = *found->second;
        texel.width = texel.height = 1;
        texel.texels.resize(1);
        bindings.textures[stage.texture] = texel;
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

bool pass_is_identity(const plan::Pass& pass, PixelFormat format, RoundingModel model) {
    if (pass.depth.enabled && pass.depth.write) return false;
    if (pass.stencil.enabled) return false;
    if (!pass.stages.empty() || info(format).is_float) return false;
    // Every (colour, alpha) destination code pair, each at all 16 dither positions.
    const int block = pass.dither ? 4 : 1;
    const int size = 256 * block;
    runtime::Framebuffer framebuffer = runtime::make_framebuffer(size, size, format);
    const auto bits = info(format).bits;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const int colour = x / block, alpha = y / block;
            std::uint16_t* pixel = &framebuffer.color[(std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4];
            for (int channel = 0; channel < 4; ++channel) {
                const int b = bits[std::size_t(channel)];
                if (b == 0) continue;
                const int max = (1 << b) - 1;
                const int value = channel == 3 ? alpha : colour;
                pixel[channel] = std::uint16_t((value * max + 127) / 255);
            }
        }
    const std::vector<std::uint16_t> before = framebuffer.color;
    plan::Pass unconditional = pass;
    unconditional.depth.enabled = false;
    plan::Plan plan;
    plan.rounding = model;
    plan.steps = {unconditional};
    runtime::ExecuteOptions options;
    options.rounding = model;
    runtime::execute(plan, runtime::Bindings{}, framebuffer, options);
    return framebuffer.color == before;
}

} // namespace passplan::scene
