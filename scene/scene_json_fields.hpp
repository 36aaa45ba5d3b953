#pragma once
// Reading the members of one JSON object of a scene file, each error located at the
// offending value and prefixed with its JSON pointer. Internal to scene/scene_json*.cpp
// (namespace detail).
//
// A JsonObject rejects members it does not know when it is made (typos are the commonest
// mistake in a hand-written scene, so the message suggests the closest accepted name), and
// each typed read returns the fallback when the member is absent.

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "support/json_document.hpp"
#include "support/wording.hpp"

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace passplan::scene::detail {

using Json = nlohmann::json;



// Throws an InputError at `pointer` whose message is "<pointer>: <message>".
[[noreturn]] void fail_at(const JsonDocument& document, const std::string& pointer, const std::string& message);

class JsonObject {
public:
    // `what` names the object in messages ("the framebuffer", "a texture").
    JsonObject(const JsonDocument& document, const Json& value, std::string pointer, std::string what,
               std::initializer_list<std::string_view> accepted);

    const JsonDocument& document() const { return document_; }
    const std::string& pointer() const { return pointer_; }
    std::string child(const std::string& key) const { return json_pointer_child(pointer_, key); }
    const Json* find(const std::string& key) const;
    bool has(const std::string& key) const { return find(key) != nullptr; }
    const Json& required(const std::string& key) const;

    [[noreturn]] void fail(const std::string& message) const { fail_at(document_, pointer_, message); }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const {
        fail_at(document_, child(key), message);
    }

    // A member that is itself an object.
    JsonObject object(const std::string& key, std::string what, std::initializer_list<std::string_view> accepted) const;

    std::string string(const std::string& key, const std::string& fallback) const;
    bool boolean(const std::string& key, bool fallback) const;
    std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lowest, std::int64_t highest) const;
    double number(const std::string& key, double fallback, double lowest, double highest) const;
    // An array member (possibly empty unless `allow_empty` is false).
    const Json& array(const std::string& key, bool allow_empty) const;

    template <class Enum> Enum enumerator(const std::string& key, Enum fallback) const {
        const Json* value = find(key);
        if (!value) return fallback;
        if (!value->is_string())
            fail(key, "'" + key + "' must be the name of a " + enum_noun<Enum> + ", not " + json_type_phrase(*value));
        const std::string& name = value->get_ref<const std::string&>();
        if (auto found = enum_from_name<Enum>(name)) return *found;
        fail(key, std::string("unknown ") + enum_noun<Enum> + " '" + name + "'; expected " + enum_names_list<Enum>());
    }

private:
    const JsonDocument& document_;
    const Json& value_;
    std::string pointer_;
    std::string what_;
};

// A JSON value at `pointer` that must be an object (`what` names it in the message).
const Json& expect_object(const JsonDocument& document, const Json& value, const std::string& pointer,
                          const std::string& what);

// A number in [lowest, highest]; `what` names it ("'depth'", "each coordinate").
double number_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                 const std::string& what, double lowest, double highest);
std::int64_t integer_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                        const std::string& what, std::int64_t lowest, std::int64_t highest);

// A colour: "#rrggbb", "#rrggbbaa" (k/255) or [r, g, b] / [r, g, b, a] with numbers in
// [0,1]; alpha defaults to 1.
std::array<double, 4> colour_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                                const std::string& what);
// The same as 8-bit codes: round(255·v), half up (0.5 → 128), as `const:` bindings convert.
plan::Rgba8 colour8_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                       const std::string& what);

// "WxH" with 1 ≤ W, H ≤ runtime::max_image_dimension.
std::array<int, 2> size_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                           const std::string& what);

} // namespace passplan::scene::detail
