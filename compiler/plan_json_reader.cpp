// Loading plans from JSON: the fields of each struct are those of its Fields<S> table, each
// checked where it is read; every error is an InputError that points at the offending value
// (or, for an unknown field, at its name).

#include "compiler/plan_json.hpp"

#include "compiler/base_format.hpp"

#include "support/input_file.hpp"
#include "support/json_document.hpp"
#include "support/json_object_reader.hpp"
#include "support/wording.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

namespace passplan::plan {
namespace {

using Json = nlohmann::json;

constexpr int max_texture_units = 32; // GL_TEXTURE0 .. GL_TEXTURE31

constexpr JsonWording plan_wording{};

// What messages call the objects of field `name` of S ("a texture stage").
template <class S> constexpr std::string_view what_of(std::string_view name) {
    return std::apply(
        [&](const auto&... field) {
            std::string_view what;
            ((field.name == name ? void(what = field.what) : void()), ...);
            return what;
        },
        Fields<S>::table);
}

// The fields a struct's object accepts: its table's, and a step's kind.
template <class S> std::vector<std::string> accepted_fields() {
    std::vector<std::string> names = field_names<S>();
    if constexpr (requires { Fields<S>::kind; }) names.insert(names.begin(), "kind");
    return names;
}

class PlanReader {
public:
    explicit PlanReader(const JsonDocument& document) : document_(document) {}

    Plan read() {
        const JsonObjectReader root(document_, plan_wording, document_.root(), "", "a plan", accepted_fields<Plan>());
        Plan plan;
        read_fields(root, plan, [&](std::string_view key) {
            if (key == "version") {
                check_version(root);
                return true;
            }
            if (key == "textures") {
                plan.textures = texture_list(root);
                return true;
            }
            if (key == "texture_formats") {
                plan.texture_formats = texture_formats(root, plan.textures);
                return true;
            }
            if (key != "steps") return false;
            framebuffer_ = plan.framebuffer;
            inputs_.insert(plan.textures.begin(), plan.textures.end());
            if (const Json* steps = root.find("steps")) {
                if (!steps->is_array()) root.fail("steps", "'steps' must be an array, not " + json_type_phrase(*steps));
                if (steps->size() > max_plan_steps)
                    root.fail("steps", "a plan has at most " + std::to_string(max_plan_steps) + " steps, not " +
                                           std::to_string(steps->size()));
                collect_temporaries(*steps);
                for (std::size_t i = 0; i < steps->size(); ++i)
                    plan.steps.push_back(step((*steps)[i], json_pointer_child(root.child("steps"), i)));
            }
            return true;
        });
        return plan;
    }

private:
    const JsonDocument& document_;
    PixelFormat framebuffer_ = PixelFormat::Rgba8888;
    std::set<std::string> inputs_;
    std::set<std::string> all_temporaries_; // written by any copy of the plan
    std::set<std::string> written_;         // written by a copy before the step being read
    int unit_count_ = 1;                    // texture units of the pass being read

    // --- fields by their tables ------------------------------------------------------------

    // Reads each field of S's table that `node` has into `object`, in the table's order;
    // `custom(key)` reads a field itself (and checks what needs the fields before it) and
    // says whether it did. An omitted field keeps the value of a default-constructed S.
    template <class S, class Custom> void read_fields(const JsonObjectReader& node, S& object, Custom custom) {
        auto read = [&](const auto& field) {
            const std::string key(field.name);
            if (custom(key)) return;
            if (const Json* value = node.find(key))
                read_value(node, *value, node.child(key), field, object.*field.member);
        };
        std::apply([&](const auto&... field) { (read(field), ...); }, Fields<S>::table);
    }

    template <class S> void read_fields(const JsonObjectReader& node, S& object) {
        read_fields(node, object, [](std::string_view) { return false; });
    }

    template <class S, class M, class T>
    void read_value(const JsonObjectReader& node, const Json& value, const std::string& pointer,
                    const Field<S, M>& field, T& out) {
        const std::string key(field.name);
        if constexpr (IsOptional<T>::value) {
            // Omitted or null: none.
            if (value.is_null()) return;
            typename T::value_type inner{};
            read_value(node, value, pointer, field, inner);
            out = inner;
        } else if constexpr (std::is_same_v<T, bool>) {
            if (!value.is_boolean())
                node.fail_at(pointer, "'" + key + "' must be true or false, not " + json_type_phrase(value));
            out = value.get<bool>();
        } else if constexpr (std::is_same_v<T, std::string>) {
            out = node.string_at(value, pointer, "'" + key + "' must be a string");
        } else if constexpr (std::is_floating_point_v<T>) {
            out = node.number_at(value, pointer, "'" + key + "'", field.lowest, field.highest);
        } else if constexpr (std::is_integral_v<T>) {
            out = T(node.integer_at(value, pointer, "'" + key + "'", std::int64_t(field.lowest),
                                    std::int64_t(field.highest)));
        } else if constexpr (std::is_same_v<T, PixelFormat>) {
            const std::string& text =
                node.string_at(value, pointer, "'" + key + "' must be the name of a pixel format");
            auto found = pixel_format_from_name(text);
            if (!found) {
                std::vector<std::string> names;
                for (const auto& entry : pixel_formats) names.emplace_back(entry.name);
                node.fail_at(pointer, node.unknown_name_message("framebuffer format", text, or_list(names)));
            }
            out = *found;
        } else if constexpr (std::is_enum_v<T>) {
            out = enum_value<T>(node, value, pointer, key);
        } else if constexpr (std::is_same_v<T, Rgba8>) {
            out = colour_value(node, value, pointer, key);
        } else if constexpr (requires { Fields<T>::table; }) {
            const JsonObjectReader object(document_, plan_wording, value, pointer, std::string(field.what),
                                          accepted_fields<T>());
            read_object(object, key, out);
        } else {
            // Lists (and the plan's texture_formats) are read by their struct's reader, which
            // checks their length and entries.
            static_assert(IsSequence<T>::value || std::is_same_v<T, std::map<std::string, TextureFormat>>,
                          "a plan field of a type the reader does not know");
        }
    }

    template <class Enum>
    Enum enum_value(const JsonValueReader& node, const Json& value, const std::string& pointer,
                    const std::string& key) const {
        if constexpr (std::is_same_v<Enum, CombineSource>) {
            // GL spells the crossbar source GL_TEXTUREk; plans keep the unit number apart.
            const std::string& text = node.string_at(value, pointer, "'" + key + "' must be the name of a " +
                                                                         enum_noun<Enum>);
            if (!enum_from_name<Enum>(text) && text.size() > 7 && text.compare(0, 7, "TEXTURE") == 0 &&
                std::all_of(text.begin() + 7, text.end(), [](char c) { return c >= '0' && c <= '9'; }))
                node.fail_at(pointer, node.unknown_name_message(enum_noun<Enum>, text, enum_names_list<Enum>()) +
                                          " (the crossbar source TEXTURE" + text.substr(7) +
                                          " is {\"source\": \"TEXTURE_UNIT\", \"unit\": " + text.substr(7) + "})");
        }
        return node.name_at<Enum>(value, pointer, "'" + key + "'", EnumNames<Enum>::table, enum_noun<Enum>);
    }

    Rgba8 colour_value(const JsonValueReader& node, const Json& value, const std::string& pointer,
                       const std::string& key) const {
        const std::string shape = "'" + key + "' must be [r, g, b, a] with 8-bit integers 0..255";
        if (!value.is_array()) node.fail_at(pointer, shape + ", not " + json_type_phrase(value));
        if (value.size() != 4) node.fail_at(pointer, shape + ", not an array of " + std::to_string(value.size()));
        Rgba8 colour{};
        for (std::size_t i = 0; i < 4; ++i) {
            std::string component_pointer = json_pointer_child(pointer, i);
            const Json& component = value[i];
            if (!component.is_number_integer())
                node.fail_at(component_pointer,
                             "colour components must be integers 0..255, not " + json_type_phrase(component));
            std::int64_t number = component.get<std::int64_t>();
            if (number < 0 || number > 255)
                node.fail_at(component_pointer,
                             "colour component " + std::to_string(number) + " is out of range 0..255");
            colour[i] = std::uint8_t(number);
        }
        return colour;
    }

    // --- objects that need no more than their fields ---------------------------------------

    template <class S> void read_object(const JsonObjectReader& node, const std::string&, S& object) {
        object = S{};
        read_fields(node, object);
    }

    // --- plan-level checks -----------------------------------------------------------------

    void check_version(const JsonObjectReader& root) const {
        const Json* version = root.find("version");
        if (!version)
            root.fail("missing field 'version' (this passplan reads plan version " + std::to_string(format_version) +
                      ")");
        if (!version->is_number_integer())
            root.fail("version", "'version' must be an integer (this passplan reads version " +
                                     std::to_string(format_version) + "), not " + json_type_phrase(*version));
        if (*version != format_version)
            root.fail("version", "plan version " + version->dump() + " is not supported; this passplan reads version " +
                                     std::to_string(format_version));
    }

    std::vector<std::string> texture_list(const JsonObjectReader& root) const {
        std::vector<std::string> names;
        const Json* list = root.find("textures");
        if (!list) return names;
        if (!list->is_array())
            root.fail("textures", "'textures' must be an array of input names, not " + json_type_phrase(*list));
        for (std::size_t i = 0; i < list->size(); ++i) {
            std::string pointer = json_pointer_child(root.child("textures"), i);
            std::string name = root.string_at((*list)[i], pointer, "texture names must be strings");
            if (name.empty()) root.fail_at(pointer, "texture names must not be empty");
            if (std::find(names.begin(), names.end(), name) != names.end())
                root.fail_at(pointer, "texture '" + name + "' is listed twice");
            names.push_back(name);
        }
        return names;
    }

    // {"C": "RGB", ...}: each name one of the plan's inputs, each value a base format.
    std::map<std::string, TextureFormat> texture_formats(const JsonObjectReader& root,
                                                         const std::vector<std::string>& textures) const {
        std::map<std::string, TextureFormat> formats;
        const Json* object = root.find("texture_formats");
        if (!object) return formats;
        if (!object->is_object())
            root.fail("texture_formats", "'texture_formats' must be an object of input names and base formats, not " +
                                             json_type_phrase(*object));
        const std::string pointer = root.child("texture_formats");
        for (auto it = object->begin(); it != object->end(); ++it) {
            const std::string entry = json_pointer_child(pointer, it.key());
            if (std::find(textures.begin(), textures.end(), it.key()) == textures.end())
                root.fail_at(entry, "'texture_formats' names '" + it.key() + "', which is not one of the plan's textures");
            formats[it.key()] = enum_value<TextureFormat>(root, it.value(), entry, it.key());
        }
        return formats;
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

    // --- steps -----------------------------------------------------------------------------

    Step step(const Json& value, const std::string& pointer) {
        const JsonValueReader values(document_, plan_wording);
        values.object_at(value, pointer, "a step");
        auto kind = value.find("kind");
        if (kind == value.end())
            values.fail_at(pointer, "missing field 'kind' in a step; expected pass, copy or clear");
        const std::string kind_pointer = json_pointer_child(pointer, "kind");
        const std::string& text = values.string_at(*kind, kind_pointer, "'kind' must be pass, copy or clear");
        if (text == Fields<Pass>::kind) return pass(step_object<Pass>(value, pointer, "a pass"));
        if (text == Fields<Copy>::kind) return copy(step_object<Copy>(value, pointer, "a copy"));
        if (text == Fields<Clear>::kind) return clear(step_object<Clear>(value, pointer, "a clear"));
        values.fail_at(kind_pointer, "unknown step kind '" + text + "'; expected pass, copy or clear");
    }

    template <class S> JsonObjectReader step_object(const Json& value, const std::string& pointer, const char* what) {
        return JsonObjectReader(document_, plan_wording, value, pointer, what, accepted_fields<S>());
    }

    Pass pass(const JsonObjectReader& node) {
        Pass pass;
        read_fields(node, pass, [&](std::string_view key) {
            if (key == "stages") {
                read_stages(node, pass);
                return true;
            }
            if (key != "color_mask") return false;
            if (const Json* mask = node.find("color_mask")) {
                if (!mask->is_array() || mask->size() != 4 ||
                    !std::all_of(mask->begin(), mask->end(), [](const Json& c) { return c.is_boolean(); }))
                    node.fail("color_mask", "'color_mask' must be [r, g, b, a] with true or false for each channel");
                for (std::size_t i = 0; i < 4; ++i) pass.color_mask[i] = (*mask)[i].get<bool>();
            }
            return true;
        });
        return pass;
    }

    void read_stages(const JsonObjectReader& node, Pass& pass) {
        const Json* stages = node.find("stages");
        if (!stages) return;
        const std::string pointer = node.child("stages");
        if (!stages->is_array()) node.fail_at(pointer, "'stages' must be an array, not " + json_type_phrase(*stages));
        if (stages->size() > max_texture_units)
            node.fail_at(pointer, "a pass has at most " + std::to_string(max_texture_units) + " texture units, not " +
                                      std::to_string(stages->size()));
        unit_count_ = int(stages->size());
        for (std::size_t i = 0; i < stages->size(); ++i) {
            const JsonObjectReader stage(document_, plan_wording, (*stages)[i], json_pointer_child(pointer, i),
                                         std::string(what_of<Pass>("stages")),
                                         accepted_fields<TextureStage>());
            pass.stages.emplace_back();
            read_object(stage, "stages", pass.stages.back());
        }
    }

    void read_object(const JsonObjectReader& node, const std::string&, TextureStage& stage) {
        read_fields(node, stage, [&](std::string_view key) {
            if (key != "texture") return false;
            stage.texture = node.string("texture", stage.texture);
            if (!stage.texture.empty()) check_texture_is_readable(stage.texture, node.child("texture"));
            return true;
        });
        if (stage.texture.empty()) check_reads_no_texture(stage, node);
    }

    // GL divides by end − start for LINEAR fog; the other modes never read them.
    void read_object(const JsonObjectReader& node, const std::string&, FogState& fog) {
        fog = FogState{};
        read_fields(node, fog);
        if (fog.mode == FogMode::Linear && fog.end == fog.start)
            node.fail(node.has("end") ? "end" : "start",
                      "LINEAR fog needs 'end' different from 'start' (f = (end - c)/(end - start)); both are " +
                          nlohmann::json(fog.end).dump());
    }

    void check_texture_is_readable(const std::string& texture, const std::string& pointer) const {
        if (inputs_.count(texture) || written_.count(texture)) return;
        const JsonValueReader values(document_, plan_wording);
        if (all_temporaries_.count(texture))
            values.fail_at(pointer, "temporary '" + texture + "' is read before a copy writes it");
        values.fail_at(pointer, "unknown texture '" + texture +
                                    "': it is neither listed in 'textures' nor written by an earlier copy");
    }

    // A stage without a texture can only combine its other sources.
    void check_reads_no_texture(const TextureStage& stage, const JsonObjectReader& node) const {
        if (stage.mode != TexEnvMode::Combine)
            node.fail("a stage in mode " + std::string(name_of(stage.mode)) +
                      " reads its texture, but this one names none in 'texture'");
        auto reads_texture = [](const Combiner& combiner) {
            int used = combine_argument_count(combiner.function);
            for (int i = 0; i < used; ++i)
                if (combiner.arguments[std::size_t(i)].source == CombineSource::Texture) return true;
            return false;
        };
        bool alpha_counts = stage.rgb.function != CombineFunction::Dot3Rgba;
        if (reads_texture(stage.rgb) || (alpha_counts && reads_texture(stage.alpha)))
            node.fail("this stage names no texture in 'texture', but its " +
                      std::string(reads_texture(stage.rgb) ? "rgb" : "alpha") + " combiner reads TEXTURE");
    }

    // `key` is "rgb" or "alpha": the alpha combiner has its own defaults and rules.
    void read_object(const JsonObjectReader& node, const std::string& key, Combiner& combiner) {
        const bool is_alpha = key == "alpha";
        combiner = is_alpha ? default_alpha_combiner() : Combiner{};
        read_fields(node, combiner, [&](std::string_view field) {
            if (field == "function") {
                combiner.function = node.has("function")
                                        ? enum_value<CombineFunction>(node, node.required("function"),
                                                                      node.child("function"), "function")
                                        : combiner.function;
                if (is_alpha && (combiner.function == CombineFunction::Dot3Rgb ||
                                 combiner.function == CombineFunction::Dot3Rgba))
                    node.fail("function", std::string(name_of(combiner.function)) +
                                              " is an rgb-only function; the alpha combiner takes REPLACE, "
                                              "MODULATE, ADD, ADD_SIGNED, INTERPOLATE or SUBTRACT");
                return true;
            }
            if (field == "arguments") {
                read_arguments(node, combiner, is_alpha);
                return true;
            }
            if (field != "scale") return false;
            if (const Json* scale = node.find("scale")) {
                if (!scale->is_number_integer() || (*scale != 1 && *scale != 2 && *scale != 4))
                    node.fail("scale", "'scale' must be 1, 2 or 4, not " +
                                           (scale->is_number() ? scale->dump() : json_type_phrase(*scale)));
                combiner.scale = scale->get<int>();
            }
            return true;
        });
    }

    void read_arguments(const JsonObjectReader& node, Combiner& combiner, bool is_alpha) {
        const Json* arguments = node.find("arguments");
        if (!arguments) return;
        const std::string pointer = node.child("arguments");
        if (!arguments->is_array() || arguments->empty() || arguments->size() > 3)
            node.fail_at(pointer, "'arguments' must be an array of 1 to 3 arguments (SRCn, OPERANDn), not " +
                                      (arguments->is_array() ? "an array of " + std::to_string(arguments->size())
                                                             : json_type_phrase(*arguments)));
        for (std::size_t i = 0; i < arguments->size(); ++i) {
            const JsonObjectReader argument(document_, plan_wording, (*arguments)[i], json_pointer_child(pointer, i),
                                            std::string(what_of<Combiner>("arguments")),
                                            accepted_fields<CombineArgument>());
            read_argument(argument, combiner.arguments[i], is_alpha && int(i) < combine_argument_count(combiner.function));
        }
    }

    // `read_as_alpha`: an argument the alpha combiner's function reads; GL accepts only alpha
    // operands there. Arguments the function does not read are kept but never reach GL.
    void read_argument(const JsonObjectReader& node, CombineArgument& argument, bool read_as_alpha) {
        read_fields(node, argument, [&](std::string_view key) {
            if (key != "unit") return false;
            argument.unit = 0;
            if (!node.has("unit")) return true;
            if (argument.source != CombineSource::TextureUnit)
                node.fail("unit", "'unit' belongs to source TEXTURE_UNIT (the crossbar), not " +
                                      std::string(name_of(argument.source)));
            std::int64_t number = node.integer("unit", 0, max_texture_units - 1);
            if (number >= unit_count_)
                node.fail("unit", "crossbar unit " + std::to_string(number) + " is out of range: this pass has " +
                                      (unit_count_ == 1 ? std::string("only unit 0")
                                                        : "units 0 to " + std::to_string(unit_count_ - 1)));
            argument.unit = int(number);
            return true;
        });
        if (read_as_alpha &&
            (argument.operand == CombineOperand::SrcColor || argument.operand == CombineOperand::OneMinusSrcColor))
            node.fail("operand", "the alpha combiner reads alpha only: 'operand' must be SRC_ALPHA or "
                                 "ONE_MINUS_SRC_ALPHA, not " +
                                     std::string(name_of(argument.operand)));
    }

    Copy copy(const JsonObjectReader& node) {
        Copy copy;
        read_fields(node, copy, [&](std::string_view key) {
            if (key == "temporary") {
                if (!node.has("temporary")) node.fail("missing field 'temporary' in a copy");
                copy.temporary = node.string("temporary");
                if (copy.temporary.empty()) node.fail("temporary", "'temporary' must name a texture");
                if (inputs_.count(copy.temporary))
                    node.fail("temporary", "temporary '" + copy.temporary +
                                               "' has the name of an input texture; copies may not overwrite inputs");
                return true;
            }
            if (key != "format") return false;
            if (node.has("format"))
                copy.format = enum_value<TextureFormat>(node, node.required("format"), node.child("format"), "format");
            check_copy_format(node, copy.format, node.has("format") ? node.child("format") : node.pointer());
            return true;
        });
        written_.insert(copy.temporary);
        return copy;
    }

    // A copy may drop components of the colour buffer but never add any (can_copy).
    void check_copy_format(const JsonValueReader& node, TextureFormat format, const std::string& pointer) const {
        if (can_copy(framebuffer_, format)) return;
        std::vector<std::string> names;
        for (TextureFormat legal : copy_formats(framebuffer_)) names.emplace_back(name_of(legal));
        node.fail_at(pointer, "a copy from the " + std::string(info(framebuffer_).name) + " framebuffer cannot make " +
                                  std::string(name_of(format)) +
                                  " (a copy may drop components, not add them); expected " + or_list(names));
    }

    Clear clear(const JsonObjectReader& node) {
        Clear clear;
        read_fields(node, clear);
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
