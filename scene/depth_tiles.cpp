#include "scene/depth_tiles.hpp"

#include <algorithm>

namespace passplan::scene {

DepthTiles::DepthTiles(const runtime::Framebuffer& framebuffer)
    : framebuffer_(framebuffer), columns_((framebuffer.width + tile_size - 1) / tile_size),
      rows_((framebuffer.height + tile_size - 1) / tile_size), min_(std::size_t(columns_ * rows_)),
      max_(std::size_t(columns_ * rows_)), stale_(std::size_t(columns_ * rows_), 1) {}

void DepthTiles::mark_written(int y, int x0, int x1) {
    if (x1 <= x0) return;
    const int row = y / tile_size;
    for (int column = x0 / tile_size; column <= (x1 - 1) / tile_size; ++column)
        stale_[std::size_t(row * columns_ + column)] = 1;
}

void DepthTiles::refresh(int tile) {
    const int column = tile % columns_, row = tile / columns_;
    const int x0 = column * tile_size, x1 = std::min(x0 + tile_size, framebuffer_.width);
    const int y0 = row * tile_size, y1 = std::min(y0 + tile_size, framebuffer_.height);
    std::uint32_t low = ~0u, high = 0;
    for (int y = y0; y < y1; ++y) {
        const std::uint32_t* depth = &framebuffer_.depth[std::size_t(y) * std::size_t(framebuffer_.width)];
        for (int x = x0; x < x1; ++x) {
            low = std::min(low, depth[x]);
            high = std::max(high, depth[x]);
        }
    }
    min_[std::size_t(tile)] = low;
    max_[std::size_t(tile)] = high;
    stale_[std::size_t(tile)] = 0;
}

bool DepthTiles::all_fail(int column, int row, CompareFunction function, std::uint32_t low, std::uint32_t high) {
    const int tile = row * columns_ + column;
    if (stale_[std::size_t(tile)]) refresh(tile);
    const std::uint32_t stored_min = min_[std::size_t(tile)], stored_max = max_[std::size_t(tile)];
    switch (function) {
    case CompareFunction::Never: return true;
    case CompareFunction::Less: return low >= stored_max;
    case CompareFunction::Lequal: return low > stored_max;
    case CompareFunction::Equal: return low > stored_max || high < stored_min;
    case CompareFunction::Greater: return high <= stored_min;
    case CompareFunction::Gequal: return high < stored_min;
    case CompareFunction::Notequal:
    case CompareFunction::Always: return false;
    }
    return false;
}

} // namespace passplan::scene
