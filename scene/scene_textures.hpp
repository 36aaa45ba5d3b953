#pragma once
// The textures of a scene as the runtime samples them: procedural sources generated at their
// size, image files read (runtime/image_io.hpp), each with the base format the scene gives.
//
// Kept apart from loading the scene file so that checking a scene reads no image data.

#include "runtime/image.hpp"
#include "scene/scene.hpp"

#include <map>
#include <string>

namespace passplan::scene {

// Every texture of `scene`, by name. An image file that cannot be read, or whose size is not
// the texture's 'size', is an InputError naming the scene file and the texture's JSON pointer.
std::map<std::string, runtime::Texture> load_scene_textures(const Scene& scene);

// One of them.
runtime::Texture load_scene_texture(const Scene& scene, const SceneTexture& texture);

} // namespace passplan::scene
