#include "runtime/binding_spec.hpp"

#include "runtime/image_io.hpp"
#include "support/diagnostic.hpp"
#include "support/identifier.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

namespace passplan::runtime {

namespace {

// Errors point into the argument as the user typed it: "--bind:1:9: error: …" with a caret.
[[noreturn]] void fail_in(std::string_view where, std::string_view text, std::size_t offset, std::size_t length,
                          std::string message) {
    throw InputError(make_diagnostic(std::string(where), text, locate(text, offset, length), std::move(message)));
}

// A binding's spec, with where it sits in "NAME=SPEC" for the caret.
struct SpecText {
    std::string_view name;
    std::string_view spec;
    std::string argument; // NAME=SPEC

    SpecText(std::string_view name_, std::string_view spec_)
        : name(name_), spec(spec_), argument(std::string(name_) + "=" + std::string(spec_)) {}

    // `part` must be a view into `spec`.
    [[noreturn]] void fail(std::string_view part, const std::string& message) const {
        const std::size_t offset = name.size() + 1 + std::size_t(part.data() - spec.data());
        fail_in("--bind", argument, offset, part.size(), "binding '" + std::string(name) + "': " + message);
    }
};

template <class Integer> bool parse_integer(std::string_view text, Integer& value) {
    if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return false;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    return error == std::errc() && end == text.data() + text.size();
}

// A component of const:r,g,b[,a]: a plain decimal ("1", "0.25", ".5") in [0,1], converted to
// the nearest 8-bit code, half up (0.5 → 128).
std::uint8_t constant_component(const SpecText& text, std::string_view component) {
    bool digits = false, point = false, plain = !component.empty();
    for (char c : component) {
        if (std::isdigit(static_cast<unsigned char>(c))) digits = true;
        else if (c == '.' && !point) point = true;
        else plain = false;
    }
    double value = 0;
    if (!plain || !digits ||
        std::from_chars(component.data(), component.data() + component.size(), value).ec != std::errc())
        text.fail(component, "const: component '" + std::string(component) + "' is not a decimal number");
    if (value > 1.0) text.fail(component, "const: component '" + std::string(component) + "' is outside [0,1]");
    return std::uint8_t(std::floor(value * 255.0 + 0.5));
}

SolidColor parse_constant(const SpecText& text, std::string_view body) {
    std::vector<std::uint8_t> codes;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = body.find(',', start);
        const std::string_view component = body.substr(start, comma == std::string_view::npos ? body.npos : comma - start);
        codes.push_back(constant_component(text, component));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (codes.size() != 3 && codes.size() != 4)
        text.fail(body, "const: expected 3 or 4 components r,g,b[,a], got " + std::to_string(codes.size()));
    return SolidColor{{codes[0], codes[1], codes[2], codes.size() == 4 ? codes[3] : std::uint8_t(255)}};
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

SolidColor parse_hex(const SpecText& text) {
    const std::string_view digits = text.spec.substr(1);
    bool valid = digits.size() == 6 || digits.size() == 8;
    for (char c : digits) valid = valid && hex_digit(c) >= 0;
    if (!valid) text.fail(text.spec, "expected #rrggbb or #rrggbbaa, got '" + std::string(text.spec) + "'");
    Rgba8 color{0, 0, 0, 255};
    for (std::size_t channel = 0; channel * 2 < digits.size(); ++channel)
        color[channel] = std::uint8_t(hex_digit(digits[channel * 2]) * 16 + hex_digit(digits[channel * 2 + 1]));
    return SolidColor{color};
}

constexpr std::string_view procedural_forms =
    "gradient:x, gradient:y, const:r,g,b[,a], #rrggbb[aa], checker:N, noise:SEED";

// A spec such as "gradiant:x" is more likely a misspelt procedural than a file name.
bool looks_procedural(std::string_view spec) {
    const std::size_t colon = spec.find(':');
    if (colon == std::string_view::npos || colon == 0) return false;
    for (char c : spec.substr(0, colon))
        if (!std::isalpha(static_cast<unsigned char>(c))) return false;
    return true;
}

} // namespace

ImageSize parse_size(std::string_view text) {
    const std::size_t x = text.find('x');
    auto all_digits = [](std::string_view part) {
        return !part.empty() && std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (x == std::string_view::npos || !all_digits(text.substr(0, x)) || !all_digits(text.substr(x + 1)))
        fail_in("--size", text, 0, text.size(), "expected WxH, such as 256x256");
    ImageSize size;
    const bool fits = parse_integer(text.substr(0, x), size.width) && parse_integer(text.substr(x + 1), size.height);
    if (!fits || size.width < 1 || size.height < 1 || size.width > max_image_dimension ||
        size.height > max_image_dimension)
        fail_in("--size", text, 0, text.size(),
                "width and height must be between 1 and " + std::to_string(max_image_dimension));
    return size;
}

BindingArgument parse_binding_argument(std::string_view text) {
    const std::size_t equals = text.find('=');
    if (equals == std::string_view::npos)
        fail_in("--bind", text, 0, text.size(), "expected NAME=SPEC, such as A=gradient:x");
    BindingArgument binding{std::string(text.substr(0, equals)), std::string(text.substr(equals + 1))};
    if (!is_identifier(binding.name))
        fail_in("--bind", text, 0, equals, "binding name '" + binding.name + "' is not an identifier");
    if (binding.spec.empty()) fail_in("--bind", text, equals + 1, 1, "binding '" + binding.name + "' has an empty spec");
    return binding;
}

TextureSource parse_texture_source(std::string_view name, std::string_view spec) {
    const SpecText text(name, spec);
    auto body_after = [&](std::string_view prefix) -> std::optional<std::string_view> {
        if (!spec.starts_with(prefix)) return std::nullopt;
        return spec.substr(prefix.size());
    };
    if (auto axis = body_after("gradient:")) {
        if (*axis == "x") return Gradient{GradientAxis::X};
        if (*axis == "y") return Gradient{GradientAxis::Y};
        text.fail(*axis, "gradient: expected gradient:x or gradient:y");
    }
    if (auto body = body_after("const:")) return parse_constant(text, *body);
    if (spec.starts_with('#')) return parse_hex(text);
    if (auto size = body_after("checker:")) {
        int square_size = 0;
        if (!parse_integer(*size, square_size) || square_size < 1)
            text.fail(*size, "checker: the square size must be a positive integer, got '" + std::string(*size) + "'");
        return Checker{square_size};
    }
    if (auto seed_text = body_after("noise:")) {
        std::uint64_t seed = 0;
        if (!parse_integer(*seed_text, seed))
            text.fail(*seed_text,
                      "noise: the seed must be an unsigned 64-bit integer, got '" + std::string(*seed_text) + "'");
        return Noise{seed};
    }
    return ImageFile{std::string(spec)};
}

Texture load_texture(const BindingArgument& binding, ImageSize size) {
    const TextureSource source = parse_texture_source(binding.name, binding.spec);
    if (const auto* procedural = std::get_if<ProceduralTexture>(&source))
        return generate_procedural(*procedural, size.width, size.height);

    const SpecText text(binding.name, binding.spec);
    const std::string& path = std::get<ImageFile>(source).path;
    std::error_code error;
    if (!std::filesystem::exists(path, error)) {
        std::string message = "no such file '" + path + "'";
        if (looks_procedural(path)) message += " (nor a procedural spec: " + std::string(procedural_forms) + ")";
        text.fail(text.spec, message);
    }
    Texture texture;
    try {
        texture = read_image_file(path, RequiredSize{size.width, size.height, "--size is", ""});
    } catch (const InputError& read_error) {
        text.fail(text.spec, read_error.diagnostic().message);
    }
    return texture;
}

Bindings build_bindings(const std::vector<BindingArgument>& arguments, ImageSize size) {
    std::set<std::string> names;
    for (const BindingArgument& binding : arguments) {
        if (!names.insert(binding.name).second) {
            const std::string argument = binding.name + "=" + binding.spec;
            fail_in("--bind", argument, 0, binding.name.size(), "binding '" + binding.name + "' is given twice");
        }
        parse_texture_source(binding.name, binding.spec);
    }
    Bindings bindings;
    for (const BindingArgument& binding : arguments) {
        Texture texture = load_texture(binding, size);
        if (binding.name == primary_color_name) bindings.primary_color = std::move(texture);
        else if (binding.name == fog_coordinate_name) bindings.fog_coordinate = std::move(texture);
        else bindings.textures.emplace(binding.name, std::move(texture));
    }
    return bindings;
}

Bindings build_bindings(const std::vector<std::string>& arguments, ImageSize size) {
    std::vector<BindingArgument> parsed;
    parsed.reserve(arguments.size());
    for (const std::string& argument : arguments) parsed.push_back(parse_binding_argument(argument));
    return build_bindings(parsed, size);
}

} // namespace passplan::runtime
