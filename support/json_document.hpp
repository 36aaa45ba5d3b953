#pragma once
// JSON input files (targets, plans, scenes) whose errors point at the offending value:
// `gles11.json:12:17: error: unknown blend factor 'ONE_MINUS_FOO'`, caret included.
//
// nlohmann_json does not keep source positions, so the document is read by a small parser of
// its own that builds the nlohmann value and records where each value starts, keyed by its
// JSON pointer ("/blend/factors/3").

#include "support/diagnostic.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <unordered_map>

namespace passplan {

class JsonDocument {
public:
    // Parses `text`; a syntax error is an InputError located at the offending byte.
    JsonDocument(std::string text, std::string where);

    const nlohmann::json& root() const { return root_; }
    const std::string& where() const { return where_; }
    const std::string& text() const { return text_; }

    // The location of the value at `pointer` (or of its nearest parent that was recorded).
    SourceLocation location_of(const std::string& pointer) const;

    // The location of the quoted name of the member whose value is at `pointer` (where a
    // typo in the name is), or of the value when it is no object member.
    SourceLocation member_name_location(const std::string& pointer) const;

    // Throws an InputError located at the value at `pointer`.
    [[noreturn]] void fail(const std::string& pointer, const std::string& message) const;

private:
    std::string text_;
    std::string where_;
    nlohmann::json root_;
    std::unordered_map<std::string, std::size_t> offsets_;

    friend class JsonReader;
};

// Reads a file into a JsonDocument (InputError if it cannot be read or parsed).
JsonDocument read_json_file(const std::string& path);

// "a string", "an integer", "a fractional number", "an object", … for messages about a value
// of the wrong type; a number with a fraction or exponent is "a fractional number", so that
// "must be an integer, not a fractional number" says what is wrong.
std::string json_type_phrase(const nlohmann::json& value);

// Appends a key or index to a JSON pointer, escaping as RFC 6901 says.
std::string json_pointer_child(const std::string& pointer, const std::string& key);
std::string json_pointer_child(const std::string& pointer, std::size_t index);

} // namespace passplan
