#include "support/json_object_reader.hpp"

#include <algorithm>
#include <cmath>

namespace passplan {

namespace {

using Json = nlohmann::json;

// Further than two edits is not a typo.
constexpr std::size_t max_typo_distance = 2;

std::string number_text(double value) {
    Json number = value;
    if (value == std::floor(value) && std::abs(value) < 1e15) number = static_cast<long long>(value);
    return number.dump();
}

} // namespace

std::string unknown_field_message(const std::string& key, const std::string& what,
                                  const std::vector<std::string>& accepted) {
    std::string message = "unknown field '" + key + "' in " + what;
    const std::string* closest = nullptr;
    std::size_t best = max_typo_distance + 1;
    for (const std::string& candidate : accepted) {
        const std::size_t distance = edit_distance(key, candidate);
        if (distance < best) best = distance, closest = &candidate;
    }
    if (closest) message += "; did you mean '" + *closest + "'?";
    return message + " (accepted: " + or_list(accepted) + ")";
}

JsonObjectReader::JsonObjectReader(const JsonDocument& document, const JsonWording& wording, const Json& value,
                                   std::string pointer, std::string what, const std::vector<std::string>& accepted)
    : JsonValueReader(document, wording), value_(object_at(value, pointer, what)), pointer_(std::move(pointer)),
      what_(std::move(what)) {
    for (auto it = value_.begin(); it != value_.end(); ++it) {
        if (std::find(accepted.begin(), accepted.end(), it.key()) != accepted.end()) continue;
        const std::string member = child(it.key());
        std::string message = unknown_field_message(it.key(), what_, accepted);
        if (wording.pointer_in_message) message = member + ": " + message;
        throw InputError(
            make_diagnostic(document.where(), document.text(), document.member_name_location(member), message));
    }
}

const Json* JsonObjectReader::find(const std::string& key) const {
    auto found = value_.find(key);
    return found == value_.end() ? nullptr : &*found;
}

const Json* JsonObjectReader::find_non_null(const std::string& key) const {
    const Json* value = find(key);
    return value && !value->is_null() ? value : nullptr;
}

const Json& JsonObjectReader::required(const std::string& key) const {
    if (const Json* value = find(key)) return *value;
    fail(std::string(wording().missing_field) + " '" + key + "' in " + what_);
}

std::string JsonObjectReader::string(const std::string& key) const {
    return string_at(required(key), child(key), "'" + key + "' must be a string");
}

std::string JsonObjectReader::string(const std::string& key, const std::string& fallback) const {
    const Json* value = find(key);
    return value ? string_at(*value, child(key), "'" + key + "' must be a string") : fallback;
}

bool JsonObjectReader::boolean(const std::string& key) const {
    const Json& value = required(key);
    if (!value.is_boolean()) fail(key, "'" + key + "' must be true or false, not " + json_type_phrase(value));
    return value.get<bool>();
}

bool JsonObjectReader::boolean(const std::string& key, bool fallback) const {
    return has(key) ? boolean(key) : fallback;
}

std::int64_t JsonObjectReader::integer(const std::string& key, std::int64_t lowest, std::int64_t highest) const {
    return integer_at(required(key), child(key), "'" + key + "'", lowest, highest);
}

std::int64_t JsonObjectReader::integer(const std::string& key, std::int64_t fallback, std::int64_t lowest,
                                       std::int64_t highest) const {
    return has(key) ? integer(key, lowest, highest) : fallback;
}

double JsonObjectReader::number(const std::string& key, double fallback, double lowest, double highest) const {
    const Json* value = find(key);
    return value ? number_at(*value, child(key), "'" + key + "'", lowest, highest) : fallback;
}

const Json& JsonObjectReader::array(const std::string& key, bool allow_empty) const {
    const Json& value = required(key);
    if (!value.is_array()) fail(key, "'" + key + "' must be an array, not " + json_type_phrase(value));
    if (!allow_empty && value.empty()) fail(key, "'" + key + "' must not be empty");
    return value;
}

JsonObjectReader JsonObjectReader::object(const std::string& key, std::string what,
                                          const std::vector<std::string>& accepted) const {
    return JsonObjectReader(document(), wording(), required(key), child(key), std::move(what), accepted);
}

void JsonValueReader::fail_at(const std::string& pointer, const std::string& message) const {
    document_.fail(pointer, wording_.pointer_in_message && !pointer.empty() ? pointer + ": " + message : message);
}

const Json& JsonValueReader::object_at(const Json& value, const std::string& pointer, const std::string& what) const {
    if (!value.is_object()) fail_at(pointer, what + " must be a JSON object, not " + json_type_phrase(value));
    return value;
}

const std::string& JsonValueReader::string_at(const Json& value, const std::string& pointer,
                                               const std::string& expectation) const {
    if (!value.is_string()) fail_at(pointer, expectation + ", not " + json_type_phrase(value));
    return value.get_ref<const std::string&>();
}

std::int64_t JsonValueReader::integer_at(const Json& value, const std::string& pointer, const std::string& what,
                                          std::int64_t lowest, std::int64_t highest) const {
    if (!value.is_number_integer()) fail_at(pointer, what + " must be an integer, not " + json_type_phrase(value));
    const std::string range = what + " must be between " + std::to_string(lowest) + " and " + std::to_string(highest);
    if (value.is_number_unsigned() && value.get<std::uint64_t>() > std::uint64_t(highest))
        fail_at(pointer, range + ", not " + value.dump());
    const std::int64_t number = value.get<std::int64_t>();
    if (number < lowest || number > highest) fail_at(pointer, range + ", not " + std::to_string(number));
    return number;
}

double JsonValueReader::number_at(const Json& value, const std::string& pointer, const std::string& what,
                                   double lowest, double highest) const {
    if (!value.is_number()) fail_at(pointer, what + " must be a number, not " + json_type_phrase(value));
    const double number = value.get<double>();
    if (!(number >= lowest && number <= highest))
        fail_at(pointer, what + " must be between " + number_text(lowest) + " and " + number_text(highest) + ", not " +
                             number_text(number));
    return number;
}

std::string JsonValueReader::unknown_name_message(std::string_view noun, const std::string& name,
                                                   const std::string& listed) const {
    const std::string unknown = "unknown " + std::string(noun) + " '" + name + "'";
    return wording_.names_in_parentheses ? unknown + " (accepted: " + listed + ")" : unknown + "; expected " + listed;
}

std::string JsonValueReader::name_expectation(const std::string& what, std::string_view noun) const {
    return wording_.names_are_strings ? what + " must be a string"
                                      : what + " must be the name of a " + std::string(noun);
}

} // namespace passplan
