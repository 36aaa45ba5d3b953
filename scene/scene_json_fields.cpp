#include "scene/scene_json_fields.hpp"

#include "runtime/binding_spec.hpp"
#include "support/wording.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

namespace passplan::scene::detail {

namespace {

std::string with_pointer(const std::string& pointer, const std::string& message) {
    return pointer.empty() ? message : pointer + ": " + message;
}

// An unknown member is reported at its name, where the typo is.
[[noreturn]] void fail_at_member_name(const JsonDocument& document, const std::string& pointer,
                                      const std::string& message) {
    throw InputError(make_diagnostic(document.where(), document.text(), document.member_name_location(pointer),
                                     with_pointer(pointer, message)));
}

std::string number_text(double value) {
    Json number = value;
    if (value == std::floor(value) && std::abs(value) < 1e15) number = static_cast<long long>(value);
    return number.dump();
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

} // namespace

void fail_at(const JsonDocument& document, const std::string& pointer, const std::string& message) {
    document.fail(pointer, with_pointer(pointer, message));
}

const Json& expect_object(const JsonDocument& document, const Json& value, const std::string& pointer,
                          const std::string& what) {
    if (!value.is_object()) fail_at(document, pointer, what + " must be a JSON object, not " + json_type_phrase(value));
    return value;
}

JsonObject::JsonObject(const JsonDocument& document, const Json& value, std::string pointer, std::string what,
                       std::initializer_list<std::string_view> accepted)
    : document_(document), value_(expect_object(document, value, pointer, what)), pointer_(std::move(pointer)),
      what_(std::move(what)) {
    for (auto it = value_.begin(); it != value_.end(); ++it) {
        const std::string& key = it.key();
        if (std::find(accepted.begin(), accepted.end(), key) != accepted.end()) continue;
        std::string message = "unknown field '" + key + "' in " + what_;
        std::string_view closest;
        std::size_t best = 3; // further than two edits is not a typo
        for (std::string_view candidate : accepted) {
            const std::size_t distance = edit_distance(key, candidate);
            if (distance < best) best = distance, closest = candidate;
        }
        if (!closest.empty()) {
            message += "; did you mean '" + std::string(closest) + "'?";
        } else {
            std::vector<std::string> names(accepted.begin(), accepted.end());
            message += "; expected " + or_list(names);
        }
        fail_at_member_name(document_, child(key), message);
    }
}

const Json* JsonObject::find(const std::string& key) const {
    auto found = value_.find(key);
    return found == value_.end() ? nullptr : &*found;
}

const Json& JsonObject::required(const std::string& key) const {
    if (const Json* value = find(key)) return *value;
    fail("missing field '" + key + "' in " + what_);
}

JsonObject JsonObject::object(const std::string& key, std::string what,
                              std::initializer_list<std::string_view> accepted) const {
    return JsonObject(document_, required(key), child(key), std::move(what), accepted);
}

std::string JsonObject::string(const std::string& key, const std::string& fallback) const {
    const Json* value = find(key);
    if (!value) return fallback;
    if (!value->is_string()) fail(key, "'" + key + "' must be a string, not " + json_type_phrase(*value));
    return value->get<std::string>();
}

bool JsonObject::boolean(const std::string& key, bool fallback) const {
    const Json* value = find(key);
    if (!value) return fallback;
    if (!value->is_boolean()) fail(key, "'" + key + "' must be true or false, not " + json_type_phrase(*value));
    return value->get<bool>();
}

std::int64_t JsonObject::integer(const std::string& key, std::int64_t fallback, std::int64_t lowest,
                                 std::int64_t highest) const {
    const Json* value = find(key);
    return value ? integer_at(document_, *value, child(key), "'" + key + "'", lowest, highest) : fallback;
}

double JsonObject::number(const std::string& key, double fallback, double lowest, double highest) const {
    const Json* value = find(key);
    return value ? number_at(document_, *value, child(key), "'" + key + "'", lowest, highest) : fallback;
}

const Json& JsonObject::array(const std::string& key, bool allow_empty) const {
    const Json& value = required(key);
    if (!value.is_array()) fail(key, "'" + key + "' must be an array, not " + json_type_phrase(value));
    if (!allow_empty && value.empty()) fail(key, "'" + key + "' must not be empty");
    return value;
}

double number_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                 const std::string& what, double lowest, double highest) {
    if (!value.is_number()) fail_at(document, pointer, what + " must be a number, not " + json_type_phrase(value));
    const double number = value.get<double>();
    if (!(number >= lowest && number <= highest))
        fail_at(document, pointer, what + " must be between " + number_text(lowest) + " and " + number_text(highest) +
                                       ", not " + number_text(number));
    return number;
}

std::int64_t integer_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                        const std::string& what, std::int64_t lowest, std::int64_t highest) {
    if (!value.is_number_integer())
        fail_at(document, pointer, what + " must be an integer, not " + json_type_phrase(value));
    if (value.is_number_unsigned() && value.get<std::uint64_t>() > std::uint64_t(highest))
        fail_at(document, pointer, what + " must be between " + std::to_string(lowest) + " and " +
                                       std::to_string(highest) + ", not " + value.dump());
    const std::int64_t number = value.get<std::int64_t>();
    if (number < lowest || number > highest)
        fail_at(document, pointer, what + " must be between " + std::to_string(lowest) + " and " +
                                       std::to_string(highest) + ", not " + std::to_string(number));
    return number;
}

std::array<double, 4> colour_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                                const std::string& what) {
    const std::string shape = what + " must be \"#rrggbb\", \"#rrggbbaa\" or [r, g, b] / [r, g, b, a] in [0,1]";
    std::array<double, 4> colour{0, 0, 0, 1};
    if (value.is_string()) {
        const std::string& text = value.get_ref<const std::string&>();
        bool valid = text.size() >= 1 && text[0] == '#' && (text.size() == 7 || text.size() == 9);
        for (std::size_t i = 1; valid && i < text.size(); ++i) valid = hex_digit(text[i]) >= 0;
        if (!valid) fail_at(document, pointer, shape + ", not '" + text + "'");
        for (std::size_t channel = 0; channel * 2 + 1 < text.size(); ++channel)
            colour[channel] = (hex_digit(text[channel * 2 + 1]) * 16 + hex_digit(text[channel * 2 + 2])) / 255.0;
        return colour;
    }
    if (!value.is_array()) fail_at(document, pointer, shape + ", not " + json_type_phrase(value));
    if (value.size() != 3 && value.size() != 4)
        fail_at(document, pointer, shape + ", not an array of " + std::to_string(value.size()));
    for (std::size_t i = 0; i < value.size(); ++i)
        colour[i] = number_at(document, value[i], json_pointer_child(pointer, i), "each colour component", 0.0, 1.0);
    return colour;
}

plan::Rgba8 colour8_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                       const std::string& what) {
    const std::array<double, 4> colour = colour_at(document, value, pointer, what);
    plan::Rgba8 codes{};
    for (std::size_t i = 0; i < 4; ++i) codes[i] = std::uint8_t(std::floor(colour[i] * 255.0 + 0.5));
    return codes;
}

std::array<int, 2> size_at(const JsonDocument& document, const Json& value, const std::string& pointer,
                           const std::string& what) {
    const std::string shape = what + " must be a string \"WxH\", such as \"256x256\"";
    if (!value.is_string()) fail_at(document, pointer, shape + ", not " + json_type_phrase(value));
    const std::string& text = value.get_ref<const std::string&>();
    const std::size_t x = text.find('x');
    auto dimension = [&](std::string_view digits) -> std::optional<long long> {
        if (digits.empty() || digits.size() > 9 ||
            !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
            return std::nullopt;
        long long number = 0;
        std::from_chars(digits.data(), digits.data() + digits.size(), number);
        return number;
    };
    const auto width = x == std::string::npos ? std::nullopt : dimension(std::string_view(text).substr(0, x));
    const auto height = x == std::string::npos ? std::nullopt : dimension(std::string_view(text).substr(x + 1));
    if (!width || !height) fail_at(document, pointer, shape + ", not '" + text + "'");
    const long long limit = runtime::max_image_dimension;
    if (*width < 1 || *height < 1 || *width > limit || *height > limit)
        fail_at(document, pointer, what + " '" + text + "' is out of range: width and height must be between 1 and " +
                                       std::to_string(limit));
    return {int(*width), int(*height)};
}

} // namespace passplan::scene::detail
