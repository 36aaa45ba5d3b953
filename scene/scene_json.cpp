// Scene files: the top level, the framebuffer, the clear values and the textures. Objects are
// read in scene_json_objects.cpp once the textures they refer to are known.

#include "scene/scene_json.hpp"

#include "compiler/target.hpp"
#include "raster/sampler.hpp"
#include "scene/scene_json_fields.hpp"
#include "scene/scene_json_objects.hpp"
#include "support/input_file.hpp"
#include "support/wording.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

namespace passplan::scene {

using namespace detail;

namespace {

constexpr std::string_view version_key = "passplan_scene";

// Reserved words and function names of the language (docs/language.md, "Tokens").
constexpr std::string_view reserved_words[] = {"let", "texture", "out", "color", "lerp",
                                               "dot3", "min", "max", "rgb", "rgba"};

// A name a material can use for a texture: texture letters (A, T0) or a long name (brick).
bool is_texture_name(std::string_view name) {
    if (name.empty()) return false;
    auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
    if (name[0] >= 'A' && name[0] <= 'Z') return std::all_of(name.begin() + 1, name.end(), is_digit);
    if (!((name[0] >= 'a' && name[0] <= 'z') || name[0] == '_')) return false;
    if (!std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }))
        return false;
    return std::find(std::begin(reserved_words), std::end(reserved_words), name) == std::end(reserved_words);
}

class SceneReader {
public:
    SceneReader(const JsonDocument& document, std::filesystem::path base_directory)
        : document_(document), values_(document, scene_wording), base_directory_(std::move(base_directory)) {}

    Scene read() {
        const Json& root = values_.object_at(document_.root(), "", "a scene file");
        check_version(root);
        const JsonObjectReader top = scene_object(document_, root, "", "the scene",
                                                  {std::string(version_key), "description", "framebuffer", "target",
                                                   "rounding", "clear", "fog", "textures", "objects"});
        Scene scene;
        scene.path = document_.where();
        scene.description = top.string("description", "");
        read_framebuffer(top, scene);
        scene.target = read_target(top);
        if (top.has("rounding")) scene.rounding = enumerator<RoundingModel>(top, "rounding", RoundingModel::Exact);
        if (top.has("clear")) read_clear(top, scene);
        if (top.has("fog")) read_fog(top, scene);
        if (top.has("textures")) read_textures(top, scene);
        const Json& objects = top.array("objects", true);
        for (std::size_t i = 0; i < objects.size(); ++i) scene.objects.push_back(read_scene_object(document_, scene, i));
        return scene;
    }

private:
    const JsonDocument& document_;
    JsonValueReader values_;
    std::filesystem::path base_directory_;

    // The version comes first: a file of another kind should be told so, not have its fields
    // reported one by one.
    void check_version(const Json& root) const {
        const std::string key(version_key);
        const std::string expected = "this passplan reads scene version " + std::to_string(scene_format_version);
        auto found = root.find(key);
        if (found == root.end())
            values_.fail_at("", "missing field '" + key + "': a scene file starts with {\"" + key + "\": " +
                                       std::to_string(scene_format_version) + ", ...}");
        const std::string pointer = json_pointer_child("", key);
        if (!found->is_number_integer())
            values_.fail_at(pointer, "'" + key + "' must be an integer (" + expected + "), not " + json_type_phrase(*found));
        if (*found != scene_format_version)
            values_.fail_at(pointer, "scene version " + found->dump() + " is not supported; " + expected);
    }

    std::string resolve_path(const std::string& path) const {
        const std::filesystem::path given(path);
        if (given.is_absolute() || base_directory_.empty()) return path;
        return (base_directory_ / given).lexically_normal().string();
    }

    void read_framebuffer(const JsonObjectReader& top, Scene& scene) const {
        const JsonObjectReader framebuffer =
            top.object("framebuffer", "the framebuffer", {"size", "format", "depth_bits", "stencil_bits", "dither"});
        const auto size = size_at(values_, framebuffer.required("size"), framebuffer.child("size"), "'size'");
        scene.width = size[0];
        scene.height = size[1];
        if (const Json* format = framebuffer.find("format")) {
            if (!format->is_string())
                framebuffer.fail("format", "'format' must be the name of a pixel format, not " + json_type_phrase(*format));
            const std::string& name = format->get_ref<const std::string&>();
            const auto found = pixel_format_from_name(name);
            if (!found) {
                std::vector<std::string> names;
                for (const auto& entry : pixel_formats) names.emplace_back(entry.name);
                framebuffer.fail("format", "unknown framebuffer format '" + name + "'; expected " + or_list(names));
            }
            scene.format = *found;
        }
        scene.depth_bits = int(framebuffer.integer("depth_bits", scene.depth_bits, 0, 32));
        if (scene.depth_bits != 0 && scene.depth_bits != 16 && scene.depth_bits != 24)
            framebuffer.fail("depth_bits", "'depth_bits' must be 0, 16 or 24, not " + std::to_string(scene.depth_bits));
        scene.stencil_bits = int(framebuffer.integer("stencil_bits", scene.stencil_bits, 0, 32));
        if (scene.stencil_bits != 0 && scene.stencil_bits != 8)
            framebuffer.fail("stencil_bits", "'stencil_bits' must be 0 or 8, not " + std::to_string(scene.stencil_bits));
        scene.dither = framebuffer.boolean("dither", scene.dither);
    }

    // A built-in target name, or a target file (loaded here so that its mistakes show at load).
    std::string read_target(const JsonObjectReader& top) const {
        const std::string name = top.string("target", "gles11");
        if (name.ends_with(".json")) {
            const std::string path = resolve_path(name);
            std::error_code error;
            if (!std::filesystem::is_regular_file(path, error))
                top.fail("target", "no such target file '" + name + "'" + (path != name ? " (" + path + ")" : ""));
            compiler::load_target_file(path); // its errors are located in the target file
            return path;
        }
        try {
            compiler::builtin_target(name);
        } catch (const InputError& unknown) {
            top.fail("target", unknown.diagnostic().message);
        }
        return name;
    }

    void read_clear(const JsonObjectReader& top, Scene& scene) const {
        const JsonObjectReader clear = top.object("clear", "the clear values", {"color", "depth", "stencil"});
        if (const Json* color = clear.find("color"))
            scene.clear.color = colour8_at(values_, *color, clear.child("color"), "'color'");
        if (clear.has("depth") && scene.depth_bits == 0)
            clear.fail("depth", "'depth' needs a depth buffer, but the framebuffer's 'depth_bits' is 0");
        scene.clear.depth = clear.number("depth", scene.clear.depth, 0.0, 1.0);
        if (clear.has("stencil") && scene.stencil_bits == 0)
            clear.fail("stencil", "'stencil' needs a stencil buffer, but the framebuffer's 'stencil_bits' is 0");
        scene.clear.stencil = std::uint32_t(clear.integer("stencil", 0, 0, (1 << scene.stencil_bits) - 1));
    }

    void read_fog(const JsonObjectReader& top, Scene& scene) const {
        const JsonObjectReader fog = top.object("fog", "the fog", {"mode", "start", "end", "density", "color"});
        SceneFog out;
        out.mode = enumerator<FogMode>(fog, "mode", out.mode);
        constexpr double limit = 1e9; // as plans take them
        out.start = fog.number("start", out.start, -limit, limit);
        out.end = fog.number("end", out.end, -limit, limit);
        out.density = fog.number("density", out.density, 0.0, limit);
        if (out.mode == FogMode::Linear && out.end == out.start)
            fog.fail(fog.has("end") ? "end" : "start",
                     "LINEAR fog needs 'end' different from 'start' (f = (end - c)/(end - start)); both are " +
                         Json(out.end).dump());
        if (const Json* color = fog.find("color")) out.color = colour_at(values_, *color, fog.child("color"), "'color'");
        scene.fog = out;
    }

    void read_textures(const JsonObjectReader& top, Scene& scene) const {
        const Json& textures = values_.object_at(top.required("textures"), top.child("textures"), "'textures'");
        for (auto it = textures.begin(); it != textures.end(); ++it) // nlohmann keeps keys sorted
            scene.textures.push_back(read_texture(it.key(), it.value(), top.child("textures")));
    }

    SceneTexture read_texture(const std::string& name, const Json& value, const std::string& textures_pointer) const {
        SceneTexture texture;
        texture.name = name;
        texture.json_pointer = json_pointer_child(textures_pointer, name);
        if (!is_texture_name(name))
            values_.fail_at(texture.json_pointer,
                    "'" + name + "' is not a texture name a material can use: texture letters (A, T0) or a long "
                    "name (brick, light_map) that is not a reserved word");
        const std::string what = "texture '" + name + "'";
        const JsonObjectReader fields =
            scene_object(document_, value, texture.json_pointer, what,
                         {"source", "levels", "generate_mipmaps", "size", "format", "filter", "min_filter", "wrap", "set"});
        if (fields.has("source") && fields.has("levels"))
            fields.fail("levels", "give 'source' or 'levels' (level 0 first), not both");
        if (const Json* levels = fields.find("levels")) {
            const std::string pointer = fields.child("levels");
            const std::string shape = "'levels' must be an array of texture sources, level 0 first";
            if (!levels->is_array()) values_.fail_at(pointer, shape + ", not " + json_type_phrase(*levels));
            if (levels->empty()) values_.fail_at(pointer, shape + ", not an empty array");
            texture.levels_at = diagnostic_at(pointer);
            for (std::size_t level = 0; level < levels->size(); ++level) {
                const std::string at = json_pointer_child(pointer, level);
                runtime::TextureSource source = read_source(name, (*levels)[level], at, "level " + std::to_string(level));
                if (level == 0) {
                    texture.source = std::move(source);
                    texture.source_at = diagnostic_at(at);
                } else {
                    texture.level_sources.push_back(std::move(source));
                    texture.level_source_at.push_back(diagnostic_at(at));
                }
            }
        } else {
            if (!fields.has("source")) fields.fail("missing field 'source' in " + what);
            texture.source = read_source(name, fields.required("source"), fields.child("source"), "'source'");
            texture.source_at = diagnostic_at(fields.child("source"));
        }
        texture.generate_mipmaps = fields.boolean("generate_mipmaps", false);
        if (texture.generate_mipmaps && fields.has("levels"))
            fields.fail("generate_mipmaps", "\"generate_mipmaps\": true makes levels 1 and on from level 0; it cannot go "
                                            "with 'levels', which gives them");
        if (const Json* size = fields.find("size")) {
            const auto dimensions = size_at(values_, *size, fields.child("size"), "'size'");
            texture.size = runtime::ImageSize{dimensions[0], dimensions[1]};
        } else if (std::holds_alternative<runtime::ProceduralTexture>(texture.source)) {
            const Json* levels = fields.find("levels");
            const std::string spec = (levels ? (*levels)[0] : fields.required("source")).get<std::string>();
            fields.fail("procedural texture '" + spec + "' needs a 'size', such as \"64x64\"");
        }
        texture.base_format_from_file =
            std::holds_alternative<runtime::ImageFile>(texture.source) && !fields.has("format");
        texture.base_format = enumerator<TextureFormat>(fields, "format", TextureFormat::Rgba);
        texture.sampler = read_sampler(fields, texture.has_mipmaps());
        texture.coordinate_set = int(fields.integer("set", 0, 0, max_coordinate_sets - 1));
        return texture;
    }

    Diagnostic diagnostic_at(const std::string& pointer) const {
        return make_diagnostic(document_.where(), document_.text(), document_.location_of(pointer), pointer + ": ");
    }

    // One texture source, a procedural spec or an image file that must exist; `what` names
    // the value in messages ("'source'", "level 2").
    runtime::TextureSource read_source(const std::string& name, const Json& value, const std::string& pointer,
                                       const std::string& what) const {
        const std::string& spec = values_.string_at(value, pointer, what + " must be a string");
        if (spec.empty()) values_.fail_at(pointer, what + " must not be empty");
        runtime::TextureSource source;
        try {
            source = runtime::parse_texture_source(name, spec);
        } catch (const InputError& error) {
            std::string message = error.diagnostic().message;
            const std::string prefix = "binding '" + name + "': ";
            if (message.starts_with(prefix)) message.erase(0, prefix.size());
            values_.fail_at(pointer, message);
        }
        if (auto* file = std::get_if<runtime::ImageFile>(&source)) {
            file->path = resolve_path(spec);
            std::error_code error;
            if (!std::filesystem::is_regular_file(file->path, error))
                values_.fail_at(pointer, "no such image file '" + spec + "'" +
                                             (file->path != spec ? " (" + file->path + ")" : ""));
        }
        return source;
    }

    raster::SamplerState read_sampler(const JsonObjectReader& fields, bool has_mipmaps) const {
        raster::SamplerState sampler;
        if (const Json* filter = fields.find("filter")) {
            if (!filter->is_string())
                fields.fail("filter", "'filter' must be \"nearest\" or \"linear\", not " + json_type_phrase(*filter));
            const std::string& name = filter->get_ref<const std::string&>();
            const auto found = raster::sample_filter_from_name(name);
            if (found && raster::uses_mipmaps(*found))
                fields.fail("filter", "'" + name + "' is a minification filter: give it as 'min_filter' ('filter' "
                                      "magnifies, with nearest or linear)");
            if (!found) fields.fail("filter", "unknown filter '" + name + "'; expected nearest or linear");
            sampler.mag_filter = sampler.min_filter = *found;
        }
        if (const Json* filter = fields.find("min_filter")) {
            const std::string expected = "nearest, linear, nearest_mipmap_nearest, linear_mipmap_nearest, "
                                         "nearest_mipmap_linear or linear_mipmap_linear";
            if (!filter->is_string())
                fields.fail("min_filter", "'min_filter' must be one of " + expected + ", not " + json_type_phrase(*filter));
            const std::string& name = filter->get_ref<const std::string&>();
            const auto found = raster::sample_filter_from_name(name);
            if (!found) fields.fail("min_filter", "unknown minification filter '" + name + "'; expected " + expected);
            if (raster::uses_mipmaps(*found) && !has_mipmaps)
                fields.fail("min_filter", "'" + name + "' reads mipmap levels: give the texture 'levels' or "
                                          "\"generate_mipmaps\": true");
            sampler.min_filter = *found;
        }
        if (const Json* wrap = fields.find("wrap")) {
            const std::string shape = "'wrap' must be \"repeat\", \"clamp_to_edge\" or [s, t] with one of those each";
            auto mode_at = [&](const Json& value, const std::string& pointer) {
                if (!value.is_string()) values_.fail_at(pointer, shape + ", not " + json_type_phrase(value));
                const std::string& name = value.get_ref<const std::string&>();
                const auto found = raster::wrap_mode_from_name(name);
                if (!found) values_.fail_at(pointer, "unknown wrap mode '" + name + "'; expected repeat or clamp_to_edge");
                return *found;
            };
            if (wrap->is_array()) {
                if (wrap->size() != 2) fields.fail("wrap", shape + ", not an array of " + std::to_string(wrap->size()));
                sampler.wrap_s = mode_at((*wrap)[0], json_pointer_child(fields.child("wrap"), 0));
                sampler.wrap_t = mode_at((*wrap)[1], json_pointer_child(fields.child("wrap"), 1));
            } else {
                sampler.wrap_s = sampler.wrap_t = mode_at(*wrap, fields.child("wrap"));
            }
        }
        return sampler;
    }
};

} // namespace

Scene parse_scene(std::string_view text, std::string_view where, const std::filesystem::path& base_directory) {
    const JsonDocument document{std::string(text), std::string(where)};
    return SceneReader(document, base_directory).read();
}

Scene load_scene_file(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) throw InputError(Diagnostic{path, std::nullopt, "no such scene file", ""});
    return parse_scene(read_file(path), path, std::filesystem::path(path).parent_path());
}

} // namespace passplan::scene
