#include "runtime/framebuffer.hpp"

#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

namespace passplan::runtime {
namespace {

template <class Function> std::string error_of(Function&& function) {
    try {
        function();
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "no error";
}

TEST(Framebuffer, MakeHoldsClearedState) {
    const Framebuffer framebuffer = make_framebuffer(3, 2, PixelFormat::Rgb565, 16, 4);
    EXPECT_EQ(framebuffer.color.size(), 24u);
    EXPECT_TRUE(framebuffer.color_float.empty());
    EXPECT_EQ(framebuffer.depth, std::vector<std::uint32_t>(6, 65535));
    EXPECT_EQ(framebuffer.stencil, std::vector<std::uint8_t>(6, 0));
    EXPECT_TRUE(make_framebuffer(2, 2, PixelFormat::Rgba8888).depth.empty());
    EXPECT_EQ(make_framebuffer(2, 1, PixelFormat::Float32).color_float.size(), 8u);
}

TEST(Framebuffer, MakeRejectsBadSizes) {
    EXPECT_EQ(error_of([] { make_framebuffer(0, 4, PixelFormat::Rgba8888); }),
              "framebuffer size 0x4 is not between 1x1 and 16384x16384");
    EXPECT_EQ(error_of([] { make_framebuffer(4, 4, PixelFormat::Rgba8888, 32); }),
              "depth buffer of 32 bits: use 0, 16 or 24");
    EXPECT_EQ(error_of([] { make_framebuffer(4, 4, PixelFormat::Rgba8888, 0, 9); }),
              "stencil buffer of 9 bits: use 0 to 8");
}

TEST(Framebuffer, ClearConvertsLikeAFragment) {
    Framebuffer framebuffer = make_framebuffer(4, 4, PixelFormat::Rgb565, 24, 8);
    plan::Clear clear;
    clear.color = Rgba8{200, 200, 100, 50};
    clear.depth = 0.5;
    clear.stencil = 0x1FF;
    clear_framebuffer(framebuffer, clear, RoundingModel::Exact, false);
    // 200·31/255 = 24.3 → 24; 200·63/255 = 49.4 → 49; 100·31/255 = 12.2 → 12; no alpha stored.
    EXPECT_EQ(framebuffer.color[0], 24);
    EXPECT_EQ(framebuffer.color[1], 49);
    EXPECT_EQ(framebuffer.color[2], 12);
    EXPECT_EQ(framebuffer.color[3], 0);
    EXPECT_EQ(framebuffer.depth[5], 8388608u);
    EXPECT_EQ(framebuffer.stencil[5], 0xFF);
    // Dithered: red c = 24.31: up where (t + ½)/16 < 0.31, t ≤ 4 — 5 of the 16 pixels.
    clear_framebuffer(framebuffer, clear, RoundingModel::Exact, true);
    int raised = 0;
    for (std::size_t pixel = 0; pixel < 16; ++pixel) raised += framebuffer.color[pixel * 4] == 25;
    EXPECT_EQ(raised, 5);
    // The bottom-left pixel is window (0, 0), threshold 0: raised.
    EXPECT_EQ(framebuffer.color[(3 * 4 + 0) * 4], 25);
}

TEST(Framebuffer, ClearRectangleLeavesTheRest) {
    Framebuffer framebuffer = make_framebuffer(3, 1, PixelFormat::L8);
    plan::Clear clear;
    clear.color = Rgba8{90, 10, 10, 10};
    clear_rectangle(framebuffer, clear, RoundingModel::Exact, false, 1, 0, 2, 1);
    EXPECT_EQ(framebuffer.color.to_words(), (std::vector<std::uint16_t>{0, 0, 0, 0, 90, 90, 90, 0, 0, 0, 0, 0}));
}

TEST(Framebuffer, CopyReadsLikeReadPixels) {
    Framebuffer framebuffer = make_framebuffer(2, 1, PixelFormat::Rgb565);
    framebuffer.color.assign({10, 20, 31, 0, 16, 63, 0, 0});
    const Texture rgb = copy_to_texture(framebuffer, TextureFormat::Rgb, RoundingModel::Exact);
    EXPECT_EQ(rgb.texels[0], (Rgba8{82, 81, 255, 255}));
    EXPECT_EQ(rgb.texels[1], (Rgba8{132, 255, 0, 255}));
    const Texture luminance = copy_to_texture(framebuffer, TextureFormat::Luminance, RoundingModel::Truncate);
    EXPECT_EQ(luminance.base_format, TextureFormat::Luminance);
    EXPECT_EQ(luminance.texels[1], (Rgba8{131, 131, 131, 255})); // L takes R
    EXPECT_EQ(error_of([&] { copy_to_texture(framebuffer, TextureFormat::Rgba, RoundingModel::Exact, "T1"); }),
              "copy to 'T1' as RGBA: a rgb565 framebuffer allows only LUMINANCE, RGB");

    Framebuffer rgba = make_framebuffer(1, 1, PixelFormat::Rgba4444);
    rgba.color.assign({15, 0, 7, 8});
    EXPECT_EQ(copy_to_texture(rgba, TextureFormat::Alpha, RoundingModel::Exact).texels[0], (Rgba8{0, 0, 0, 136}));
    EXPECT_EQ(copy_to_texture(rgba, TextureFormat::LuminanceAlpha, RoundingModel::Exact).texels[0],
              (Rgba8{255, 255, 255, 136}));
    EXPECT_TRUE(can_copy(PixelFormat::A8, TextureFormat::Alpha));
    EXPECT_FALSE(can_copy(PixelFormat::A8, TextureFormat::Luminance));
    EXPECT_FALSE(can_copy(PixelFormat::L8, TextureFormat::Rgb));
}

TEST(Framebuffer, ReadBacks) {
    Framebuffer framebuffer = make_framebuffer(1, 1, PixelFormat::Rgba5551);
    framebuffer.color.assign({31, 16, 0, 1});
    EXPECT_EQ(read_rgba8(framebuffer).texels[0], (Rgba8{255, 132, 0, 255}));
    const ImageF normalized = read_normalized(framebuffer);
    EXPECT_DOUBLE_EQ(normalized.at(0, 0, 1), 16.0 / 31.0);
    EXPECT_DOUBLE_EQ(normalized.at(0, 0, 3), 1.0);

    Framebuffer no_alpha = make_framebuffer(1, 1, PixelFormat::Rgb888);
    no_alpha.color.assign({1, 2, 3, 0});
    EXPECT_EQ(read_rgba8(no_alpha).texels[0], (Rgba8{1, 2, 3, 255}));
    EXPECT_DOUBLE_EQ(read_normalized(no_alpha).at(0, 0, 3), 1.0);

    Framebuffer alpha_only = make_framebuffer(1, 1, PixelFormat::A8);
    alpha_only.color.assign({0, 0, 0, 51});
    EXPECT_EQ(read_rgba8(alpha_only).texels[0], (Rgba8{0, 0, 0, 51}));
    EXPECT_DOUBLE_EQ(read_normalized(alpha_only).at(0, 0, 3), 0.2);

    Framebuffer floats = make_framebuffer(1, 1, PixelFormat::Float32);
    floats.color_float = {0.5f, 1.5f, -1.0f, 0.25f};
    EXPECT_EQ(read_rgba8(floats).texels[0], (Rgba8{128, 255, 0, 64}));
    EXPECT_DOUBLE_EQ(read_normalized(floats).at(0, 0, 1), 1.5); // as stored
}

} // namespace
} // namespace passplan::runtime
