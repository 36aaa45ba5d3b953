#pragma once
// Face culling (GL ES 1.1 §3.5.1, glCullFace / glFrontFace / GL_CULL_FACE): whether a polygon
// is front- or back-facing, and whether the culling state discards it.
//
// The spec decides by the sign of the polygon's area in GL's window coordinates,
// a = ½ Σ (x_i y_{i+1} − x_{i+1} y_i): front-facing when a > 0 with FrontFace CCW, a < 0 with
// CW, back-facing otherwise (so a zero-area polygon is back-facing; it covers nothing either
// way). GL's window y counts up and passplan's image y down, so a = −A/2 for the doubled area A
// the rasterizer computes from the snapped vertices (raster/raster.hpp, snapped_doubled_area):
// counter-clockwise as the image is seen is A < 0. Deciding on the snapped A makes culling agree
// exactly with coverage. The rules are written out in docs/rasterizer.md.

#include <cstdint>
#include <span>
#include <string_view>
#include <utility>

namespace passplan::raster {

// GL_CULL_FACE off (None), or glCullFace's mode with it on.
enum class CullMode : unsigned char { None, Back, Front, FrontAndBack };
// glFrontFace: which winding, as the image is seen, is front-facing.
enum class FrontFace : unsigned char { Ccw, Cw };

struct CullState {
    CullMode mode = CullMode::None;
    FrontFace front_face = FrontFace::Ccw;
    friend bool operator==(const CullState&, const CullState&) = default;
};

// Whether a polygon whose snapped doubled area in image coordinates (y down) is `image_area`
// is front-facing.
bool front_facing(std::int64_t image_area, FrontFace front_face);

// Whether `state` discards that polygon.
bool culled(std::int64_t image_area, const CullState& state);

// The names scene files use: "none", "back", "front", "front_and_back"; "ccw", "cw".
std::string_view name_of(CullMode mode);
std::string_view name_of(FrontFace front_face);
std::span<const std::pair<CullMode, std::string_view>> cull_mode_names();
std::span<const std::pair<FrontFace, std::string_view>> front_face_names();

} // namespace passplan::raster
