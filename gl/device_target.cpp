#include "gl/device_target.hpp"

#include "compiler/target.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <vector>

namespace passplan::gl {

std::optional<RoundingModel> rounding_model_of(const std::string& renderer) {
    if (renderer.find("llvmpipe") != std::string::npos) return RoundingModel::Llvmpipe;
    if (renderer.find("softpipe") != std::string::npos) return RoundingModel::Softpipe;
    return std::nullopt;
}

std::string device_target_json(const Device& device, const std::string& name) {
    const DeviceInfo& info = device.info();
    using json = nlohmann::ordered_json;
    json target;
    target["name"] = name;
    target["description"] = "Read from the GL device: " + info.renderer + ", " + info.version;
    target["texture_units"] = std::clamp(info.texture_units, 1, compiler::max_texture_units);

    // GL ES 1.1 has GL_COMBINE with DOT3 in its core; the crossbar is an extension.
    const bool crossbar = info.has("GL_OES_texture_env_crossbar");
    std::vector<std::string> sources{"TEXTURE", "CONSTANT", "PRIMARY_COLOR", "PREVIOUS"};
    if (crossbar) sources.push_back("TEXTURE_UNIT");
    target["combiner"] = {
        {"kind", crossbar ? "combine+crossbar" : "combine"},
        {"texenv_modes", {"REPLACE", "MODULATE", "DECAL", "BLEND", "ADD"}},
        {"rgb_functions", {"REPLACE", "MODULATE", "ADD", "ADD_SIGNED", "INTERPOLATE", "SUBTRACT", "DOT3_RGB", "DOT3_RGBA"}},
        {"alpha_functions", {"REPLACE", "MODULATE", "ADD", "ADD_SIGNED", "INTERPOLATE", "SUBTRACT"}},
        {"rgb_operands", {"SRC_COLOR", "ONE_MINUS_SRC_COLOR", "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"}},
        {"alpha_operands", {"SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"}},
        {"sources", sources},
        {"scales", {1, 2, 4}},
        {"constant_color_per_unit", true},
    };

    std::vector<std::string> equations{"FUNC_ADD"};
    if (info.has("GL_OES_blend_subtract")) {
        equations.push_back("FUNC_SUBTRACT");
        equations.push_back("FUNC_REVERSE_SUBTRACT");
    }
    if (info.has("GL_EXT_blend_minmax")) {
        equations.push_back("MIN");
        equations.push_back("MAX");
    }
    target["blend"] = {
        {"source_factors", {"ZERO", "ONE", "DST_COLOR", "ONE_MINUS_DST_COLOR", "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA",
                            "DST_ALPHA", "ONE_MINUS_DST_ALPHA", "SRC_ALPHA_SATURATE"}},
        {"destination_factors", {"ZERO", "ONE", "SRC_COLOR", "ONE_MINUS_SRC_COLOR", "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA",
                                 "DST_ALPHA", "ONE_MINUS_DST_ALPHA"}},
        {"equations", equations},
        {"separate_func", info.has("GL_OES_blend_func_separate")},
        {"separate_equation", info.has("GL_OES_blend_equation_separate")},
        {"constant_color", false},
    };

    // A framebuffer object of 8-bit RGBA needs OES_rgb8_rgba8, else rgb565 is what ES 1.1 has.
    const bool packed = info.has("GL_OES_packed_depth_stencil");
    target["framebuffer"] = {
        {"format", info.has("GL_OES_rgb8_rgba8") ? "rgba8888" : "rgb565"},
        {"depth_bits", info.has("GL_OES_depth24") || packed ? 24 : 16},
        {"stencil_bits", packed || info.has("GL_OES_stencil8") ? 8 : 0},
    };
    target["temporaries"] = {{"copy_to_texture", true}, {"render_to_texture", false}, {"max_temporaries", 8}};
    target["rounding"] = std::string(name_of(rounding_model_of(info.renderer).value_or(RoundingModel::Exact)));
    return target.dump(2) + "\n";
}

} // namespace passplan::gl
