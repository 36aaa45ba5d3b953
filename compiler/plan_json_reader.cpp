// Loading plans from JSON: every field is checked where it is read, and every error is an
// InputError that points at the offending value (or, for an unknown field, at its name).

#include "compiler/plan_json.hpp"

#include "compiler/base_format.hpp"

#include "support/input_file.hpp"
#include "support/json_document.hpp"
#include "support/wording.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <set>
#include <string_view>
#include <type_traits>

namespace passplan::plan {
namespace {

using Json = nlohmann::json;

constexpr int max_texture_units = 32; // GL_TEXTURE0 .. GL_TEXTURE31

std::string number_text(const Json& value) { return value.dump(); }

// An object being read: its value, its JSON pointer, and what it is called in messages.
struct Node {
    const Json& value;
    std::string pointer;
    std::string what; // "a pass", "the blend state", ...

    std::string child(const std::string& key) const { return json_pointer_child(pointer, key); }
    const Json* find(const std::string& key) const {
        auto found = value.find(key);
        return found == value.end() ? nullptr : &*found;
    }
};

class PlanReader {
public:
    explicit PlanReader(const JsonDocument& document) : document_(document) {}

    Plan read() {
        Node root = object(document_.root(), "", "a plan");
        check_fields(root, {"version", "target", "expression", "framebuffer", "rounding", "depth_bits",
                            "stencil_bits", "textures", "uses_primary_color", "steps"});
        Plan plan;
        const Json* version = root.find("version");
        if (!version)
            fail("", "missing field 'version' (this passplan reads plan version " +
                         std::to_string(format_version) + ")");
        if (!version->is_number_integer())
            fail(root.child("version"), "'version' must be an integer (this passplan reads version " +
                                            std::to_string(format_version) + "), not " + json_type_phrase(*version));
        if (*version != format_version)
            fail(root.child("version"), "plan version " + number_text(*version) +
                                            " is not supported; this passplan reads version " +
                                            std::to_string(format_version));
        plan.target = string_field(root, "target", plan.target);
        plan.expression = string_field(root, "expression", plan.expression);
        plan.framebuffer = framebuffer_field(root, plan.framebuffer);
        plan.rounding = enum_field(root, "rounding", plan.rounding);
        plan.depth_bits = integer_field(root, "depth_bits", plan.depth_bits, 0, 32);
        plan.stencil_bits = integer_field(root, "stencil_bits", plan.stencil_bits, 0, 32);
        plan.textures = texture_list(root);
        plan.uses_primary_color = bool_field(root, "uses_primary_color", plan.uses_primary_color);
        framebuffer_ = plan.framebuffer;
        inputs_.insert(plan.textures.begin(), plan.textures.end());
        if (const Json* steps = root.find("steps")) {
            expect_type(*steps, root.child("steps"), Json::value_t::array, "'steps' must be an array");
            collect_temporaries(*steps);
            for (std::size_t i = 0; i < steps->size(); ++i)
                plan.steps.push_back(step((*steps)[i], json_pointer_child(root.child("steps"), i)));
        }
        return plan;
    }

private:
    const JsonDocument& document_;
    PixelFormat framebuffer_ = PixelFormat::Rgba8888;
    std::set<std::string> inputs_;
    std::set<std::string> all_temporaries_; // written by any copy of the plan
    std::set<std::string> written_;         // written by a copy before the step being read

    // --- diagnostics ---------------------------------------------------------------------

    [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
        document_.fail(pointer, message);
    }

    [[noreturn]] void fail_at_member_name(const std::string& pointer, const std::string& message) const {
        throw InputError(make_diagnostic(document_.where(), document_.text(), document_.member_name_location(pointer),
                                         message));
    }

    std::string number_or_type(const Json& value) const {
        return value.is_number() ? number_text(value) : json_type_phrase(value);
    }

    // --- structure -----------------------------------------------------------------------

    void expect_type(const Json& value, const std::string& pointer, Json::value_t type,
                     const std::string& message) const {
        bool matches = value.type() == type ||
                       (type == Json::value_t::number_integer && value.is_number_integer());
        if (!matches) fail(pointer, message + ", not " + json_type_phrase(value));
    }

    Node object(const Json& value, const std::string& pointer, const std::string& what) const {
        if (!value.is_object()) fail(pointer, what + " must be a JSON object, not " + json_type_phrase(value));
        return Node{value, pointer, what};
    }

    Node member_object(const Node& parent, const std::string& key, const std::string& what) const {
        return object(parent.value.at(key), parent.child(key), what);
    }

    void check_fields(const Node& node, std::initializer_list<std::string_view> accepted) const {
        for (auto it = node.value.begin(); it != node.value.end(); ++it) {
            const std::string& key = it.key();
            if (std::find(accepted.begin(), accepted.end(), key) != accepted.end()) continue;
            std::string message = "unknown field '" + key + "' in " + node.what;
            std::string_view closest;
            std::size_t best = 3;
            for (std::string_view candidate : accepted) {
                std::size_t distance = edit_distance(key, candidate);
                if (distance < best) best = distance, closest = candidate;
            }
            if (!closest.empty()) {
                message += "; did you mean '" + std::string(closest) + "'?";
            } else {
                std::vector<std::string> names(accepted.begin(), accepted.end());
                message += "; expected " + or_list(names);
            }
            fail_at_member_name(node.child(key), message);
        }
    }

    // --- scalar fields (each returns `fallback` when the field is omitted) ----------------

    std::string string_field(const Node& node, const std::string& key, const std::string& fallback) const {
        const Json* value = node.find(key);
        if (!value) return fallback;
        expect_type(*value, node.child(key), Json::value_t::string, "'" + key + "' must be a string");
        return value->get<std::string>();
    }

    bool bool_field(const Node& node, const std::string& key, bool fallback) const {
        const Json* value = node.find(key);
        if (!value) return fallback;
        expect_type(*value, node.child(key), Json::value_t::boolean, "'" + key + "' must be true or false");
        return value->get<bool>();
    }

    std::int64_t integer_value(const Json& value, const std::string& pointer, const std::string& key,
                               std::int64_t low, std::int64_t high) const {
        expect_type(value, pointer, Json::value_t::number_integer, "'" + key + "' must be an integer");
        std::int64_t number = value.get<std::int64_t>();
        if (number < low || number > high)
            fail(pointer, "'" + key + "' must be between " + std::to_string(low) + " and " +
                              std::to_string(high) + ", not " + std::to_string(number));
        return number;
    }

    int integer_field(const Node& node, const std::string& key, int fallback, int low, int high) const {
        const Json* value = node.find(key);
        return value ? int(integer_value(*value, node.child(key), key, low, high)) : fallback;
    }

    std::uint32_t uint32_field(const Node& node, const std::string& key, std::uint32_t fallback) const {
        const Json* value = node.find(key);
        return value ? std::uint32_t(integer_value(*value, node.child(key), key, 0, 0xFFFFFFFFll)) : fallback;
    }

    // `unit_interval`: the value is a depth, which GL clamps to [0,1]; outside it is a mistake.
    double number_value(const Json& value, const std::string& pointer, const std::string& key,
                        bool unit_interval) const {
        if (!value.is_number()) fail(pointer, "'" + key + "' must be a number, not " + json_type_phrase(value));
        double number = value.get<double>();
        if (unit_interval && !(number >= 0.0 && number <= 1.0))
            fail(pointer, "'" + key + "' must be between 0 and 1, not " + number_text(value));
        return number;
    }

    double number_field(const Node& node, const std::string& key, double fallback, bool unit_interval = false) const {
        const Json* value = node.find(key);
        return value ? number_value(*value, node.child(key), key, unit_interval) : fallback;
    }

    template <class Enum> Enum enum_value(const Json& value, const std::string& pointer, const std::string& key) const {
        expect_type(value, pointer, Json::value_t::string,
                    "'" + key + "' must be the name of a " + enum_noun<Enum>);
        const std::string& text = value.get_ref<const std::string&>();
        if (auto found = enum_from_name<Enum>(text)) return *found;
        std::string message = std::string("unknown ") + enum_noun<Enum> + " '" + text + "'; expected " +
                              enum_names_list<Enum>();
        if constexpr (std::is_same_v<Enum, CombineSource>) {
            // GL spells the crossbar source GL_TEXTUREk; plans keep the unit number apart.
            if (text.size() > 7 && text.compare(0, 7, "TEXTURE") == 0 &&
                std::all_of(text.begin() + 7, text.end(), [](char c) { return c >= '0' && c <= '9'; }))
                message += " (the crossbar source TEXTURE" + text.substr(7) + " is {\"source\": \"TEXTURE_UNIT\", \"unit\": " +
                           text.substr(7) + "})";
        }
        fail(pointer, message);
    }

    template <class Enum> Enum enum_field(const Node& node, const std::string& key, Enum fallback) const {
        const Json* value = node.find(key);
        return value ? enum_value<Enum>(*value, node.child(key), key) : fallback;
    }

    PixelFormat framebuffer_field(const Node& node, PixelFormat fallback) const {
        const Json* value = node.find("framebuffer");
        if (!value) return fallback;
        expect_type(*value, node.child("framebuffer"), Json::value_t::string,
                    "'framebuffer' must be the name of a pixel format");
        const std::string& text = value->get_ref<const std::string&>();
        if (auto found = pixel_format_from_name(text)) return *found;
        std::vector<std::string> names;
        for (const auto& entry : pixel_formats) names.emplace_back(entry.name);
        fail(node.child("framebuffer"), "unknown framebuffer format '" + text + "'; expected " + or_list(names));
    }

    Rgba8 colour_value(const Json& value, const std::string& pointer, const std::string& key) const {
        const std::string shape = "'" + key + "' must be [r, g, b, a] with 8-bit integers 0..255";
        if (!value.is_array()) fail(pointer, shape + ", not " + json_type_phrase(value));
        if (value.size() != 4)
            fail(pointer, shape + ", not an array of " + std::to_string(value.size()));
        Rgba8 colour{};
        for (std::size_t i = 0; i < 4; ++i) {
            std::string component_pointer = json_pointer_child(pointer, i);
            const Json& component = value[i];
            if (!component.is_number_integer())
                fail(component_pointer, "colour components must be integers 0..255, not " + json_type_phrase(component));
            std::int64_t number = component.get<std::int64_t>();
            if (number < 0 || number > 255)
                fail(component_pointer, "colour component " + std::to_string(number) + " is out of range 0..255");
            colour[i] = std::uint8_t(number);
        }
        return colour;
    }

    Rgba8 colour_field(const Node& node, const std::string& key, const Rgba8& fallback) const {
        const Json* value = node.find(key);
        return value ? colour_value(*value, node.child(key), key) : fallback;
    }

    // An optional field: omitted or null gives nullopt.
    const Json* nullable(const Node& node, const std::string& key) const {
        const Json* value = node.find(key);
        return value && !value->is_null() ? value : nullptr;
    }

    // --- plan-level checks ---------------------------------------------------------------

    std::vector<std::string> texture_list(const Node& root) const {
        std::vector<std::string> names;
        const Json* list = root.find("textures");
        if (!list) return names;
        expect_type(*list, root.child("textures"), Json::value_t::array,
                    "'textures' must be an array of input names");
        for (std::size_t i = 0; i < list->size(); ++i) {
            std::string pointer = json_pointer_child(root.child("textures"), i);
            const Json& entry = (*list)[i];
            expect_type(entry, pointer, Json::value_t::string, "texture names must be strings");
            std::string name = entry.get<std::string>();
            if (name.empty()) fail(pointer, "texture names must not be empty");
            if (std::find(names.begin(), names.end(), name) != names.end())
                fail(pointer, "texture '" + name + "' is listed twice");
            names.push_back(name);
        }
        return names;
    }

    // Temporaries are known before the steps are read so that a read before the write can
    // be told apart from a name that no copy writes.
    void collect_temporaries(const Json& steps) {
        for (std::size_t i = 0; i < steps.size(); ++i) {
            const Json& step = steps[i];
            if (!step.is_object()) continue;
            auto kind = step.find("kind"), temporary = step.find("temporary");
            if (kind != step.end() && *kind == "copy" && temporary != step.end() && temporary->is_string())
                all_temporaries_.insert(temporary->get<std::string>());
        }
    }

    // --- steps ---------------------------------------------------------------------------

    Step step(const Json& value, const std::string& pointer) {
        Node node = object(value, pointer, "a step");
        const Json* kind = node.find("kind");
        if (!kind) fail(pointer, "missing field 'kind' in a step; expected pass, copy or clear");
        expect_type(*kind, node.child("kind"), Json::value_t::string, "'kind' must be pass, copy or clear");
        const std::string& text = kind->get_ref<const std::string&>();
        if (text == "pass") return pass(Node{value, pointer, "a pass"});
        if (text == "copy") return copy(Node{value, pointer, "a copy"});
        if (text == "clear") return clear(Node{value, pointer, "a clear"});
        fail(node.child("kind"), "unknown step kind '" + text + "'; expected pass, copy or clear");
    }

    Pass pass(const Node& node) {
        check_fields(node, {"kind", "result", "stages", "primary_color", "blend", "alpha_test", "stencil",
                            "depth", "scissor", "dither", "logic_op", "color_mask"});
        Pass pass;
        pass.result = string_field(node, "result", pass.result);
        if (const Json* stages = node.find("stages")) {
            std::string pointer = node.child("stages");
            expect_type(*stages, pointer, Json::value_t::array, "'stages' must be an array");
            if (stages->size() > max_texture_units)
                fail(pointer, "a pass has at most " + std::to_string(max_texture_units) +
                                  " texture units, not " + std::to_string(stages->size()));
            for (std::size_t i = 0; i < stages->size(); ++i)
                pass.stages.push_back(stage(object((*stages)[i], json_pointer_child(pointer, i), "a texture stage"),
                                            int(stages->size())));
        }
        if (const Json* colour = nullable(node, "primary_color"))
            pass.primary_color = colour_value(*colour, node.child("primary_color"), "primary_color");
        if (node.find("blend")) pass.blend = blend(member_object(node, "blend", "the blend state"));
        if (node.find("alpha_test")) pass.alpha_test = alpha_test(member_object(node, "alpha_test", "the alpha test"));
        if (node.find("stencil")) pass.stencil = stencil(member_object(node, "stencil", "the stencil state"));
        if (node.find("depth")) pass.depth = depth(member_object(node, "depth", "the depth state"));
        if (nullable(node, "scissor")) pass.scissor = scissor(member_object(node, "scissor", "the scissor rectangle"));
        pass.dither = bool_field(node, "dither", pass.dither);
        if (const Json* op = nullable(node, "logic_op"))
            pass.logic_op = enum_value<LogicOp>(*op, node.child("logic_op"), "logic_op");
        if (const Json* mask = node.find("color_mask")) {
            std::string pointer = node.child("color_mask");
            if (!mask->is_array() || mask->size() != 4 ||
                !std::all_of(mask->begin(), mask->end(), [](const Json& c) { return c.is_boolean(); }))
                fail(pointer, "'color_mask' must be [r, g, b, a] with true or false for each channel");
            for (std::size_t i = 0; i < 4; ++i) pass.color_mask[i] = (*mask)[i].get<bool>();
        }
        return pass;
    }

    TextureStage stage(const Node& node, int unit_count) const {
        check_fields(node, {"texture", "mode", "rgb", "alpha", "constant"});
        TextureStage stage;
        stage.texture = string_field(node, "texture", stage.texture);
        if (!stage.texture.empty()) check_texture_is_readable(stage.texture, node.child("texture"));
        stage.mode = enum_field(node, "mode", stage.mode);
        if (node.find("rgb")) stage.rgb = combiner(member_object(node, "rgb", "the rgb combiner"), false, unit_count);
        if (node.find("alpha"))
            stage.alpha = combiner(member_object(node, "alpha", "the alpha combiner"), true, unit_count);
        stage.constant = colour_field(node, "constant", stage.constant);
        if (stage.texture.empty()) check_reads_no_texture(stage, node);
        return stage;
    }

    void check_texture_is_readable(const std::string& texture, const std::string& pointer) const {
        if (inputs_.count(texture) || written_.count(texture)) return;
        if (all_temporaries_.count(texture))
            fail(pointer, "temporary '" + texture + "' is read before a copy writes it");
        fail(pointer, "unknown texture '" + texture +
                          "': it is neither listed in 'textures' nor written by an earlier copy");
    }

    // A stage without a texture can only combine its other sources.
    void check_reads_no_texture(const TextureStage& stage, const Node& node) const {
        if (stage.mode != TexEnvMode::Combine)
            fail(node.pointer, "a stage in mode " + std::string(name_of(stage.mode)) +
                                   " reads its texture, but this one names none in 'texture'");
        auto reads_texture = [](const Combiner& combiner) {
            int used = arguments_used(combiner.function);
            for (int i = 0; i < used; ++i)
                if (combiner.arguments[std::size_t(i)].source == CombineSource::Texture) return true;
            return false;
        };
        bool alpha_counts = stage.rgb.function != CombineFunction::Dot3Rgba;
        if (reads_texture(stage.rgb) || (alpha_counts && reads_texture(stage.alpha)))
            fail(node.pointer, "this stage names no texture in 'texture', but its " +
                                   std::string(reads_texture(stage.rgb) ? "rgb" : "alpha") +
                                   " combiner reads TEXTURE");
    }

    static int arguments_used(CombineFunction function) {
        switch (function) {
        case CombineFunction::Replace: return 1;
        case CombineFunction::Interpolate: return 3;
        default: return 2;
        }
    }

    Combiner combiner(const Node& node, bool is_alpha, int unit_count) const {
        check_fields(node, {"function", "arguments", "scale"});
        Combiner combiner = is_alpha ? default_alpha_combiner() : Combiner{};
        combiner.function = enum_field(node, "function", combiner.function);
        if (is_alpha && (combiner.function == CombineFunction::Dot3Rgb ||
                         combiner.function == CombineFunction::Dot3Rgba))
            fail(node.child("function"), std::string(name_of(combiner.function)) +
                                             " is an rgb-only function; the alpha combiner takes REPLACE, "
                                             "MODULATE, ADD, ADD_SIGNED, INTERPOLATE or SUBTRACT");
        if (const Json* arguments = node.find("arguments")) {
            std::string pointer = node.child("arguments");
            if (!arguments->is_array() || arguments->empty() || arguments->size() > 3)
                fail(pointer, "'arguments' must be an array of 1 to 3 arguments (SRCn, OPERANDn), not " +
                                  (arguments->is_array() ? "an array of " + std::to_string(arguments->size())
                                                         : json_type_phrase(*arguments)));
            for (std::size_t i = 0; i < arguments->size(); ++i)
                combiner.arguments[i] = argument(object((*arguments)[i], json_pointer_child(pointer, i),
                                                        "a combiner argument"),
                                                 combiner.arguments[i], is_alpha && int(i) < arguments_used(combiner.function),
                                                 unit_count);
        }
        if (const Json* scale = node.find("scale")) {
            std::string pointer = node.child("scale");
            if (!scale->is_number_integer() || (*scale != 1 && *scale != 2 && *scale != 4))
                fail(pointer, "'scale' must be 1, 2 or 4, not " + number_or_type(*scale));
            combiner.scale = scale->get<int>();
        }
        return combiner;
    }

    // `read_as_alpha`: an argument the alpha combiner's function reads; GL accepts only alpha
    // operands there. Arguments the function does not read are kept but never reach GL.
    CombineArgument argument(const Node& node, CombineArgument argument, bool read_as_alpha, int unit_count) const {
        check_fields(node, {"source", "unit", "operand"});
        argument.source = enum_field(node, "source", argument.source);
        if (const Json* unit = node.find("unit")) {
            if (argument.source != CombineSource::TextureUnit)
                fail(node.child("unit"), "'unit' belongs to source TEXTURE_UNIT (the crossbar), not " +
                                             std::string(name_of(argument.source)));
            std::int64_t number = integer_value(*unit, node.child("unit"), "unit", 0, max_texture_units - 1);
            if (number >= unit_count)
                fail(node.child("unit"), "crossbar unit " + std::to_string(number) +
                                             " is out of range: this pass has " +
                                             (unit_count == 1 ? std::string("only unit 0")
                                                              : "units 0 to " + std::to_string(unit_count - 1)));
            argument.unit = int(number);
        } else {
            argument.unit = 0;
        }
        argument.operand = enum_field(node, "operand", argument.operand);
        if (read_as_alpha && (argument.operand == CombineOperand::SrcColor ||
                         argument.operand == CombineOperand::OneMinusSrcColor))
            fail(node.child("operand"), "the alpha combiner reads alpha only: 'operand' must be SRC_ALPHA or "
                                        "ONE_MINUS_SRC_ALPHA, not " +
                                            std::string(name_of(argument.operand)));
        return argument;
    }

    BlendState blend(const Node& node) const {
        check_fields(node, {"enabled", "source_rgb", "destination_rgb", "source_alpha", "destination_alpha",
                            "equation_rgb", "equation_alpha", "constant"});
        BlendState blend;
        blend.enabled = bool_field(node, "enabled", blend.enabled);
        blend.source_rgb = enum_field(node, "source_rgb", blend.source_rgb);
        blend.destination_rgb = enum_field(node, "destination_rgb", blend.destination_rgb);
        blend.source_alpha = enum_field(node, "source_alpha", blend.source_alpha);
        blend.destination_alpha = enum_field(node, "destination_alpha", blend.destination_alpha);
        blend.equation_rgb = enum_field(node, "equation_rgb", blend.equation_rgb);
        blend.equation_alpha = enum_field(node, "equation_alpha", blend.equation_alpha);
        blend.constant = colour_field(node, "constant", blend.constant);
        return blend;
    }

    AlphaTest alpha_test(const Node& node) const {
        check_fields(node, {"enabled", "function", "reference"});
        AlphaTest test;
        test.enabled = bool_field(node, "enabled", test.enabled);
        test.function = enum_field(node, "function", test.function);
        test.reference = std::uint8_t(integer_field(node, "reference", test.reference, 0, 255));
        return test;
    }

    StencilState stencil(const Node& node) const {
        check_fields(node, {"enabled", "function", "reference", "value_mask", "write_mask", "fail", "depth_fail",
                            "depth_pass"});
        StencilState stencil;
        stencil.enabled = bool_field(node, "enabled", stencil.enabled);
        stencil.function = enum_field(node, "function", stencil.function);
        stencil.reference = uint32_field(node, "reference", stencil.reference);
        stencil.value_mask = uint32_field(node, "value_mask", stencil.value_mask);
        stencil.write_mask = uint32_field(node, "write_mask", stencil.write_mask);
        stencil.fail = enum_field(node, "fail", stencil.fail);
        stencil.depth_fail = enum_field(node, "depth_fail", stencil.depth_fail);
        stencil.depth_pass = enum_field(node, "depth_pass", stencil.depth_pass);
        return stencil;
    }

    DepthState depth(const Node& node) const {
        check_fields(node, {"enabled", "function", "write", "offset_factor", "offset_units", "quad_depth"});
        DepthState depth;
        depth.enabled = bool_field(node, "enabled", depth.enabled);
        depth.function = enum_field(node, "function", depth.function);
        depth.write = bool_field(node, "write", depth.write);
        depth.offset_factor = number_field(node, "offset_factor", depth.offset_factor);
        depth.offset_units = number_field(node, "offset_units", depth.offset_units);
        depth.quad_depth = number_field(node, "quad_depth", depth.quad_depth, true);
        return depth;
    }

    Scissor scissor(const Node& node) const {
        check_fields(node, {"x", "y", "width", "height"});
        constexpr int big = 0x7FFFFFFF;
        Scissor scissor;
        scissor.x = integer_field(node, "x", scissor.x, -big, big);
        scissor.y = integer_field(node, "y", scissor.y, -big, big);
        scissor.width = integer_field(node, "width", scissor.width, 0, big);
        scissor.height = integer_field(node, "height", scissor.height, 0, big);
        return scissor;
    }

    Copy copy(const Node& node) {
        check_fields(node, {"kind", "result", "temporary", "format"});
        Copy copy;
        copy.result = string_field(node, "result", copy.result);
        if (!node.find("temporary")) fail(node.pointer, "missing field 'temporary' in a copy");
        copy.temporary = string_field(node, "temporary", copy.temporary);
        if (copy.temporary.empty()) fail(node.child("temporary"), "'temporary' must name a texture");
        if (inputs_.count(copy.temporary))
            fail(node.child("temporary"), "temporary '" + copy.temporary +
                                              "' has the name of an input texture; copies may not overwrite inputs");
        copy.format = enum_field(node, "format", copy.format);
        check_copy_format(copy.format, node.find("format") ? node.child("format") : node.pointer);
        written_.insert(copy.temporary);
        return copy;
    }

    // A copy may drop components of the colour buffer but never add any (can_copy).
    void check_copy_format(TextureFormat format, const std::string& pointer) const {
        if (can_copy(framebuffer_, format)) return;
        std::vector<std::string> names;
        for (TextureFormat legal : copy_formats(framebuffer_)) names.emplace_back(name_of(legal));
        fail(pointer, "a copy from the " + std::string(info(framebuffer_).name) + " framebuffer cannot make " +
                          std::string(name_of(format)) + " (a copy may drop components, not add them); expected " +
                          or_list(names));
    }

    Clear clear(const Node& node) const {
        check_fields(node, {"kind", "color", "depth", "stencil"});
        Clear clear;
        if (const Json* colour = nullable(node, "color")) clear.color = colour_value(*colour, node.child("color"), "color");
        if (const Json* depth = nullable(node, "depth"))
            clear.depth = number_value(*depth, node.child("depth"), "depth", true);
        if (const Json* stencil = nullable(node, "stencil"))
            clear.stencil = std::uint32_t(integer_value(*stencil, node.child("stencil"), "stencil", 0, 0xFFFFFFFFll));
        return clear;
    }
};

} // namespace

Plan load_plan(const std::string& text, const std::string& where) {
    JsonDocument document(text, where);
    return PlanReader(document).read();
}

Plan load_plan_file(const std::string& path) { return load_plan(read_file(path), path); }

} // namespace passplan::plan
