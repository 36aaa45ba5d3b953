#include "scene/scene_json_fields.hpp"

#include "runtime/binding_spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

namespace passplan::scene::detail {

namespace {

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

} // namespace

std::array<double, 4> colour_at(const JsonValueReader& values, const Json& value, const std::string& pointer,
                                const std::string& what) {
    const std::string shape = what + " must be \"#rrggbb\", \"#rrggbbaa\" or [r, g, b] / [r, g, b, a] in [0,1]";
    std::array<double, 4> colour{0, 0, 0, 1};
    if (value.is_string()) {
        const std::string& text = value.get_ref<const std::string&>();
        bool valid = text.size() >= 1 && text[0] == '#' && (text.size() == 7 || text.size() == 9);
        for (std::size_t i = 1; valid && i < text.size(); ++i) valid = hex_digit(text[i]) >= 0;
        if (!valid) values.fail_at(pointer, shape + ", not '" + text + "'");
        for (std::size_t channel = 0; channel * 2 + 1 < text.size(); ++channel)
            colour[channel] = (hex_digit(text[channel * 2 + 1]) * 16 + hex_digit(text[channel * 2 + 2])) / 255.0;
        return colour;
    }
    if (!value.is_array()) values.fail_at(pointer, shape + ", not " + json_type_phrase(value));
    if (value.size() != 3 && value.size() != 4)
        values.fail_at(pointer, shape + ", not an array of " + std::to_string(value.size()));
    for (std::size_t i = 0; i < value.size(); ++i)
        colour[i] = values.number_at(value[i], json_pointer_child(pointer, i), "each colour component", 0.0, 1.0);
    return colour;
}

plan::Rgba8 colour8_at(const JsonValueReader& values, const Json& value, const std::string& pointer,
                       const std::string& what) {
    const std::array<double, 4> colour = colour_at(values, value, pointer, what);
    plan::Rgba8 codes{};
    for (std::size_t i = 0; i < 4; ++i) codes[i] = std::uint8_t(std::floor(colour[i] * 255.0 + 0.5));
    return codes;
}

std::array<int, 2> size_at(const JsonValueReader& values, const Json& value, const std::string& pointer,
                           const std::string& what) {
    const std::string shape = what + " must be a string \"WxH\", such as \"256x256\"";
    if (!value.is_string()) values.fail_at(pointer, shape + ", not " + json_type_phrase(value));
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
    if (!width || !height) values.fail_at(pointer, shape + ", not '" + text + "'");
    const long long limit = runtime::max_image_dimension;
    if (*width < 1 || *height < 1 || *width > limit || *height > limit)
        values.fail_at(pointer, what + " '" + text + "' is out of range: width and height must be between 1 and " +
                                       std::to_string(limit));
    return {int(*width), int(*height)};
}

} // namespace passplan::scene::detail
