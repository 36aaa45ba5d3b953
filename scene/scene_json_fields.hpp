#pragma once
// What a scene file reads that other JSON files do not: colours, sizes "WxH", GL enums by
// name, in the scene files' wording (every message starts with the JSON pointer). Internal to
// scene/scene_json*.cpp (namespace detail).

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "support/json_object_reader.hpp"

#include <array>
#include <string>
#include <vector>

namespace passplan::scene::detail {

using Json = nlohmann::json;

inline constexpr JsonWording scene_wording{true, false, false, "missing field"};

// An object of a scene file; `what` names it in messages ("the framebuffer", "a texture").
inline JsonObjectReader scene_object(const JsonDocument& document, const Json& value, std::string pointer,
                                     std::string what, const std::vector<std::string>& accepted) {
    return JsonObjectReader(document, scene_wording, value, std::move(pointer), std::move(what), accepted);
}

// A GL enum member by its GL name.
template <class Enum> Enum enumerator(const JsonObjectReader& object, const std::string& key, Enum fallback) {
    return object.name(key, fallback, JsonNames<Enum>(EnumNames<Enum>::table), enum_noun<Enum>);
}

// A colour: "#rrggbb", "#rrggbbaa" (k/255) or [r, g, b] / [r, g, b, a] with numbers in
// [0,1]; alpha defaults to 1.
std::array<double, 4> colour_at(const JsonValueReader& values, const Json& value, const std::string& pointer,
                                const std::string& what);
// The same as 8-bit codes: round(255·v), half up (0.5 → 128), as `const:` bindings convert.
plan::Rgba8 colour8_at(const JsonValueReader& values, const Json& value, const std::string& pointer,
                       const std::string& what);

// "WxH" with 1 ≤ W, H ≤ runtime::max_image_dimension.
std::array<int, 2> size_at(const JsonValueReader& values, const Json& value, const std::string& pointer,
                           const std::string& what);

} // namespace passplan::scene::detail
