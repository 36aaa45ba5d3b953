#pragma once
// Reading the members of one JSON object of an input file (a target, a plan, a scene, a bench
// suite) by name and type, each error located at the offending value.
//
// A JsonObjectReader rejects members it does not know when it is made, located at the
// member's name (where the typo is), in one wording for every file kind:
//   unknown field 'sclae' in the rgb combiner; did you mean 'scale'? (accepted: function,
//   arguments or scale)
// Each typed read comes in two forms: with a fallback (the member is optional) and without
// (the member is required). A JsonValueReader reads values that are no members (array
// entries) the same way.

#include "support/json_document.hpp"
#include "support/wording.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace passplan {

// What the file kinds word differently, kept as each one's documentation quotes it.
struct JsonWording {
    bool pointer_in_message = false;    // messages start with the value's JSON pointer (scenes)
    bool names_in_parentheses = false;  // "unknown X 'y' (accepted: a or b)", not "; expected a or b"
    bool names_are_strings = false;     // a name of the wrong type "must be a string", not "the name of a X"
    const char* missing_field = "missing field"; // "missing field 'k' in <what>"
};

// A name table: each value with the name a file spells it by.
template <class T> using JsonNames = std::span<const std::pair<T, std::string_view>>;

// The unknown-field message for `key` in `what`, with the closest accepted name (if any is
// within two edits) and the accepted names.
std::string unknown_field_message(const std::string& key, const std::string& what,
                                  const std::vector<std::string>& accepted);

// Reads values of one document, each error located at the value (and prefixed with its
// pointer where the wording says so); `what` names the value in messages ("'depth'",
// "each entry of 'scales'").
class JsonValueReader {
public:
    JsonValueReader(const JsonDocument& document, JsonWording wording) : document_(document), wording_(wording) {}

    const JsonDocument& document() const { return document_; }
    const JsonWording& wording() const { return wording_; }

    [[noreturn]] void fail_at(const std::string& pointer, const std::string& message) const;

    const nlohmann::json& object_at(const nlohmann::json& value, const std::string& pointer,
                                    const std::string& what) const;
    // `expectation` is the message without its ", not <type>" ("'name' must be a string").
    const std::string& string_at(const nlohmann::json& value, const std::string& pointer,
                                 const std::string& expectation) const;
    std::int64_t integer_at(const nlohmann::json& value, const std::string& pointer, const std::string& what,
                            std::int64_t lowest, std::int64_t highest) const;
    double number_at(const nlohmann::json& value, const std::string& pointer, const std::string& what,
                     double lowest, double highest) const;

    // A value spelt by one of `names`, each a `noun` ("blend factor"); `listed` replaces the
    // names listed when the name is unknown.
    template <class T>
    T name_at(const nlohmann::json& value, const std::string& pointer, const std::string& what, JsonNames<T> names,
              std::string_view noun, const std::string& listed = "") const {
        const std::string& text = string_at(value, pointer, name_expectation(what, noun));
        for (const auto& [entry, entry_name] : names)
            if (entry_name == text) return entry;
        std::vector<std::string> all;
        for (const auto& entry : names) all.emplace_back(entry.second);
        fail_at(pointer, unknown_name_message(noun, text, listed.empty() ? or_list(all) : listed));
    }

    // "unknown <noun> '<name>'" and the names accepted, in this file kind's wording.
    std::string unknown_name_message(std::string_view noun, const std::string& name, const std::string& listed) const;

private:
    const JsonDocument& document_;
    JsonWording wording_;

    std::string name_expectation(const std::string& what, std::string_view noun) const;
};

// One object: its members by name, `what` naming it in messages ("the blend state", "a pass").
class JsonObjectReader : public JsonValueReader {
public:
    // `value`, the value at `pointer` of `document`, must be an object.
    JsonObjectReader(const JsonDocument& document, const JsonWording& wording, const nlohmann::json& value,
                     std::string pointer, std::string what, const std::vector<std::string>& accepted);

    const nlohmann::json& value() const { return value_; }
    const std::string& pointer() const { return pointer_; }
    const std::string& what() const { return what_; }
    std::string child(const std::string& key) const { return json_pointer_child(pointer_, key); }

    const nlohmann::json* find(const std::string& key) const;
    bool has(const std::string& key) const { return find(key) != nullptr; }
    // A member that is present and not null.
    const nlohmann::json* find_non_null(const std::string& key) const;
    // A member that must be present ("missing field 'k' in <what>" at the object otherwise).
    const nlohmann::json& required(const std::string& key) const;

    [[noreturn]] void fail(const std::string& message) const { fail_at(pointer_, message); }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const { fail_at(child(key), message); }

    std::string string(const std::string& key) const;
    std::string string(const std::string& key, const std::string& fallback) const;
    bool boolean(const std::string& key) const;
    bool boolean(const std::string& key, bool fallback) const;
    std::int64_t integer(const std::string& key, std::int64_t lowest, std::int64_t highest) const;
    std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lowest,
                         std::int64_t highest) const;
    double number(const std::string& key, double fallback, double lowest, double highest) const;
    // An array member (possibly empty unless `allow_empty` is false).
    const nlohmann::json& array(const std::string& key, bool allow_empty) const;
    // A member that is itself an object.
    JsonObjectReader object(const std::string& key, std::string what, const std::vector<std::string>& accepted) const;

    template <class T>
    T name(const std::string& key, JsonNames<T> names, std::string_view noun, const std::string& listed = "") const {
        return name_at(required(key), child(key), "'" + key + "'", names, noun, listed);
    }
    template <class T>
    T name(const std::string& key, T fallback, JsonNames<T> names, std::string_view noun,
           const std::string& listed = "") const {
        const nlohmann::json* value = find(key);
        return value ? name_at(*value, child(key), "'" + key + "'", names, noun, listed) : fallback;
    }

private:
    const nlohmann::json& value_;
    std::string pointer_;
    std::string what_;
};

} // namespace passplan
