#pragma once
// Reading one object of a scene file (its material, geometry and fragment state). Internal
// to scene/scene_json.cpp, which reads the rest of the file first: an object's checks need
// the scene's textures and framebuffer.

#include "scene/scene.hpp"
#include "support/json_document.hpp"

#include <cstddef>

namespace passplan::scene::detail {

// Reads /objects/<index> of `document`; `scene` holds everything but the objects.
SceneObject read_scene_object(const JsonDocument& document, const Scene& scene, std::size_t index);

} // namespace passplan::scene::detail
