#pragma once
// A small valid scene and helpers that splice one change into it, for the scene file tests.

#include "scene/scene_json.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <string>

namespace passplan::scene {

inline const std::string source_dir = PASSPLAN_SOURCE_DIR;

// One texture and one rect object covering the framebuffer.
inline const std::string minimal = R"({
  "passplan_scene": 1,
  "framebuffer": {"size": "32x16"},
  "textures": {"A": {"source": "checker:4", "size": "8x8"}},
  "objects": [{"material": "A", "rect": [0, 0, 32, 16]}]
})";

inline Scene parse(const std::string& text) { return parse_scene(text, "s.json", source_dir); }

// The rendered diagnostic of a bad scene ("" when it loads).
inline std::string error_of(const std::string& text) {
    try {
        parse(text);
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

// Only the header line of the diagnostic.
inline std::string header_of(const std::string& text) {
    const std::string rendered = error_of(text);
    return rendered.substr(0, rendered.find('\n'));
}

// `minimal` with `from` replaced by `to` (which must occur once).
inline std::string with(const std::string& from, const std::string& to, std::string text = minimal) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

inline std::string with_object(const std::string& object) {
    return with(R"({"material": "A", "rect": [0, 0, 32, 16]})", object);
}

} // namespace passplan::scene
