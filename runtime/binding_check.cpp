#include "runtime/binding_check.hpp"

#include "support/diagnostic.hpp"

namespace passplan::runtime {

std::optional<std::string> first_unbound_input(const Bindings& bindings, const std::vector<std::string>& texture_names,
                                               bool needs_primary_color, bool needs_fog_coordinate) {
    for (const std::string& name : texture_names)
        if (!bindings.textures.contains(name)) return name;
    if (needs_primary_color && !bindings.primary_color) return std::string(primary_color_name);
    if (needs_fog_coordinate && !bindings.fog_coordinate) return std::string(fog_coordinate_name);
    return std::nullopt;
}

std::string unbound_input_message(std::string_view name) {
    if (name == primary_color_name) return "no binding for the primary colour";
    if (name == fog_coordinate_name) return "no binding for the fog coordinate";
    return "no binding for texture '" + std::string(name) + "'";
}

void check_bindings_cover(const Bindings& bindings, const std::vector<std::string>& texture_names,
                          bool needs_primary_color, bool needs_fog_coordinate) {
    if (const auto name = first_unbound_input(bindings, texture_names, needs_primary_color, needs_fog_coordinate))
        throw InputError(unbound_input_message(*name));
}

TextureFormat planned_base_format(const plan::Plan& plan, const std::string& name, const Texture& bound) {
    const auto declared = plan.texture_formats.find(name);
    return declared == plan.texture_formats.end() ? bound.base_format : declared->second;
}

} // namespace passplan::runtime
