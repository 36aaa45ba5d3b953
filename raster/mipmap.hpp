#pragma once
// Mipmap chains (GL ES 1.1 §3.7.7 "Mipmapping", §3.7.10 completeness): the size of each
// level, how many levels a complete chain has, and the levels passplan generates from a base
// image with a 2×2 box filter (docs/rasterizer.md, "Mipmap levels").
//
// A chain is a std::vector<runtime::Texture>, level 0 (the base image) first; a texture
// without mipmaps is a chain of one level. Level k of a W×H base is
// max(1, ⌊W/2^k⌋) × max(1, ⌊H/2^k⌋), and a complete chain ends at 1×1: it has
// q + 1 = ⌊log2 max(W, H)⌋ + 1 levels.

#include "runtime/image.hpp"

#include <vector>

namespace passplan::raster {

struct LevelSize {
    int width = 0, height = 0;
    friend bool operator==(const LevelSize&, const LevelSize&) = default;
};

// The number of levels of a complete chain whose level 0 is width × height (both ≥ 1).
int mipmap_level_count(int width, int height);

// The size level `level` of such a chain must have.
LevelSize mipmap_level_size(int width, int height, int level);

// The level after `level` by the box filter: texel (i, j) is the average of the texels
// (2i + a, 2j + b), a, b ∈ {0, 1}, that the level has along each axis (one along an axis of
// size 1; an odd size's last column or row is left out), per channel, rounded half up:
// (sum + n/2) / n for the n = 4, 2 or 1 texels. Keeps the base format. Throws InputError for
// a 1×1 level, which has no next level.
runtime::Texture next_mipmap_level(const runtime::Texture& level);

// The complete chain generated from `base`: base itself, then each next_mipmap_level down to 1×1.
std::vector<runtime::Texture> generate_mipmaps(const runtime::Texture& base);

} // namespace passplan::raster
