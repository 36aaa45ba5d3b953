#include "scene/scene_textures.hpp"

#include "raster/mipmap.hpp"
#include "runtime/image_io.hpp"
#include "runtime/procedural.hpp"
#include "support/diagnostic.hpp"

namespace passplan::scene {

namespace {

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// Located at `at` in the scene file when the scene was read from one.
[[noreturn]] void fail_at(const Scene& scene, const SceneTexture& texture, const Diagnostic& at,
                          const std::string& pointer_suffix, const std::string& message) {
    if (at.location) {
        Diagnostic located = at;
        located.message += message;
        throw InputError(std::move(located));
    }
    throw InputError(Diagnostic{scene.path, std::nullopt, texture.json_pointer + pointer_suffix + ": " + message, ""});
}

// One level's source made at, or read with, `required` (level 0 without 'size': any size).
runtime::Texture load_source(const Scene& scene, const SceneTexture& texture, const runtime::TextureSource& source,
                             const Diagnostic& at, const std::string& pointer_suffix,
                             const std::optional<runtime::RequiredSize>& required) {
    if (const auto* procedural = std::get_if<runtime::ProceduralTexture>(&source)) {
        if (!required) fail_at(scene, texture, at, pointer_suffix, "a procedural texture needs a size");
        runtime::Texture generated = runtime::generate_procedural(*procedural, required->width, required->height);
        generated.base_format = texture.base_format;
        return generated;
    }
    runtime::Texture image;
    try {
        image = runtime::read_image_file(std::get<runtime::ImageFile>(source).path, required);
    } catch (const InputError& error) {
        fail_at(scene, texture, at, pointer_suffix, error.diagnostic().message);
    }
    if (!texture.base_format_from_file) image.base_format = texture.base_format;
    return image;
}

} // namespace

runtime::Texture load_scene_texture(const Scene& scene, const SceneTexture& texture) {
    std::optional<runtime::RequiredSize> required;
    if (texture.size) required = runtime::RequiredSize{texture.size->width, texture.size->height, "'size' is", ""};
    const std::string suffix = texture.level_sources.empty() ? "/source" : "/levels/0";
    return load_source(scene, texture, texture.source, texture.source_at, suffix, required);
}

std::vector<runtime::Texture> load_scene_texture_levels(const Scene& scene, const SceneTexture& texture) {
    std::vector<runtime::Texture> levels{load_scene_texture(scene, texture)};
    const int width = levels[0].width, height = levels[0].height;
    if (texture.generate_mipmaps) return raster::generate_mipmaps(levels[0]);
    if (texture.level_sources.empty()) return levels;
    const int count = raster::mipmap_level_count(width, height);
    const int given = 1 + int(texture.level_sources.size());
    if (given != count) {
        const raster::LevelSize last = raster::mipmap_level_size(width, height, given - 1);
        const std::string chain = "the mipmap chain of a " + size_text(width, height) + " level 0 has " +
                                  std::to_string(count) + " levels, down to 1x1";
        fail_at(scene, texture, texture.levels_at, "/levels",
                given < count ? std::to_string(given) + " levels end at " + size_text(last.width, last.height) + "; " + chain
                              : std::to_string(given) + " levels are too many: " + chain);
    }
    for (int level = 1; level < count; ++level) {
        const raster::LevelSize size = raster::mipmap_level_size(width, height, level);
        const runtime::RequiredSize required{
            size.width, size.height, "level " + std::to_string(level) + " of a " + size_text(width, height) + " texture must be",
            ""};
        runtime::Texture made = load_source(scene, texture, texture.level_sources[std::size_t(level - 1)],
                                            texture.level_source_at[std::size_t(level - 1)],
                                            "/levels/" + std::to_string(level), required);
        made.base_format = levels[0].base_format; // every level reads as level 0 does
        levels.push_back(std::move(made));
    }
    return levels;
}

std::map<std::string, runtime::Texture> load_scene_textures(const Scene& scene) {
    std::map<std::string, runtime::Texture> textures;
    for (const SceneTexture& texture : scene.textures) textures.emplace(texture.name, load_scene_texture(scene, texture));
    return textures;
}

std::map<std::string, std::vector<runtime::Texture>> load_scene_texture_chains(const Scene& scene) {
    std::map<std::string, std::vector<runtime::Texture>> textures;
    for (const SceneTexture& texture : scene.textures)
        textures.emplace(texture.name, load_scene_texture_levels(scene, texture));
    return textures;
}

} // namespace passplan::scene
