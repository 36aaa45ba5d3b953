#pragma once
// Scene files: JSON (docs/scene-format.md) in, a checked Scene out.
//
// Every mistake is an InputError located in the file (line, column, caret) whose message
// starts with the JSON pointer of the offending value: "/objects/2/blend/source: unknown
// blend factor 'SRC_APLHA'; ...". Materials are parsed as they are read, so a bad material
// is an error at load time, named "<file>:/objects/2/material" with line and column inside
// the material text; so is a material texture that is no scene texture. A scene that loads
// has every field resolved (see scene/scene.hpp) and can be drawn as it is.

#include "scene/scene.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace passplan::scene {

// Parses scene JSON `text`; `where` names it in diagnostics; relative paths (image files, a
// target file) resolve against `base_directory`.
Scene parse_scene(std::string_view text, std::string_view where, const std::filesystem::path& base_directory);

// Reads and parses a scene file; relative paths resolve against the file's directory. A file
// that cannot be read is an InputError naming it.
Scene load_scene_file(const std::string& path);

} // namespace passplan::scene
