// Writing plans as canonical JSON. Reading them back is plan_json_reader.cpp.

#include "compiler/plan_json.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <map>
#include <optional>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

namespace passplan::plan {
namespace {

using Json = nlohmann::ordered_json; // keeps the field order we write

template <class T> Json value_json(const T& value);

// `json` holds what comes before the fields (a step's kind).
template <class S> Json object_json(const S& object, Json json = Json::object()) {
    auto write = [&](const auto& field) {
        if (!field.written || field.written(object)) json[std::string(field.name)] = value_json(object.*field.member);
    };
    std::apply([&](const auto&... field) { (write(field), ...); }, Fields<S>::table);
    return json;
}

template <class S> Json step_json(const S& step) {
    return object_json(step, Json::object({{"kind", std::string(Fields<S>::kind)}}));
}

// Names for enums (pixel formats by their table), numbers, strings, and lists, optionals
// (null when empty), steps and objects by their fields.
template <class T> Json value_json(const T& value) {
    if constexpr (std::is_same_v<T, PixelFormat>) return std::string(info(value).name);
    else if constexpr (std::is_enum_v<T>) return std::string(name_of(value));
    else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) return value;
    else if constexpr (IsOptional<T>::value) return value ? value_json(*value) : Json(nullptr);
    else if constexpr (std::is_same_v<T, Step>)
        return std::visit([](const auto& step) { return step_json(step); }, value);
    else if constexpr (std::is_same_v<T, std::map<std::string, TextureFormat>>) {
        Json json = Json::object();
        for (const auto& [name, format] : value) json[name] = value_json(format);
        return json;
    } else if constexpr (IsSequence<T>::value) {
        Json json = Json::array();
        for (const auto& entry : value) json.push_back(value_json(entry));
        return json;
    } else {
        return object_json(value);
    }
}

// --- pretty printing ----------------------------------------------------------------------
// nlohmann's own indentation puts every array element on a line of its own, which turns each
// colour into six lines. Here a container whose members are all scalars stays on one line
// when it fits; everything else is one member per line.

constexpr std::size_t line_width = 100;

std::string scalar_text(const Json& value) {
    // Invalid UTF-8 in a name is replaced rather than aborting the whole plan.
    return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool has_only_scalars(const Json& value) {
    for (const auto& member : value) {
        if (member.is_structured()) return false;
    }
    return true;
}

std::string one_line(const Json& value) {
    if (!value.is_structured()) return scalar_text(value);
    std::string text = value.is_object() ? "{" : "[";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) text += ", ";
        first = false;
        if (value.is_object()) text += scalar_text(Json(it.key())) + ": ";
        text += one_line(*it);
    }
    return text + (value.is_object() ? "}" : "]");
}

void write_value(std::string& out, const Json& value, std::size_t indent, std::size_t used) {
    if (!value.is_structured() || value.empty() ||
        (has_only_scalars(value) && used + one_line(value).size() + 1 <= line_width)) {
        out += one_line(value);
        return;
    }
    const std::string inner(indent + 2, ' ');
    out += value.is_object() ? "{\n" : "[\n";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) out += ",\n";
        first = false;
        out += inner;
        std::size_t line_start = out.size() - inner.size();
        if (value.is_object()) out += scalar_text(Json(it.key())) + ": ";
        write_value(out, *it, indent + 2, out.size() - line_start);
    }
    out += "\n" + std::string(indent, ' ') + (value.is_object() ? "}" : "]");
}

} // namespace

std::string plan_to_json(const Plan& plan) {
    std::string out;
    write_value(out, object_json(plan), 0, 0);
    return out + "\n";
}

} // namespace passplan::plan
