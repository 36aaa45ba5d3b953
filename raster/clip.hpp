#pragma once
// Primitive clipping and the viewport transform (GL ES 1.1 §2.11, §2.12): a triangle in clip
// coordinates becomes the window-space triangles that the rasterizer draws.
//
// The view volume is −w ≤ x, y, z ≤ w. A triangle is clipped against its six planes
// (Sutherland–Hodgman in homogeneous coordinates, so a vertex behind the eye, w ≤ 0, needs no
// special case), and additionally against w ≥ min_clip_w so that no window vertex divides by
// zero. Attributes are interpolated linearly in clip space; the rasterizer then interpolates
// them perspective-correct with the kept w. A cut point is always computed from the inside
// vertex of the cut edge, so an edge shared by two triangles is cut at the same point in both.

#include "raster/raster.hpp"

#include <array>
#include <vector>

namespace passplan::raster {

// The smallest w a clipped vertex may have (the extra clip plane w ≥ min_clip_w).
inline constexpr double min_clip_w = 1e-12;

struct ClipVertex {
    double x = 0, y = 0, z = 0, w = 1;
    std::array<double, 4> color{1, 1, 1, 1};
    std::array<std::array<double, 2>, max_coordinate_sets> texcoord{};
};

// Clips a triangle against the view volume −w ≤ x, y, z ≤ w (Sutherland–Hodgman in
// homogeneous coordinates, attributes interpolated linearly in clip space), then maps to window
// space for a width × height framebuffer (§2.11: x_w = (x/w + 1)·W/2, image y = (1 − y/w)·H/2,
// z_w = (z/w + 1)/2, w kept). Appends the resulting triangles (a fan) to `out`, in the
// input's winding. Throws InputError for a value that is not finite.
void clip_to_window(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, int width, int height,
                    std::vector<std::array<RasterVertex, 3>>& out);

// The viewport transform of one vertex that is inside the view volume (w > 0).
RasterVertex to_window(const ClipVertex& vertex, int width, int height);

} // namespace passplan::raster
