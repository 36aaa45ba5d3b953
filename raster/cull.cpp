#include "raster/cull.hpp"

namespace passplan::raster {

namespace {

constexpr std::pair<CullMode, std::string_view> cull_modes[] = {
    {CullMode::None, "none"}, {CullMode::Back, "back"}, {CullMode::Front, "front"},
    {CullMode::FrontAndBack, "front_and_back"}};
constexpr std::pair<FrontFace, std::string_view> front_faces[] = {{FrontFace::Ccw, "ccw"}, {FrontFace::Cw, "cw"}};

} // namespace

bool front_facing(std::int64_t image_area, FrontFace front_face) {
    // GL's area is −image_area / 2 (its y points up): CCW needs it positive, CW negative.
    return front_face == FrontFace::Ccw ? image_area < 0 : image_area > 0;
}

bool culled(std::int64_t image_area, const CullState& state) {
    switch (state.mode) {
    case CullMode::None: return false;
    case CullMode::Back: return !front_facing(image_area, state.front_face);
    case CullMode::Front: return front_facing(image_area, state.front_face);
    case CullMode::FrontAndBack: return true;
    }
    return false;
}

std::string_view name_of(CullMode mode) {
    for (const auto& [entry, name] : cull_modes)
        if (entry == mode) return name;
    return "none";
}

std::string_view name_of(FrontFace front_face) { return front_face == FrontFace::Cw ? "cw" : "ccw"; }

std::span<const std::pair<CullMode, std::string_view>> cull_mode_names() { return cull_modes; }
std::span<const std::pair<FrontFace, std::string_view>> front_face_names() { return front_faces; }

} // namespace passplan::raster
