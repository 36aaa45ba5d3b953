// Writing plans as canonical JSON. Reading them back is plan_json_reader.cpp.

#include "compiler/plan_json.hpp"

#include <nlohmann/json.hpp>

namespace passplan::plan {
namespace {

using Json = nlohmann::ordered_json; // keeps the field order we write

template <class Enum> Json name(Enum value) { return std::string(name_of(value)); }

Json colour(const Rgba8& value) { return Json::array({value[0], value[1], value[2], value[3]}); }

template <class T, class Write> Json optional(const std::optional<T>& value, Write write) {
    return value ? write(*value) : Json(nullptr);
}

Json argument_json(const CombineArgument& argument) {
    Json json;
    json["source"] = name(argument.source);
    if (argument.source == CombineSource::TextureUnit) json["unit"] = argument.unit;
    json["operand"] = name(argument.operand);
    return json;
}

Json combiner_json(const Combiner& combiner) {
    Json json;
    json["function"] = name(combiner.function);
    json["arguments"] = Json::array();
    for (const auto& argument : combiner.arguments) json["arguments"].push_back(argument_json(argument));
    json["scale"] = combiner.scale;
    return json;
}

Json stage_json(const TextureStage& stage) {
    Json json;
    json["texture"] = stage.texture;
    json["mode"] = name(stage.mode);
    json["rgb"] = combiner_json(stage.rgb);
    json["alpha"] = combiner_json(stage.alpha);
    json["constant"] = colour(stage.constant);
    return json;
}

Json blend_json(const BlendState& blend) {
    Json json;
    json["enabled"] = blend.enabled;
    json["source_rgb"] = name(blend.source_rgb);
    json["destination_rgb"] = name(blend.destination_rgb);
    json["source_alpha"] = name(blend.source_alpha);
    json["destination_alpha"] = name(blend.destination_alpha);
    json["equation_rgb"] = name(blend.equation_rgb);
    json["equation_alpha"] = name(blend.equation_alpha);
    json["constant"] = colour(blend.constant);
    return json;
}

Json alpha_test_json(const AlphaTest& test) {
    Json json;
    json["enabled"] = test.enabled;
    json["function"] = name(test.function);
    json["reference"] = test.reference;
    return json;
}

Json stencil_json(const StencilState& stencil) {
    Json json;
    json["enabled"] = stencil.enabled;
    json["function"] = name(stencil.function);
    json["reference"] = stencil.reference;
    json["value_mask"] = stencil.value_mask;
    json["write_mask"] = stencil.write_mask;
    json["fail"] = name(stencil.fail);
    json["depth_fail"] = name(stencil.depth_fail);
    json["depth_pass"] = name(stencil.depth_pass);
    return json;
}

Json depth_json(const DepthState& depth) {
    Json json;
    json["enabled"] = depth.enabled;
    json["function"] = name(depth.function);
    json["write"] = depth.write;
    json["offset_factor"] = depth.offset_factor;
    json["offset_units"] = depth.offset_units;
    json["quad_depth"] = depth.quad_depth;
    return json;
}

Json scissor_json(const Scissor& scissor) {
    Json json;
    json["x"] = scissor.x;
    json["y"] = scissor.y;
    json["width"] = scissor.width;
    json["height"] = scissor.height;
    return json;
}

Json step_json(const Pass& pass) {
    Json json;
    json["kind"] = "pass";
    json["result"] = pass.result;
    json["stages"] = Json::array();
    for (const auto& stage : pass.stages) json["stages"].push_back(stage_json(stage));
    json["primary_color"] = optional(pass.primary_color, colour);
    json["blend"] = blend_json(pass.blend);
    json["alpha_test"] = alpha_test_json(pass.alpha_test);
    json["stencil"] = stencil_json(pass.stencil);
    json["depth"] = depth_json(pass.depth);
    json["scissor"] = optional(pass.scissor, scissor_json);
    json["dither"] = pass.dither;
    json["logic_op"] = optional(pass.logic_op, [](LogicOp op) { return name(op); });
    json["color_mask"] = Json::array();
    for (bool channel : pass.color_mask) json["color_mask"].push_back(channel);
    return json;
}

Json step_json(const Copy& copy) {
    Json json;
    json["kind"] = "copy";
    json["result"] = copy.result;
    json["temporary"] = copy.temporary;
    json["format"] = name(copy.format);
    return json;
}

Json step_json(const Clear& clear) {
    Json json;
    json["kind"] = "clear";
    json["color"] = optional(clear.color, colour);
    json["depth"] = optional(clear.depth, [](double depth) { return Json(depth); });
    json["stencil"] = optional(clear.stencil, [](std::uint32_t stencil) { return Json(stencil); });
    return json;
}

Json plan_json(const Plan& plan) {
    Json json;
    json["version"] = plan.version;
    json["target"] = plan.target;
    json["expression"] = plan.expression;
    json["framebuffer"] = std::string(info(plan.framebuffer).name);
    json["rounding"] = name(plan.rounding);
    json["depth_bits"] = plan.depth_bits;
    json["stencil_bits"] = plan.stencil_bits;
    json["textures"] = plan.textures;
    json["uses_primary_color"] = plan.uses_primary_color;
    json["steps"] = Json::array();
    for (const auto& step : plan.steps)
        json["steps"].push_back(std::visit([](const auto& s) { return step_json(s); }, step));
    return json;
}

// --- pretty printing ----------------------------------------------------------------------
// nlohmann's own indentation puts every array element on a line of its own, which turns each
// colour into six lines. Here a container whose members are all scalars stays on one line
// when it fits; everything else is one member per line.

constexpr std::size_t line_width = 100;

std::string scalar_text(const Json& value) {
    // Invalid UTF-8 in a name is replaced rather than aborting the whole plan.
    return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool has_only_scalars(const Json& value) {
    for (const auto& member : value) {
        if (member.is_structured()) return false;
    }
    return true;
}

std::string one_line(const Json& value) {
    if (!value.is_structured()) return scalar_text(value);
    std::string text = value.is_object() ? "{" : "[";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) text += ", ";
        first = false;
        if (value.is_object()) text += scalar_text(Json(it.key())) + ": ";
        text += one_line(*it);
    }
    return text + (value.is_object() ? "}" : "]");
}

void write_value(std::string& out, const Json& value, std::size_t indent, std::size_t used) {
    if (!value.is_structured() || value.empty() ||
        (has_only_scalars(value) && used + one_line(value).size() + 1 <= line_width)) {
        out += one_line(value);
        return;
    }
    const std::string inner(indent + 2, ' ');
    out += value.is_object() ? "{\n" : "[\n";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) out += ",\n";
        first = false;
        out += inner;
        std::size_t line_start = out.size() - inner.size();
        if (value.is_object()) out += scalar_text(Json(it.key())) + ": ";
        write_value(out, *it, indent + 2, out.size() - line_start);
    }
    out += "\n" + std::string(indent, ' ') + (value.is_object() ? "}" : "]");
}

} // namespace

std::string plan_to_json(const Plan& plan) {
    std::string out;
    write_value(out, plan_json(plan), 0, 0);
    return out + "\n";
}

} // namespace passplan::plan
