#include "raster/clip.hpp"

#include "support/diagnostic.hpp"

#include <cmath>
#include <cstdint>

namespace passplan::raster {
namespace {

// The clip planes as signed distances d(v) ≥ 0 inside: w − min_clip_w first (so the side
// planes cut only edges whose ends have w > 0), then w ± x, w ± y, w ± z.
constexpr int plane_count = 7;

double plane_distance(const ClipVertex& v, int plane) {
    switch (plane) {
    case 0: return v.w - min_clip_w;
    case 1: return v.w + v.x;
    case 2: return v.w - v.x;
    case 3: return v.w + v.y;
    case 4: return v.w - v.y;
    case 5: return v.w + v.z;
    default: return v.w - v.z;
    }
}

// A cut point lies on its plane; setting that coordinate exactly removes the rounding of the
// interpolation (x = w gives window x = W exactly).
void place_on_plane(ClipVertex& v, int plane) {
    switch (plane) {
    case 0: v.w = min_clip_w; break;
    case 1: v.x = -v.w; break;
    case 2: v.x = v.w; break;
    case 3: v.y = -v.w; break;
    case 4: v.y = v.w; break;
    case 5: v.z = -v.w; break;
    default: v.z = v.w; break;
    }
}

double lerp(double from, double to, double t) { return from + t * (to - from); }

// The point where the edge from `inside` to `outside` meets the plane, every attribute
// interpolated linearly in clip space.
ClipVertex cut(const ClipVertex& inside, const ClipVertex& outside, int plane) {
    const double d_in = plane_distance(inside, plane);
    const double d_out = plane_distance(outside, plane);
    const double t = d_in / (d_in - d_out);
    ClipVertex v;
    v.x = lerp(inside.x, outside.x, t);
    v.y = lerp(inside.y, outside.y, t);
    v.z = lerp(inside.z, outside.z, t);
    v.w = lerp(inside.w, outside.w, t);
    for (std::size_t channel = 0; channel < 4; ++channel)
        v.color[channel] = lerp(inside.color[channel], outside.color[channel], t);
    for (std::size_t set = 0; set < std::size_t(max_coordinate_sets); ++set)
        for (std::size_t axis = 0; axis < 2; ++axis)
            v.texcoord[set][axis] = lerp(inside.texcoord[set][axis], outside.texcoord[set][axis], t);
    place_on_plane(v, plane);
    return v;
}

// A convex polygon; clipping a triangle by 7 planes adds at most one vertex per plane.
struct Polygon {
    std::array<ClipVertex, 3 + plane_count> vertex;
    int count = 0;
};

// One Sutherland–Hodgman step: keeps the part of `in` where plane_distance ≥ 0.
void clip_polygon(const Polygon& in, int plane, Polygon& out) {
    out.count = 0;
    for (int i = 0; i < in.count; ++i) {
        const ClipVertex& current = in.vertex[std::size_t(i)];
        const ClipVertex& next = in.vertex[std::size_t((i + 1) % in.count)];
        const double d_current = plane_distance(current, plane);
        const double d_next = plane_distance(next, plane);
        if (d_current >= 0) out.vertex[std::size_t(out.count++)] = current;
        // A strict crossing only: a vertex exactly on the plane is kept as it is.
        if (d_current > 0 && d_next < 0) out.vertex[std::size_t(out.count++)] = cut(current, next, plane);
        else if (d_current < 0 && d_next > 0) out.vertex[std::size_t(out.count++)] = cut(next, current, plane);
    }
}

unsigned outside_planes(const ClipVertex& v) {
    unsigned mask = 0;
    for (int plane = 0; plane < plane_count; ++plane)
        if (plane_distance(v, plane) < 0) mask |= 1u << plane;
    return mask;
}

void check_vertex(const ClipVertex& v) {
    bool finite = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
    for (double channel : v.color) finite = finite && std::isfinite(channel);
    for (const auto& set : v.texcoord) finite = finite && std::isfinite(set[0]) && std::isfinite(set[1]);
    if (!finite) throw InputError("clipper: a vertex value is not finite");
}

} // namespace

RasterVertex to_window(const ClipVertex& vertex, int width, int height) {
    RasterVertex window;
    window.x = (vertex.x / vertex.w + 1.0) * (double(width) * 0.5);
    window.y = (1.0 - vertex.y / vertex.w) * (double(height) * 0.5);
    window.z = (vertex.z / vertex.w + 1.0) * 0.5;
    window.w = vertex.w;
    window.color = vertex.color;
    window.texcoord = vertex.texcoord;
    return window;
}

void clip_to_window(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, int width, int height,
                    std::vector<std::array<RasterVertex, 3>>& out) {
    check_vertex(a);
    check_vertex(b);
    check_vertex(c);
    const unsigned outside_a = outside_planes(a), outside_b = outside_planes(b), outside_c = outside_planes(c);
    if ((outside_a & outside_b & outside_c) != 0) return; // all three beyond one plane
    if ((outside_a | outside_b | outside_c) == 0) {       // all inside: nothing to cut
        out.push_back({to_window(a, width, height), to_window(b, width, height), to_window(c, width, height)});
        return;
    }
    Polygon polygons[2];
    polygons[0].vertex[0] = a;
    polygons[0].vertex[1] = b;
    polygons[0].vertex[2] = c;
    polygons[0].count = 3;
    int current = 0;
    for (int plane = 0; plane < plane_count; ++plane) {
        if (((outside_a | outside_b | outside_c) & (1u << plane)) == 0) continue; // no vertex beyond it
        clip_polygon(polygons[current], plane, polygons[1 - current]);
        current = 1 - current;
        if (polygons[current].count < 3) return;
    }
    const Polygon& polygon = polygons[current];
    const RasterVertex first = to_window(polygon.vertex[0], width, height);
    RasterVertex previous = to_window(polygon.vertex[1], width, height);
    for (int i = 2; i < polygon.count; ++i) {
        RasterVertex next = to_window(polygon.vertex[std::size_t(i)], width, height);
        out.push_back({first, previous, next});
        previous = next;
    }
}

} // namespace passplan::raster
