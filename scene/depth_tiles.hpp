#pragma once
// The depth range of every 16×16 tile of a depth buffer, kept up to date lazily, so that the
// renderer can tell a triangle is hidden in a whole tile without rasterizing it there.

#include "compiler/gl_enums.hpp"
#include "runtime/image.hpp"

#include <cstdint>
#include <vector>

namespace passplan::scene {

class DepthTiles {
public:
    static constexpr int tile_size = 16;

    explicit DepthTiles(const runtime::Framebuffer& framebuffer);

    int columns() const { return columns_; }
    int rows() const { return rows_; }

    // Pixels [x0, x1) of row y may have new depth values.
    void mark_written(int y, int x0, int x1);

    // Whether every fragment whose depth code lies in [low, high] fails `function` against
    // every depth value of tile (column, row).
    bool all_fail(int column, int row, CompareFunction function, std::uint32_t low, std::uint32_t high);

private:
    void refresh(int tile);

    const runtime::Framebuffer& framebuffer_;
    int columns_ = 0, rows_ = 0;
    std::vector<std::uint32_t> min_, max_;
    std::vector<std::uint8_t> stale_;
};

} // namespace passplan::scene
