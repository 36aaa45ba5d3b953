#pragma once
// The textures of a scene as the runtime samples them: procedural sources generated at their
// size, image files read (runtime/image_io.hpp), each with the base format the scene gives,
// and the mipmap levels it gives or generates (raster/mipmap.hpp).
//
// Kept apart from loading the scene file so that checking a scene reads no image data.

#include "runtime/image.hpp"
#include "scene/scene.hpp"

#include <map>
#include <string>
#include <vector>

namespace passplan::scene {

// Every texture of `scene`, by name: level 0. An image file that cannot be read, or whose
// size is not the texture's 'size', is an InputError naming the scene file and the texture's
// JSON pointer.
std::map<std::string, runtime::Texture> load_scene_textures(const Scene& scene);

// One of them.
runtime::Texture load_scene_texture(const Scene& scene, const SceneTexture& texture);

// Every level of one texture, level 0 first: its explicit levels (each of the size the chain
// gives it, and as many as reach 1×1), its generated ones, or level 0 alone. A level of the
// wrong size or a chain of the wrong length is an InputError located at the level, or at
// 'levels'.
std::vector<runtime::Texture> load_scene_texture_levels(const Scene& scene, const SceneTexture& texture);

// The same for every texture of `scene`, by name.
std::map<std::string, std::vector<runtime::Texture>> load_scene_texture_chains(const Scene& scene);

} // namespace passplan::scene
