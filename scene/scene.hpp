#pragma once
// A scene: textured triangles drawn into one framebuffer, each object shaded by a passplan
// material expression ("AB + CD") that the compiler turns into passes.
//
// This is the plain data a scene file (docs/scene-format.md) loads into; scene/scene_json
// reads and checks it, scene/scene_textures makes its textures, and the renderer draws it.
// Everything the renderer needs is resolved here: defaults are filled in, relative paths
// made relative to the scene file's directory, and every material has been parsed and its
// texture names matched to scene textures, so a Scene that loaded can be drawn.

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "compiler/plan.hpp"
#include "raster/cull.hpp"
#include "raster/raster.hpp"
#include "raster/sampler.hpp"
#include "runtime/binding_spec.hpp"
#include "support/diagnostic.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace passplan::scene {

using plan::Rgba8;

// The version this passplan reads and writes ("passplan_scene": 1).
inline constexpr int scene_format_version = 1;

// The most texture coordinate sets a vertex carries: as many as the rasterizer interpolates.
inline constexpr int max_coordinate_sets = raster::max_coordinate_sets;

// How vertex positions are given.
enum class CoordinateSpace : unsigned char {
    Pixels, // x right, y down from the framebuffer's top-left corner; z is window depth in [0,1]
    Clip,   // clip coordinates (x, y, z, w) before the perspective divide; y up, as GL
};

struct SceneTexture {
    std::string name;                       // the name materials use: "A", "T0", "brick"
    runtime::TextureSource source;          // level 0: procedural, or an image file (path resolved against the scene's directory)
    std::optional<runtime::ImageSize> size; // level 0's; always set for procedural sources; for files, the size the file must have
    // Mipmap levels 1..q as "levels" gives them after level 0 (`source`), each made at or read
    // with the size the chain gives it (raster/mipmap.hpp), and where each is written. Empty
    // without explicit levels.
    std::vector<runtime::TextureSource> level_sources;
    std::vector<Diagnostic> level_source_at;
    Diagnostic levels_at;                   // where "levels" is written: a chain of the wrong length points there
    bool generate_mipmaps = false;          // levels 1..q made from level 0 by the box filter
    TextureFormat base_format = TextureFormat::Rgba; // what the texture units read (ES 1.1 Table 3.14)
    bool base_format_from_file = false;     // an image file without "format": its channel count decides
    raster::SamplerState sampler;           // min_filter defaults to the (magnification) filter
    int coordinate_set = 0;                 // which of the vertices' texcoord sets it reads (0..3)
    std::string json_pointer;               // "/textures/A", for messages
    Diagnostic source_at;                   // where its "source" (or level 0) is written: errors reading the file point there

    bool has_mipmaps() const { return generate_mipmaps || !level_sources.empty(); }
};

struct SceneVertex {
    std::array<double, 4> position{0, 0, 0, 1};  // x, y, z, w in the object's CoordinateSpace
    std::array<double, 4> color{1, 1, 1, 1};     // the primary colour, each channel in [0,1]
    std::vector<std::array<double, 2>> texcoords; // one (s, t) per set; t = 0 is the image's top row
};

struct SceneObject {
    std::string name;
    std::string material;       // passplan source text, e.g. "AB + CD"
    std::string material_where; // how diagnostics name it: "<scene file>:/objects/2/material"
    // Material texture name → scene texture name; a name not listed maps to itself.
    std::map<std::string, std::string> texture_names;
    // Every texture the material reads, by material name, with the scene texture it denotes
    // (texture_names applied): what the renderer binds.
    std::map<std::string, std::string> material_textures;
    CoordinateSpace space = CoordinateSpace::Pixels;
    std::vector<SceneVertex> vertices;
    std::vector<std::array<int, 3>> triangles; // indices into vertices
    raster::CullState cull;     // off unless given: both windings are drawn
    bool transparent = false;
    plan::BlendState blend;     // transparent: enabled, SRC_ALPHA, ONE_MINUS_SRC_ALPHA; opaque: disabled
    plan::DepthState depth;     // enabled when the framebuffer has depth, LESS, write = !transparent;
                                // offset_factor/offset_units: polygon offset
    plan::StencilState stencil; // disabled unless given
    plan::AlphaTest alpha_test; // disabled unless given
    std::string json_pointer;   // "/objects/2"
};

// Fog on every object (ES 1.1 §3.8), with each fragment's eye distance w as its fog
// coordinate. The colour is real; plans carry its 8-bit code.
struct SceneFog {
    FogMode mode = FogMode::Exp;
    double start = 0.0, end = 1.0, density = 1.0;
    std::array<double, 4> color{0, 0, 0, 1}; // each channel in [0,1]

    // The colour as an 8-bit code, round(255·v) half up, as other scene colours are stored.
    plan::Rgba8 color_code() const {
        plan::Rgba8 codes{};
        for (std::size_t i = 0; i < 4; ++i) codes[i] = std::uint8_t(std::floor(color[i] * 255.0 + 0.5));
        return codes;
    }
    // The fog state of a pass that fogs towards `colour` (the scene's code, or black).
    plan::FogState pass_fog(const plan::Rgba8& colour) const { return plan::FogState{mode, start, end, density, colour}; }
};

struct SceneClear {
    Rgba8 color{0, 0, 0, 255};
    double depth = 1.0;
    std::uint32_t stencil = 0;
};

struct Scene {
    int version = scene_format_version;
    std::string description;
    int width = 0, height = 0;
    PixelFormat format = PixelFormat::Rgba8888;
    std::string target = "gles11";         // a built-in name, or a target JSON path (resolved against the scene's directory)
    std::optional<RoundingModel> rounding; // empty: the target's
    bool dither = false;
    int depth_bits = 24;                   // 0, 16 or 24
    int stencil_bits = 0;                  // 0 or 8
    SceneClear clear;
    std::optional<SceneFog> fog;           // empty: no fog
    std::vector<SceneTexture> textures;    // sorted by name
    std::vector<SceneObject> objects;      // in file order (the renderer sorts: opaque front to back, transparent back to front)
    std::string path;                      // the file it came from ("<scene>" for text)

    // The texture called `name`, or null.
    const SceneTexture* find_texture(const std::string& name) const {
        for (const auto& texture : textures)
            if (texture.name == name) return &texture;
        return nullptr;
    }
};

} // namespace passplan::scene
