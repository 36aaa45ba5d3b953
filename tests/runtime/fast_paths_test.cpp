// The fused passes compute the same bytes as the general stage lists.
#include "runtime/fast_paths.hpp"

#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"

#include <gtest/gtest.h>

#include <random>

namespace passplan::runtime {
namespace {

Texture random_texture(std::mt19937& random, int width, int height, TextureFormat base_format = TextureFormat::Rgba) {
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.base_format = base_format;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (auto& texel : texture.texels)
        for (auto& channel : texel) channel = std::uint8_t(random());
    return texture;
}

plan::TextureStage stage(const std::string& texture, TexEnvMode mode) {
    plan::TextureStage result;
    result.texture = texture;
    result.mode = mode;
    return result;
}

plan::Pass shaped_pass(bool modulate, int blend) {
    plan::Pass pass;
    pass.stages = {stage("A", TexEnvMode::Replace)};
    if (modulate) pass.stages.push_back(stage("B", TexEnvMode::Modulate));
    if (blend > 0) {
        pass.blend.enabled = true;
        const bool add = blend == 1;
        pass.blend.source_rgb = pass.blend.source_alpha = add ? BlendFactor::One : BlendFactor::SrcAlpha;
        pass.blend.destination_rgb = pass.blend.destination_alpha = add ? BlendFactor::One : BlendFactor::OneMinusSrcAlpha;
    }
    return pass;
}

struct Outcome {
    Framebuffer framebuffer;
    ExecuteCounters counters;
};

Outcome run(const plan::Plan& plan, const Bindings& bindings, bool fast_paths, PixelFormat format = PixelFormat::Rgba8888,
            RoundingModel model = RoundingModel::Exact) {
    Outcome outcome{make_framebuffer(71, 13, format), {}};
    // Channels a format does not store hold something other than 0, which both paths keep.
    for (std::size_t i = 0; i < outcome.framebuffer.color.size(); ++i)
        outcome.framebuffer.color.set(i, std::uint32_t(i * 7 % 256));
    // A non-trivial destination: clear, then an unfused pass of noise.
    plan::Plan prepared = plan;
    plan::Pass noise;
    noise.stages = {stage("C", TexEnvMode::Replace)};
    noise.color_mask = {true, true, true, true};
    noise.scissor = plan::Scissor{0, 0, 1000, 1000}; // a test keeps it off the fast path
    prepared.steps.insert(prepared.steps.begin(), noise);
    ExecuteOptions options;
    options.fast_paths = fast_paths;
    options.rounding = model;
    outcome.counters = execute(prepared, bindings, outcome.framebuffer, options);
    return outcome;
}

class FastPaths : public ::testing::Test {
protected:
    void SetUp() override {
        std::mt19937 random(99);
        for (const char* name : {"A", "B", "C"}) bindings.textures[name] = random_texture(random, 71, 13);
        bindings.textures["RGB"] = random_texture(random, 71, 13, TextureFormat::Rgb);
    }
    Bindings bindings;
};

// MODULATE(PREVIOUS, TEXTURE) instead of MODULATE(TEXTURE, PREVIOUS) in unit 1.
plan::Pass swapped_arguments(plan::Pass pass) {
    pass.stages[1].mode = TexEnvMode::Combine;
    std::swap(pass.stages[1].rgb.arguments[0], pass.stages[1].rgb.arguments[1]);
    std::swap(pass.stages[1].alpha.arguments[0], pass.stages[1].alpha.arguments[1]);
    return pass;
}

TEST_F(FastPaths, EveryShapeMatchesTheGeneralPathUnderEveryModelAndEightBitFormat) {
    for (PixelFormat format : {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::L8, PixelFormat::A8})
        for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate, RoundingModel::Swrast,
                                    RoundingModel::Llvmpipe, RoundingModel::Softpipe})
            for (bool modulate : {false, true})
                for (bool swapped : {false, true})
                    for (int blend : {0, 1, 2}) {
                        if (swapped && !modulate) continue;
                        const plan::Pass pass = swapped ? swapped_arguments(shaped_pass(modulate, blend)) : shaped_pass(modulate, blend);
                        plan::Plan plan;
                        plan.steps = {pass, pass};
                        const Outcome fast = run(plan, bindings, true, format, model);
                        const Outcome general = run(plan, bindings, false, format, model);
                        // OVER is fused where the model blends as exact or truncate does.
                        const bool fused = blend != 2 || model == RoundingModel::Exact || model == RoundingModel::Truncate;
                        const std::string where = std::string(info(format).name) + " " + std::string(name_of(model)) +
                                                  (modulate ? " modulate" : "") +
                                                  (swapped ? " swapped" : "") + " blend " + std::to_string(blend);
                        EXPECT_EQ(fast.counters.fast_path_passes, fused ? 2 : 0) << where;
                        EXPECT_EQ(general.counters.fast_path_passes, 0);
                        EXPECT_EQ(fast.counters.fragments_written, general.counters.fragments_written);
                        ASSERT_EQ(fast.framebuffer.color, general.framebuffer.color) << where;
                    }
}

TEST_F(FastPaths, OtherShapesFallBackToTheGeneralPath) {
    auto fused_count = [&](plan::Pass pass, PixelFormat format = PixelFormat::Rgba8888,
                           RoundingModel model = RoundingModel::Exact) {
        plan::Plan plan;
        plan.steps = {pass};
        const Outcome fast = run(plan, bindings, true, format, model);
        const Outcome general = run(plan, bindings, false, format, model);
        EXPECT_EQ(fast.framebuffer.color, general.framebuffer.color);
        return fast.counters.fast_path_passes;
    };
    EXPECT_EQ(fused_count(shaped_pass(true, 2)), 1);
    plan::Pass dithered_over = shaped_pass(true, 2);
    dithered_over.dither = true;
    EXPECT_EQ(fused_count(dithered_over), 0);
    plan::Pass dithered_add = shaped_pass(true, 1);
    dithered_add.dither = true;
    EXPECT_EQ(fused_count(dithered_add), 1); // ADD of whole codes: dithering changes nothing
    plan::Pass rgb_texture = shaped_pass(false, 1);
    rgb_texture.stages[0].texture = "RGB";
    EXPECT_EQ(fused_count(rgb_texture), 0);
    EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgb888), 1);
    for (PixelFormat format : {PixelFormat::Rgb565, PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::Rgba16,
                               PixelFormat::Float32})
        EXPECT_EQ(fused_count(shaped_pass(true, 1), format), 0) << info(format).name;
    // The float-chain models round one product as exact does; their OVER differs.
    for (RoundingModel model : {RoundingModel::Llvmpipe, RoundingModel::Softpipe}) {
        EXPECT_EQ(fused_count(shaped_pass(true, 0), PixelFormat::Rgba8888, model), 1);
        EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgba8888, model), 1);
        EXPECT_EQ(fused_count(shaped_pass(false, 1), PixelFormat::Rgba8888, model), 1);
        EXPECT_EQ(fused_count(shaped_pass(true, 2), PixelFormat::Rgba8888, model), 0);
    }
    EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgba8888, RoundingModel::Truncate), 1);
    EXPECT_EQ(fused_count(shaped_pass(true, 2), PixelFormat::Rgba8888, RoundingModel::Swrast), 0);
    plan::Pass masked = shaped_pass(false, 0);
    masked.color_mask[3] = false;
    EXPECT_EQ(fused_count(masked), 0);
    plan::Pass tested = shaped_pass(false, 0);
    tested.alpha_test.enabled = true;
    EXPECT_EQ(fused_count(tested), 0);
    plan::Pass scaled = shaped_pass(true, 0);
    scaled.stages[1].mode = TexEnvMode::Combine;
    scaled.stages[1].rgb.scale = 2;
    EXPECT_EQ(fused_count(scaled), 0);
    EXPECT_EQ(fused_count(swapped_arguments(shaped_pass(true, 0))), 1); // MODULATE(PREVIOUS, TEXTURE) too
    plan::Pass mixed = swapped_arguments(shaped_pass(true, 0)); // RGB and alpha read them in other orders
    std::swap(mixed.stages[1].alpha.arguments[0], mixed.stages[1].alpha.arguments[1]);
    EXPECT_EQ(fused_count(mixed, PixelFormat::Rgba8888, RoundingModel::Swrast), 0);
    plan::Pass separate = shaped_pass(false, 1);
    separate.blend.destination_alpha = BlendFactor::Zero;
    EXPECT_EQ(fused_count(separate), 0);
}

} // namespace
} // namespace passplan::runtime
