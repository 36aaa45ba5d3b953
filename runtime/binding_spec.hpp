#pragma once
// The text of `--bind NAME=SPEC` and `--size WxH`, turned into runtime::Bindings.
//
// SPEC is a procedural texture (runtime/procedural.hpp) when it starts with one of the
// prefixes `gradient:`, `const:`, `checker:`, `noise:` or `#`, and an image file path
// otherwise. NAME is a texture name of the expression, or `color` for the primary (vertex)
// colour. Every mistake is an InputError whose message names the binding; docs/bindings.md
// lists the specs with examples.

#include "runtime/binding_check.hpp"
#include "runtime/image.hpp"
#include "runtime/procedural.hpp"

#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace passplan::runtime {

// The name that binds the primary colour instead of a texture.

struct ImageSize {
    int width = 0;
    int height = 0;
    friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

// Largest accepted width or height.
inline constexpr int max_image_dimension = 16384;

// "256x256" → {256, 256}; 1 ≤ width, height ≤ max_image_dimension.
ImageSize parse_size(std::string_view text);

// One `--bind` argument, split at its first '='.
struct BindingArgument {
    std::string name;
    std::string spec;
    friend bool operator==(const BindingArgument&, const BindingArgument&) = default;
};

// "A=gradient:x" → {"A", "gradient:x"}. The name must be an identifier
// ([A-Za-z_][A-Za-z0-9_]*) and the spec non-empty.
BindingArgument parse_binding_argument(std::string_view text);

struct ImageFile {
    std::string path;
    friend bool operator==(const ImageFile&, const ImageFile&) = default;
};

// What a spec denotes.
using TextureSource = std::variant<ProceduralTexture, ImageFile>;

// Parses SPEC for binding `name` (named in error messages); checks syntax only.
TextureSource parse_texture_source(std::string_view name, std::string_view spec);

// The texture a binding denotes at `size`: generated, or read and checked against `size`.
Texture load_texture(const BindingArgument& binding, ImageSize size);

// All bindings at `size`; `color` goes to primary_color, every other name to textures.
// Syntax and duplicates are checked for every argument before any file is read.
Bindings build_bindings(const std::vector<BindingArgument>& arguments, ImageSize size);
Bindings build_bindings(const std::vector<std::string>& arguments, ImageSize size);

} // namespace passplan::runtime
