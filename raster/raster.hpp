#pragma once
// Triangle rasterization for the scene renderer (GL ES 1.1 §3.5): which pixels a triangle
// covers, and the depth, colour and texture coordinates of each fragment.
//
// Coverage is decided in exact integer arithmetic: vertices are snapped to 1/256 pixel and
// edge functions are evaluated in int64 at pixel centres, with the top-left fill rule. Two
// triangles that share an edge therefore never both cover a pixel and never leave a gap, and
// a tile of the framebuffer gets exactly the fragments (bit for bit) that the full
// framebuffer would get inside it. The rules are written out in docs/rasterizer.md.

#include "runtime/span.hpp"

#include <array>
#include <cstdint>
#include <functional>

namespace passplan::raster {

inline constexpr int max_coordinate_sets = 4;

// Sub-pixel precision of snapped vertices: 8 bits, 1/256 pixel.
inline constexpr int subpixel_bits = 8;
// Vertices must lie within ±max_raster_coordinate pixels (keeps every edge product in int64).
inline constexpr double max_raster_coordinate = 1 << 20;

// A vertex in window space. x, y are image pixels: x to the right, y DOWN from the top-left
// corner of the framebuffer; pixel (i, j) (column i, row j from the top) has its centre at
// (i + 0.5, j + 0.5). z: window depth in [0,1] (0 near), affine in screen space. w: clip w (> 0),
// 1 for vertices given in pixels; colour and texture coordinates are interpolated perspective-correct.
struct RasterVertex {
    double x = 0, y = 0, z = 0, w = 1;
    std::array<double, 4> color{1, 1, 1, 1};
    std::array<std::array<double, 2>, max_coordinate_sets> texcoord{}; // (s, t) per set
};

// POLYGON_OFFSET_FILL (ES 1.1 §3.5.2 depth offset; §3.5.5 in desktop GL): o = m·factor + r·units;
// both 0 means no offset.
struct PolygonOffset {
    double factor = 0, units = 0;
};

// [x0,x1) × [y0,y1), image rows from the top.
struct RasterRegion {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    bool empty() const { return x0 >= x1 || y0 >= y1; }
    friend bool operator==(const RasterRegion&, const RasterRegion&) = default;
};

struct RasterOptions {
    RasterRegion region;        // fragments outside are not produced (the framebuffer, or a tile of it)
    int depth_bits = 24;        // 0: depth codes not computed (all 0); otherwise 1..32
    PolygonOffset offset;
    int coordinate_sets = 1;    // sets to interpolate (0..max_coordinate_sets); the others hold 0
    bool derivatives = false;   // also the partial derivatives of each interpolated set (mipmapping's λ)
};

// Up to span_capacity horizontally adjacent fragments of one triangle on one row. Lane i is
// pixel (x + i, row).
struct FragmentSpan {
    int row = 0, x = 0, count = 0;
    alignas(64) std::uint32_t depth[runtime::span_capacity];   // depth codes after polygon offset
    alignas(64) double z[runtime::span_capacity];              // window z after offset, clamped to [0,1]
    alignas(64) double color[4][runtime::span_capacity];       // perspective-correct, clamped to [0,1]
    alignas(64) double w[runtime::span_capacity];              // w perspective-correct: 1/(Σ λk/wk), the eye distance
    alignas(64) double s[max_coordinate_sets][runtime::span_capacity];
    alignas(64) double t[max_coordinate_sets][runtime::span_capacity];
    // With RasterOptions::derivatives: ∂s/∂x, ∂s/∂y, ∂t/∂x, ∂t/∂y of each interpolated set at
    // the pixel centre, exact for the perspective-correct formula, per pixel (x right, y down).
    // Unset otherwise.
    alignas(64) double ds_dx[max_coordinate_sets][runtime::span_capacity];
    alignas(64) double ds_dy[max_coordinate_sets][runtime::span_capacity];
    alignas(64) double dt_dx[max_coordinate_sets][runtime::span_capacity];
    alignas(64) double dt_dy[max_coordinate_sets][runtime::span_capacity];
};

// Rasterizes one triangle (either winding; zero-area: nothing), calling `emit` for each span,
// rows top to bottom, left to right. Returns the number of fragments produced.
// Throws InputError for a vertex that is not finite, has w ≤ 0 or lies beyond
// ±max_raster_coordinate, and for options out of range.
std::uint64_t rasterize_triangle(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
                                 const RasterOptions& options, const std::function<void(const FragmentSpan&)>& emit);

// A triangle's bounding box of covered pixels, clipped to region (empty when nothing covered),
// so a renderer can test tiles before rasterizing. Empty is RasterRegion{} (all zero).
RasterRegion triangle_bounds(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, const RasterRegion& region);

// The snapped fixed-point coordinate of a window coordinate: round(v·256), half up.
std::int64_t snap_to_subpixel(double coordinate);

// The doubled area A = (Xb − Xa)(Yc − Ya) − (Yb − Ya)(Xc − Xa) of the snapped triangle, in the
// given winding and image coordinates (y down): positive when a, b, c run clockwise as the image
// is seen, 0 when the triangle covers nothing. What face culling decides by (raster/cull.hpp).
// Throws InputError for a vertex rasterize_triangle would refuse.
std::int64_t snapped_doubled_area(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c);

} // namespace passplan::raster
