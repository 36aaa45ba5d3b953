#include "raster/mipmap.hpp"

#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

namespace passplan::raster {
namespace {

runtime::Texture texture_of(int width, int height, const std::vector<runtime::Rgba8>& texels) {
    runtime::Texture texture;
    texture.width = width;
    texture.height = height;
    texture.texels = texels;
    return texture;
}

TEST(MipmapChain, LevelCountsAndSizesHalveDownToOneByOne) {
    EXPECT_EQ(mipmap_level_count(1, 1), 1);
    EXPECT_EQ(mipmap_level_count(2, 1), 2);
    EXPECT_EQ(mipmap_level_count(4, 4), 3);
    EXPECT_EQ(mipmap_level_count(64, 32), 7);
    EXPECT_EQ(mipmap_level_count(1, 16), 5);
    EXPECT_EQ(mipmap_level_count(5, 3), 3); // 5x3, 2x1, 1x1
    EXPECT_EQ(mipmap_level_count(16384, 16384), 15);
    EXPECT_EQ(mipmap_level_size(64, 32, 0), (LevelSize{64, 32}));
    EXPECT_EQ(mipmap_level_size(64, 32, 5), (LevelSize{2, 1}));
    EXPECT_EQ(mipmap_level_size(64, 32, 6), (LevelSize{1, 1}));
    EXPECT_EQ(mipmap_level_size(5, 3, 1), (LevelSize{2, 1}));
    EXPECT_EQ(mipmap_level_size(1, 16, 2), (LevelSize{1, 4}));
    EXPECT_EQ(mipmap_level_size(64, 32, 40), (LevelSize{1, 1}));
}

TEST(MipmapChain, AFourByFourTextureGeneratesItsLevelsByHand) {
    // Red 0..15 row by row; each 2×2 box averages, rounded half up: (0+1+4+5 + 2)/4 = 3 (2.5),
    // (2+3+6+7 + 2)/4 = 5 (4.5), 11 (10.5), 13 (12.5); level 2 (3+5+11+13 + 2)/4 = 8.
    // Green tries the other fractions: 0.25 goes down, 0.75 up. Alpha: 254.25 → 254.
    std::vector<runtime::Rgba8> texels;
    const int green[16] = {1, 0, 1, 1, 0, 0, 1, 0, 9, 9, 8, 8, 9, 9, 8, 7};
    for (int k = 0; k < 16; ++k)
        texels.push_back(runtime::Rgba8{std::uint8_t(k), std::uint8_t(green[k]), 200, std::uint8_t(k == 0 ? 255 : 254)});
    runtime::Texture base = texture_of(4, 4, texels);
    base.base_format = TextureFormat::Rgb;
    const std::vector<runtime::Texture> levels = generate_mipmaps(base);
    ASSERT_EQ(levels.size(), 3u);
    EXPECT_EQ(levels[0].texels, base.texels);
    EXPECT_EQ(levels[1].width, 2);
    EXPECT_EQ(levels[1].height, 2);
    EXPECT_EQ(levels[1].base_format, TextureFormat::Rgb);
    // green boxes: 1+0+0+0 = 1 (0.25 → 0), 1+1+1+0 = 3 (0.75 → 1), 9+9+9+9 = 36 → 9, 8+8+8+7 = 31 (7.75 → 8)
    EXPECT_EQ(levels[1].texels, (std::vector<runtime::Rgba8>{{3, 0, 200, 254}, {5, 1, 200, 254}, {11, 9, 200, 254},
                                                             {13, 8, 200, 254}}));
    // level 2: red 32 + 2 >> 2 = 8; green 0+1+9+8 = 18 (4.5 → 5)
    EXPECT_EQ(levels[2].texels, (std::vector<runtime::Rgba8>{{8, 5, 200, 254}}));
    EXPECT_EQ(levels[2].width, 1);
    EXPECT_EQ(levels[2].height, 1);
}

TEST(MipmapChain, OddAndThinSizes) {
    // An axis of size 1 averages pairs along the other: 4×1 → 2×1 → 1×1.
    const std::vector<runtime::Texture> row = generate_mipmaps(texture_of(4, 1, {{0, 0, 0, 0}, {3, 0, 0, 0}, {10, 0, 0, 0}, {20, 0, 0, 0}}));
    ASSERT_EQ(row.size(), 3u);
    EXPECT_EQ(row[1].texels, (std::vector<runtime::Rgba8>{{2, 0, 0, 0}, {15, 0, 0, 0}})); // 1.5 → 2, 15
    EXPECT_EQ(row[2].texels, (std::vector<runtime::Rgba8>{{9, 0, 0, 0}}));                 // 8.5 → 9
    const std::vector<runtime::Texture> column = generate_mipmaps(texture_of(1, 2, {{1, 0, 0, 0}, {2, 0, 0, 0}}));
    ASSERT_EQ(column.size(), 2u);
    EXPECT_EQ(column[1].texels, (std::vector<runtime::Rgba8>{{2, 0, 0, 0}})); // 1.5 → 2
    // An odd size leaves its last column out: 3×1 → 1×1 averages columns 0 and 1.
    const std::vector<runtime::Texture> odd = generate_mipmaps(texture_of(3, 1, {{10, 0, 0, 0}, {20, 0, 0, 0}, {255, 0, 0, 0}}));
    ASSERT_EQ(odd.size(), 2u);
    EXPECT_EQ(odd[1].texels, (std::vector<runtime::Rgba8>{{15, 0, 0, 0}}));
    // 5×3 → 2×1: rows 0 and 1, columns 0–1 and 2–3; column 4 and row 2 are left out.
    std::vector<runtime::Rgba8> texels;
    for (int k = 0; k < 15; ++k) texels.push_back(runtime::Rgba8{std::uint8_t(k), 0, 0, 0});
    const runtime::Texture next = next_mipmap_level(texture_of(5, 3, texels));
    EXPECT_EQ(next.width, 2);
    EXPECT_EQ(next.height, 1);
    EXPECT_EQ(next.texels, (std::vector<runtime::Rgba8>{{3, 0, 0, 0}, {5, 0, 0, 0}})); // (0+1+5+6)/4, (2+3+7+8)/4
    // A 1×1 texture is its own chain.
    EXPECT_EQ(generate_mipmaps(texture_of(1, 1, {{7, 7, 7, 7}})).size(), 1u);
    EXPECT_THROW(next_mipmap_level(texture_of(1, 1, {{7, 7, 7, 7}})), InputError);
    EXPECT_THROW(next_mipmap_level(texture_of(2, 2, {{7, 7, 7, 7}})), InputError);
}

TEST(MipmapChain, AConstantTextureStaysConstant) {
    const std::vector<runtime::Texture> levels = generate_mipmaps(texture_of(6, 2, std::vector<runtime::Rgba8>(12, {9, 99, 199, 255})));
    ASSERT_EQ(levels.size(), 3u); // 6x2, 3x1, 1x1
    for (const runtime::Texture& level : levels)
        for (const runtime::Rgba8& texel : level.texels) EXPECT_EQ(texel, (runtime::Rgba8{9, 99, 199, 255}));
}

} // namespace
} // namespace passplan::raster
