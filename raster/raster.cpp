#include "raster/raster.hpp"

#include "runtime/fragment_ops.hpp"
#include "runtime/unorm.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace passplan::raster {
namespace {

constexpr std::int64_t subpixel_one = std::int64_t(1) << subpixel_bits; // one pixel, 256
constexpr std::int64_t subpixel_half = subpixel_one / 2;                // a pixel centre's offset

// Floor and ceiling of n / d for d > 0 (C++ division truncates towards zero).
std::int64_t floor_div(std::int64_t n, std::int64_t d) {
    const std::int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return -floor_div(-n, d); }

// E(P) = dx·(Py − y0) − dy·(Px − x0): twice the signed area of (origin, origin + d, P), positive
// on the triangle's side once the triangle is oriented so its area is positive. A pixel
// centre is covered when E ≥ threshold: 0 on a top or left edge (a centre exactly on it is
// inside), 1 otherwise (such a centre belongs to the neighbour across the edge).
struct Edge {
    std::int64_t dx = 0, dy = 0, x0 = 0, y0 = 0;
    std::int64_t threshold = 0;

    // E at the centre of pixel (column, row); exact (|E| < 2^59 within the coordinate limit).
    std::int64_t at(std::int64_t column, std::int64_t row) const {
        const std::int64_t px = column * subpixel_one + subpixel_half;
        const std::int64_t py = row * subpixel_one + subpixel_half;
        return dx * (py - y0) - dy * (px - x0);
    }
    // E grows by this much from one column to the next.
    std::int64_t column_step() const { return -dy * subpixel_one; }
};

Edge make_edge(std::int64_t from_x, std::int64_t from_y, std::int64_t to_x, std::int64_t to_y) {
    Edge edge;
    edge.dx = to_x - from_x;
    edge.dy = to_y - from_y;
    edge.x0 = from_x;
    edge.y0 = from_y;
    // With y down and the interior on the side where E > 0, the inward normal is (−dy, dx):
    // a top edge is horizontal with the interior below it (dy = 0, dx > 0); a left edge has
    // the interior to its right (dy < 0).
    const bool top = edge.dy == 0 && edge.dx > 0;
    const bool left = edge.dy < 0;
    edge.threshold = (top || left) ? 0 : 1;
    return edge;
}

void check_vertex(const RasterVertex& vertex) {
    bool finite = std::isfinite(vertex.x) && std::isfinite(vertex.y) && std::isfinite(vertex.z) &&
                  std::isfinite(vertex.w);
    for (double channel : vertex.color) finite = finite && std::isfinite(channel);
    for (const auto& set : vertex.texcoord) finite = finite && std::isfinite(set[0]) && std::isfinite(set[1]);
    if (!finite) throw InputError("rasterizer: a vertex value is not finite");
    if (!(vertex.w > 0)) throw InputError("rasterizer: vertex w must be > 0");
    if (std::abs(vertex.x) > max_raster_coordinate || std::abs(vertex.y) > max_raster_coordinate)
        throw InputError("rasterizer: a vertex lies beyond ±1048576 pixels");
}

// Twice the signed area of the snapped triangle (x[k], y[k]), exact: |A| < 2^59 within the
// coordinate limit.
std::int64_t signed_doubled_area(const std::int64_t (&x)[3], const std::int64_t (&y)[3]) {
    return (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
}

// What coverage needs: the snapped triangle, oriented so that its area is positive, its
// three edges (edge k is opposite vertex k) and the pixel-centre bounding box.
struct TriangleSetup {
    const RasterVertex* vertex[3] = {};
    std::int64_t x[3] = {}, y[3] = {};
    std::int64_t doubled_area = 0; // 0: nothing is covered
    Edge edge[3];
    std::int64_t first_row = 0, last_row = -1, first_column = 0, last_column = -1; // inclusive
};

TriangleSetup set_up(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c) {
    check_vertex(a);
    check_vertex(b);
    check_vertex(c);
    TriangleSetup setup;
    setup.vertex[0] = &a;
    setup.vertex[1] = &b;
    setup.vertex[2] = &c;
    for (int k = 0; k < 3; ++k) {
        setup.x[k] = snap_to_subpixel(setup.vertex[k]->x);
        setup.y[k] = snap_to_subpixel(setup.vertex[k]->y);
    }
    std::int64_t area = signed_doubled_area(setup.x, setup.y);
    if (area == 0) return setup;
    if (area < 0) { // the other winding: swap b and c so that the interior is where E > 0
        std::swap(setup.vertex[1], setup.vertex[2]);
        std::swap(setup.x[1], setup.x[2]);
        std::swap(setup.y[1], setup.y[2]);
        area = -area;
    }
    setup.doubled_area = area;
    for (int k = 0; k < 3; ++k) {
        const int from = (k + 1) % 3, to = (k + 2) % 3;
        setup.edge[k] = make_edge(setup.x[from], setup.y[from], setup.x[to], setup.y[to]);
    }
    const auto [min_x, max_x] = std::minmax({setup.x[0], setup.x[1], setup.x[2]});
    const auto [min_y, max_y] = std::minmax({setup.y[0], setup.y[1], setup.y[2]});
    setup.first_column = ceil_div(min_x - subpixel_half, subpixel_one);
    setup.last_column = floor_div(max_x - subpixel_half, subpixel_one);
    setup.first_row = ceil_div(min_y - subpixel_half, subpixel_one);
    setup.last_row = floor_div(max_y - subpixel_half, subpixel_one);
    return setup;
}

// The covered columns of one row, [first, last] inclusive (first > last: none), within the
// columns [lowest, highest]. Each edge's condition E ≥ threshold is linear in the column, so
// it bounds the column from one side; the bounds are exact integer divisions.
struct ColumnRange {
    std::int64_t first = 0, last = -1;
};

ColumnRange covered_columns(const TriangleSetup& setup, std::int64_t row, std::int64_t lowest, std::int64_t highest) {
    ColumnRange range{lowest, highest};
    for (const Edge& edge : setup.edge) {
        const std::int64_t at_lowest = edge.at(lowest, row);
        const std::int64_t step = edge.column_step();
        // E(lowest + n) = at_lowest + step·n ≥ threshold
        if (step > 0) {
            range.first = std::max(range.first, lowest + ceil_div(edge.threshold - at_lowest, step));
        } else if (step < 0) {
            range.last = std::min(range.last, lowest + floor_div(at_lowest - edge.threshold, -step));
        } else if (at_lowest < edge.threshold) {
            return ColumnRange{};
        }
        if (range.first > range.last) return ColumnRange{};
    }
    return range;
}

// The rows and columns of the bounding box that lie in `region`, as inclusive bounds.
struct PixelBox {
    std::int64_t first_row, last_row, first_column, last_column;
};

PixelBox clip_box(const TriangleSetup& setup, const RasterRegion& region) {
    return PixelBox{std::max<std::int64_t>(setup.first_row, region.y0), std::min<std::int64_t>(setup.last_row, region.y1 - 1),
                    std::max<std::int64_t>(setup.first_column, region.x0),
                    std::min<std::int64_t>(setup.last_column, region.x1 - 1)};
}

// Per-triangle constants of attribute interpolation.
struct Interpolants {
    double z_base = 0, z_delta_b = 0, z_delta_c = 0; // z = z_a + λb·(z_b − z_a) + λc·(z_c − z_a)
    double offset = 0;                                // polygon offset added to z
    double inverse_w[3] = {};
    double color_base[4] = {}, color_delta_b[4] = {}, color_delta_c[4] = {};
    double coord_base[max_coordinate_sets][2] = {}, coord_delta_b[max_coordinate_sets][2] = {},
           coord_delta_c[max_coordinate_sets][2] = {};
    // p_k = E_k / w_k changes by dp_dx[k] per pixel to the right and dp_dy[k] per pixel down
    // (E_k by −256·d_y and 256·d_x of its edge); the sums are those of p_a + p_b + p_c.
    double dp_dx[3] = {}, dp_dy[3] = {};
    double sum_dp_dx = 0, sum_dp_dy = 0;
};

// §3.5.2: o = m·factor + r·units, m = max(|∂z/∂x|, |∂z/∂y|) over the snapped triangle (the
// spec's permitted approximation of the gradient's length), r = one depth code.
double polygon_offset(const TriangleSetup& setup, const PolygonOffset& offset, int depth_bits) {
    const RasterVertex& a = *setup.vertex[0];
    const RasterVertex& b = *setup.vertex[1];
    const RasterVertex& c = *setup.vertex[2];
    const double zb = b.z - a.z, zc = c.z - a.z;
    const double xb = double(setup.x[1] - setup.x[0]), yb = double(setup.y[1] - setup.y[0]);
    const double xc = double(setup.x[2] - setup.x[0]), yc = double(setup.y[2] - setup.y[0]);
    const double per_pixel = double(subpixel_one) / double(setup.doubled_area);
    const double dz_dx = (zb * yc - zc * yb) * per_pixel;
    const double dz_dy = (zc * xb - zb * xc) * per_pixel;
    const double slope = std::max(std::abs(dz_dx), std::abs(dz_dy));
    const double resolution = depth_bits > 0 ? 1.0 / double(runtime::code_max(depth_bits)) : 0.0;
    return slope * offset.factor + resolution * offset.units;
}

Interpolants make_interpolants(const TriangleSetup& setup, const RasterOptions& options) {
    const RasterVertex& a = *setup.vertex[0];
    const RasterVertex& b = *setup.vertex[1];
    const RasterVertex& c = *setup.vertex[2];
    Interpolants result;
    result.z_base = a.z;
    result.z_delta_b = b.z - a.z;
    result.z_delta_c = c.z - a.z;
    result.offset = polygon_offset(setup, options.offset, options.depth_bits);
    for (int k = 0; k < 3; ++k) result.inverse_w[k] = 1.0 / setup.vertex[k]->w;
    for (int channel = 0; channel < 4; ++channel) {
        result.color_base[channel] = a.color[std::size_t(channel)];
        result.color_delta_b[channel] = b.color[std::size_t(channel)] - a.color[std::size_t(channel)];
        result.color_delta_c[channel] = c.color[std::size_t(channel)] - a.color[std::size_t(channel)];
    }
    for (int k = 0; k < 3; ++k) {
        result.dp_dx[k] = double(setup.edge[k].column_step()) * result.inverse_w[k];
        result.dp_dy[k] = double(setup.edge[k].dx * subpixel_one) * result.inverse_w[k];
    }
    result.sum_dp_dx = result.dp_dx[0] + result.dp_dx[1] + result.dp_dx[2];
    result.sum_dp_dy = result.dp_dy[0] + result.dp_dy[1] + result.dp_dy[2];
    for (std::size_t set = 0; set < std::size_t(options.coordinate_sets); ++set)
        for (std::size_t axis = 0; axis < 2; ++axis) {
            result.coord_base[set][axis] = a.texcoord[set][axis];
            result.coord_delta_b[set][axis] = b.texcoord[set][axis] - a.texcoord[set][axis];
            result.coord_delta_c[set][axis] = c.texcoord[set][axis] - a.texcoord[set][axis];
        }
    return result;
}

void check_options(const RasterOptions& options) {
    if (options.coordinate_sets < 0 || options.coordinate_sets > max_coordinate_sets)
        throw InputError("rasterizer: coordinate_sets must be 0.." + std::to_string(max_coordinate_sets) + ", got " +
                         std::to_string(options.coordinate_sets));
    if (options.depth_bits < 0 || options.depth_bits > 32)
        throw InputError("rasterizer: depth_bits must be 0..32, got " + std::to_string(options.depth_bits));
    if (!std::isfinite(options.offset.factor) || !std::isfinite(options.offset.units))
        throw InputError("rasterizer: polygon offset is not finite");
}

// Fills lanes [0, count) of `span` for pixels (first_column + i, row) from the exact edge
// values at first_column. Every value depends only on the pixel and the triangle.
void shade_span(const TriangleSetup& setup, const Interpolants& in, const RasterOptions& options, std::int64_t row,
                std::int64_t first_column, int count, FragmentSpan& span) {
    std::int64_t edge_value[3];
    std::int64_t step[3];
    for (int k = 0; k < 3; ++k) {
        edge_value[k] = setup.edge[k].at(first_column, row);
        step[k] = setup.edge[k].column_step();
    }
    const double area = double(setup.doubled_area);
    for (int lane = 0; lane < count; ++lane) {
        // Barycentrics: λk = E_k / (2·area), E_k the edge function opposite vertex k.
        const double ea = double(edge_value[0]), eb = double(edge_value[1]), ec = double(edge_value[2]);
        for (int k = 0; k < 3; ++k) edge_value[k] += step[k];

        // z is affine in the window: interpolated with λ directly.
        const double z = in.z_base + (eb / area) * in.z_delta_b + (ec / area) * in.z_delta_c;
        const double z_offset = std::clamp(z + in.offset, 0.0, 1.0);
        span.z[lane] = z_offset;
        span.depth[lane] = options.depth_bits > 0 ? runtime::depth_code(z_offset, options.depth_bits) : 0;

        // Perspective-correct weights μk = (λk/wk) / Σ λj/wj (the 1/(2·area) cancels).
        const double pa = ea * in.inverse_w[0], pb = eb * in.inverse_w[1], pc = ec * in.inverse_w[2];
        const double inverse_sum = 1.0 / (pa + pb + pc);
        const double mu_b = pb * inverse_sum, mu_c = pc * inverse_sum;
        span.w[lane] = area * inverse_sum; // Σ λk = 1: the edge values sum to 2·area
        for (int channel = 0; channel < 4; ++channel) {
            const double value = in.color_base[channel] + mu_b * in.color_delta_b[channel] + mu_c * in.color_delta_c[channel];
            span.color[channel][lane] = std::clamp(value, 0.0, 1.0);
        }
        for (int set = 0; set < options.coordinate_sets; ++set) {
            span.s[set][lane] = in.coord_base[set][0] + mu_b * in.coord_delta_b[set][0] + mu_c * in.coord_delta_c[set][0];
            span.t[set][lane] = in.coord_base[set][1] + mu_b * in.coord_delta_b[set][1] + mu_c * in.coord_delta_c[set][1];
        }
        if (!options.derivatives) continue;
        // ∂μ_k = (∂p_k − μ_k·∂Σp) / Σp, so that a constant attribute has derivative 0 exactly.
        const double dmu_b_dx = (in.dp_dx[1] - mu_b * in.sum_dp_dx) * inverse_sum;
        const double dmu_c_dx = (in.dp_dx[2] - mu_c * in.sum_dp_dx) * inverse_sum;
        const double dmu_b_dy = (in.dp_dy[1] - mu_b * in.sum_dp_dy) * inverse_sum;
        const double dmu_c_dy = (in.dp_dy[2] - mu_c * in.sum_dp_dy) * inverse_sum;
        for (int set = 0; set < options.coordinate_sets; ++set) {
            span.ds_dx[set][lane] = dmu_b_dx * in.coord_delta_b[set][0] + dmu_c_dx * in.coord_delta_c[set][0];
            span.ds_dy[set][lane] = dmu_b_dy * in.coord_delta_b[set][0] + dmu_c_dy * in.coord_delta_c[set][0];
            span.dt_dx[set][lane] = dmu_b_dx * in.coord_delta_b[set][1] + dmu_c_dx * in.coord_delta_c[set][1];
            span.dt_dy[set][lane] = dmu_b_dy * in.coord_delta_b[set][1] + dmu_c_dy * in.coord_delta_c[set][1];
        }
    }
    for (int set = options.coordinate_sets; set < max_coordinate_sets; ++set) // sets not interpolated read 0
        for (int lane = 0; lane < count; ++lane) span.s[set][lane] = span.t[set][lane] = 0.0;
}

} // namespace

std::int64_t snap_to_subpixel(double coordinate) {
    return std::int64_t(std::floor(coordinate * double(subpixel_one) + 0.5));
}

std::int64_t snapped_doubled_area(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c) {
    check_vertex(a);
    check_vertex(b);
    check_vertex(c);
    const std::int64_t x[3] = {snap_to_subpixel(a.x), snap_to_subpixel(b.x), snap_to_subpixel(c.x)};
    const std::int64_t y[3] = {snap_to_subpixel(a.y), snap_to_subpixel(b.y), snap_to_subpixel(c.y)};
    return signed_doubled_area(x, y);
}

std::uint64_t rasterize_triangle(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
                                 const RasterOptions& options, const std::function<void(const FragmentSpan&)>& emit) {
    check_options(options);
    const TriangleSetup setup = set_up(a, b, c);
    if (setup.doubled_area == 0 || options.region.empty()) return 0;
    const PixelBox box = clip_box(setup, options.region);
    if (box.first_row > box.last_row || box.first_column > box.last_column) return 0;

    const Interpolants interpolants = make_interpolants(setup, options);
    FragmentSpan span; // shade_span writes every lane it hands out
    std::uint64_t fragments = 0;
    for (std::int64_t row = box.first_row; row <= box.last_row; ++row) {
        const ColumnRange columns = covered_columns(setup, row, box.first_column, box.last_column);
        for (std::int64_t start = columns.first; start <= columns.last; start += runtime::span_capacity) {
            const int count = int(std::min<std::int64_t>(runtime::span_capacity, columns.last - start + 1));
            span.row = int(row);
            span.x = int(start);
            span.count = count;
            shade_span(setup, interpolants, options, row, start, count, span);
            emit(span);
            fragments += std::uint64_t(count);
        }
    }
    return fragments;
}

RasterRegion triangle_bounds(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, const RasterRegion& region) {
    const TriangleSetup setup = set_up(a, b, c);
    if (setup.doubled_area == 0 || region.empty()) return RasterRegion{};
    const PixelBox box = clip_box(setup, region);
    std::int64_t first_row = 0, last_row = -1, first_column = box.last_column + 1, last_column = box.first_column - 1;
    for (std::int64_t row = box.first_row; row <= box.last_row; ++row) {
        const ColumnRange columns = covered_columns(setup, row, box.first_column, box.last_column);
        if (columns.first > columns.last) continue;
        if (last_row < first_row) first_row = row;
        last_row = row;
        first_column = std::min(first_column, columns.first);
        last_column = std::max(last_column, columns.last);
    }
    if (last_row < first_row) return RasterRegion{};
    return RasterRegion{int(first_column), int(first_row), int(last_column + 1), int(last_row + 1)};
}

} // namespace passplan::raster
