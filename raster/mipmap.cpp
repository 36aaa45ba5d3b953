#include "raster/mipmap.hpp"

#include "support/diagnostic.hpp"

#include <algorithm>
#include <cstdint>

namespace passplan::raster {

int mipmap_level_count(int width, int height) {
    int largest = std::max(width, height), count = 1;
    while (largest > 1) {
        largest /= 2;
        ++count;
    }
    return count;
}

LevelSize mipmap_level_size(int width, int height, int level) {
    // Shifting by 31 or more is undefined; every size is 1 well before that.
    const int shift = std::min(level, 30);
    return LevelSize{std::max(1, width >> shift), std::max(1, height >> shift)};
}

runtime::Texture next_mipmap_level(const runtime::Texture& level) {
    if (level.width <= 0 || level.height <= 0 ||
        level.texels.size() != std::size_t(level.width) * std::size_t(level.height))
        throw InputError("mipmap: the level's size does not match its texels");
    if (level.width == 1 && level.height == 1) throw InputError("mipmap: a 1x1 level has no next level");
    runtime::Texture next;
    const LevelSize size = mipmap_level_size(level.width, level.height, 1);
    next.width = size.width;
    next.height = size.height;
    next.base_format = level.base_format;
    next.texels.resize(std::size_t(next.width) * std::size_t(next.height));
    // Along an axis of size 1 the box is one texel wide: the same texel twice.
    const int step_x = level.width > 1 ? 1 : 0, step_y = level.height > 1 ? 1 : 0;
    const int count = (1 + step_x) * (1 + step_y);
    const int shift = step_x + step_y; // count = 2^shift
    for (int y = 0; y < next.height; ++y) {
        const int y0 = (1 + step_y) * y, y1 = y0 + step_y;
        for (int x = 0; x < next.width; ++x) {
            const int x0 = (1 + step_x) * x, x1 = x0 + step_x;
            runtime::Rgba8& out = next.at(x, y);
            for (std::size_t channel = 0; channel < 4; ++channel) {
                int sum = level.at(x0, y0)[channel];
                if (step_x) sum += level.at(x1, y0)[channel];
                if (step_y) sum += level.at(x0, y1)[channel];
                if (step_x && step_y) sum += level.at(x1, y1)[channel];
                out[channel] = std::uint8_t((sum + count / 2) >> shift);
            }
        }
    }
    return next;
}

std::vector<runtime::Texture> generate_mipmaps(const runtime::Texture& base) {
    std::vector<runtime::Texture> levels{base};
    const int count = mipmap_level_count(base.width, base.height);
    levels.reserve(std::size_t(count));
    while (int(levels.size()) < count) levels.push_back(next_mipmap_level(levels.back()));
    return levels;
}

} // namespace passplan::raster
