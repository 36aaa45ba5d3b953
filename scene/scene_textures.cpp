#include "scene/scene_textures.hpp"

#include "runtime/image_io.hpp"
#include "runtime/procedural.hpp"
#include "support/diagnostic.hpp"

namespace passplan::scene {

namespace {

// Located at the texture's "source" in the scene file when the scene was read from one.
[[noreturn]] void fail(const Scene& scene, const SceneTexture& texture, const std::string& message) {
    if (texture.source_at.location) {
        Diagnostic located = texture.source_at;
        located.message += message;
        throw InputError(std::move(located));
    }
    throw InputError(Diagnostic{scene.path, std::nullopt, texture.json_pointer + ": " + message, ""});
}

} // namespace

runtime::Texture load_scene_texture(const Scene& scene, const SceneTexture& texture) {
    if (const auto* procedural = std::get_if<runtime::ProceduralTexture>(&texture.source)) {
        if (!texture.size) fail(scene, texture, "a procedural texture needs a size");
        runtime::Texture generated = runtime::generate_procedural(*procedural, texture.size->width, texture.size->height);
        generated.base_format = texture.base_format;
        return generated;
    }
    const std::string& path = std::get<runtime::ImageFile>(texture.source).path;
    runtime::Texture image;
    try {
        std::optional<runtime::RequiredSize> required;
        if (texture.size) required = runtime::RequiredSize{texture.size->width, texture.size->height, "'size' is", ""};
        image = runtime::read_image_file(path, required);
    } catch (const InputError& error) {
        fail(scene, texture, error.diagnostic().message);
    }
    if (!texture.base_format_from_file) image.base_format = texture.base_format;
    return image;
}

std::map<std::string, runtime::Texture> load_scene_textures(const Scene& scene) {
    std::map<std::string, runtime::Texture> textures;
    for (const SceneTexture& texture : scene.textures) textures.emplace(texture.name, load_scene_texture(scene, texture));
    return textures;
}

} // namespace passplan::scene
