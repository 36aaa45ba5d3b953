// Plan::texture_formats: an input the plan binds RGB is read as an RGB texture, whatever the
// bound image's alpha: classic modes keep the previous alpha, COMBINE reads alpha 1, on
// every path (the general stage lists and the fused passes) alike.
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"

#include <gtest/gtest.h>

#include <string>

namespace passplan::runtime {
namespace {

Texture solid(Rgba8 texel, int width, int height) {
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.texels.assign(std::size_t(width) * std::size_t(height), texel);
    return texture;
}

plan::TextureStage classic(const std::string& texture, TexEnvMode mode) {
    plan::TextureStage stage;
    stage.texture = texture;
    stage.mode = mode;
    return stage;
}

// The first pixel after one pass of `stages` with primary colour (10, 20, 30, 99).
Rgba8 first_pixel(const std::vector<plan::TextureStage>& stages, bool bound_rgb, bool fast_paths) {
    plan::Plan plan;
    plan.textures = {"A", "B"};
    if (bound_rgb) plan.texture_formats = {{"A", TextureFormat::Rgb}, {"B", TextureFormat::Rgb}};
    plan::Pass pass;
    pass.stages = stages;
    pass.primary_color = Rgba8{10, 20, 30, 99};
    plan.steps = {pass};
    Bindings bindings;
    bindings.textures["A"] = solid({200, 100, 50, 7}, 16, 4);
    bindings.textures["B"] = solid({128, 255, 0, 3}, 16, 4);
    Framebuffer framebuffer = make_framebuffer(16, 4, PixelFormat::Rgba8888);
    ExecuteOptions options;
    options.fast_paths = fast_paths;
    execute(plan, bindings, framebuffer, options);
    return Rgba8{std::uint8_t(framebuffer.color[0]), std::uint8_t(framebuffer.color[1]), std::uint8_t(framebuffer.color[2]),
                 std::uint8_t(framebuffer.color[3])};
}

TEST(TextureFormats, AnInputBoundRgbPassesThePreviousAlphaThroughClassicModes) {
    for (bool fast_paths : {false, true}) {
        // REPLACE: the texel's colour; alpha the primary's (RGBA: the texel's).
        EXPECT_EQ(first_pixel({classic("A", TexEnvMode::Replace)}, true, fast_paths), (Rgba8{200, 100, 50, 99}));
        EXPECT_EQ(first_pixel({classic("A", TexEnvMode::Replace)}, false, fast_paths), (Rgba8{200, 100, 50, 7}));
        // REPLACE then MODULATE: A·B, round(200·128/255) = 100, round(100·255/255) = 100;
        // alpha the primary's through both units (RGBA: 7·3/255 rounds to 0).
        EXPECT_EQ(first_pixel({classic("A", TexEnvMode::Replace), classic("B", TexEnvMode::Modulate)}, true, fast_paths),
                  (Rgba8{100, 100, 0, 99}));
        EXPECT_EQ(first_pixel({classic("A", TexEnvMode::Replace), classic("B", TexEnvMode::Modulate)}, false, fast_paths),
                  (Rgba8{100, 100, 0, 0}));
        // ADD: the sum clamped; alpha still the primary's.
        EXPECT_EQ(first_pixel({classic("A", TexEnvMode::Replace), classic("B", TexEnvMode::Add)}, true, fast_paths),
                  (Rgba8{255, 255, 50, 99}));
    }
}

TEST(TextureFormats, ACombineUnitReadsAlphaOneFromAnInputBoundRgb) {
    plan::TextureStage stage;
    stage.texture = "A";
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = CombineFunction::Replace;
    stage.rgb.arguments[0] = {CombineSource::Texture, 0, CombineOperand::SrcColor};
    stage.alpha.function = CombineFunction::Replace;
    stage.alpha.arguments[0] = {CombineSource::Texture, 0, CombineOperand::SrcAlpha};
    for (bool fast_paths : {false, true}) {
        EXPECT_EQ(first_pixel({stage}, true, fast_paths), (Rgba8{200, 100, 50, 255}));
        EXPECT_EQ(first_pixel({stage}, false, fast_paths), (Rgba8{200, 100, 50, 7}));
    }
}

} // namespace
} // namespace passplan::runtime
