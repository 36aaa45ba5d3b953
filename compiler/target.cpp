#include "compiler/target.hpp"

#include "compiler/builtin_targets.hpp"
#include "support/json_document.hpp"
#include "support/json_object_reader.hpp"
#include "support/wording.hpp"

#include <vector>

namespace passplan::compiler {

namespace {

constexpr std::pair<CombinerKind, std::string_view> combiner_kind_names[] = {
    {CombinerKind::TexEnv, "texenv"},
    {CombinerKind::Combine, "combine"},
    {CombinerKind::CombineCrossbar, "combine+crossbar"},
};

// Target files name enums in parentheses and say "missing required field", as
// docs/targets.md quotes them.
constexpr JsonWording target_wording{false, true, true, "missing required field"};

// The names a target file may use for each enum. COMBINE is a TEXTURE_ENV_MODE, but a
// target says whether it has GL_COMBINE through the combiner kind instead.
template <class Enum> std::string accepted_names() { return enum_names_list<Enum>(); }
template <> std::string accepted_names<TexEnvMode>() { return "REPLACE, MODULATE, DECAL, BLEND or ADD"; }

// One JSON object of the target file (the top level or a section named by its pointer).
JsonObjectReader section_at(const JsonDocument& document, const std::string& pointer, std::string title,
                            const std::vector<std::string>& fields) {
    const auto& value = pointer.empty() ? document.root() : document.root().at(nlohmann::json::json_pointer(pointer));
    if (!value.is_object()) {
        if (pointer.empty())
            document.fail(pointer, "a target file must be a JSON object, not " + json_type_phrase(value));
        document.fail(pointer, "'" + pointer.substr(pointer.rfind('/') + 1) + "' must be an object, not " +
                                   json_type_phrase(value));
    }
    return JsonObjectReader(document, target_wording, value, pointer, std::move(title), fields);
}

template <class Enum>
Enum enum_at(const JsonObjectReader& section, const nlohmann::json& value, const std::string& pointer,
             const std::string& what) {
    return section.name_at<Enum>(value, pointer, what, EnumNames<Enum>::table, enum_noun<Enum>, accepted_names<Enum>());
}

// A list of distinct enum names; `allow_empty` is false for lists the target needs.
template <class Enum>
std::vector<Enum> enum_list(const JsonObjectReader& section, const std::string& key, bool allow_empty) {
    const auto& list = section.array(key, allow_empty);
    std::vector<Enum> result;
    for (std::size_t i = 0; i < list.size(); ++i) {
        std::string where = json_pointer_child(section.child(key), i);
        Enum entry = enum_at<Enum>(section, list[i], where, "each entry of '" + key + "'");
        if (std::find(result.begin(), result.end(), entry) != result.end())
            section.fail_at(where, "'" + std::string(name_of(entry)) + "' is listed twice in '" + key + "'");
        result.push_back(entry);
    }
    return result;
}

std::vector<int> integer_list(const JsonObjectReader& section, const std::string& key, int lowest, int highest) {
    const auto& list = section.array(key, false);
    std::vector<int> result;
    for (std::size_t i = 0; i < list.size(); ++i) {
        std::string where = json_pointer_child(section.child(key), i);
        int entry = int(section.integer_at(list[i], where, "each entry of '" + key + "'", lowest, highest));
        if (std::find(result.begin(), result.end(), entry) != result.end())
            section.fail_at(where, std::to_string(entry) + " is listed twice in '" + key + "'");
        result.push_back(entry);
    }
    return result;
}


// The index of `value` in `list` (which holds it).
template <class T> std::size_t index_of(const std::vector<T>& list, T value) {
    return std::size_t(std::find(list.begin(), list.end(), value) - list.begin());
}

CombinerCaps read_combiner(const JsonDocument& document) {
    const JsonObjectReader section = section_at(document, "/combiner", "combiner",
        {"kind", "texenv_modes", "rgb_functions", "alpha_functions", "rgb_operands",
         "alpha_operands", "sources", "scales", "constant_color_per_unit"});
    CombinerCaps caps;
    caps.kind = section.name<CombinerKind>("kind", combiner_kind_names, "combiner kind");
    caps.texenv_modes = enum_list<TexEnvMode>(section, "texenv_modes", caps.kind != CombinerKind::TexEnv);
    for (TexEnvMode mode : caps.texenv_modes)
        if (mode == TexEnvMode::Combine)
            document.fail(json_pointer_child(section.child("texenv_modes"), index_of(caps.texenv_modes, mode)),
                          "COMBINE is not a classic mode: give 'kind' \"combine\" instead");
    caps.constant_color_per_unit = section.boolean("constant_color_per_unit");

    if (caps.kind == CombinerKind::TexEnv) {
        for (const char* key : {"rgb_functions", "alpha_functions", "rgb_operands", "alpha_operands", "sources", "scales"})
            if (section.has(key))
                section.fail(key, "'" + std::string(key) + "' needs a GL_COMBINE combiner, but 'kind' is \"texenv\"");
        return caps;
    }

    caps.rgb_functions = enum_list<CombineFunction>(section, "rgb_functions", false);
    caps.alpha_functions = enum_list<CombineFunction>(section, "alpha_functions", false);
    for (CombineFunction function : caps.alpha_functions)
        if (function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba)
            document.fail(json_pointer_child(section.child("alpha_functions"), index_of(caps.alpha_functions, function)),
                          std::string(name_of(function)) + " is not an alpha function: DOT3 is a COMBINE_RGB function only");

    caps.rgb_operands = enum_list<CombineOperand>(section, "rgb_operands", false);
    caps.alpha_operands = enum_list<CombineOperand>(section, "alpha_operands", false);
    for (CombineOperand operand : caps.alpha_operands)
        if (operand == CombineOperand::SrcColor || operand == CombineOperand::OneMinusSrcColor)
            document.fail(json_pointer_child(section.child("alpha_operands"), index_of(caps.alpha_operands, operand)),
                          std::string(name_of(operand)) +
                              " is not an alpha operand (accepted: SRC_ALPHA or ONE_MINUS_SRC_ALPHA)");

    caps.sources = enum_list<CombineSource>(section, "sources", false);
    bool lists_texture_unit = std::find(caps.sources.begin(), caps.sources.end(), CombineSource::TextureUnit) !=
                              caps.sources.end();
    if (lists_texture_unit && caps.kind != CombinerKind::CombineCrossbar)
        document.fail(json_pointer_child(section.child("sources"), index_of(caps.sources, CombineSource::TextureUnit)),
                      "TEXTURE_UNIT needs 'kind' \"combine+crossbar\"");
    if (!lists_texture_unit && caps.kind == CombinerKind::CombineCrossbar)
        section.fail("sources", "a \"combine+crossbar\" combiner must list TEXTURE_UNIT in 'sources'");

    caps.scales = integer_list(section, "scales", 1, 4);
    for (std::size_t i = 0; i < caps.scales.size(); ++i)
        if (caps.scales[i] == 3)
            document.fail(json_pointer_child(section.child("scales"), i), "scale 3 is not one of 1, 2 or 4");
    return caps;
}

// "pairs": [["SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"], ...], each factor one the section lists on
// its side, no pair twice.
std::vector<std::pair<BlendFactor, BlendFactor>> read_blend_pairs(const JsonObjectReader& section, const BlendCaps& caps) {
    const auto& list = section.array("pairs", false);
    std::vector<std::pair<BlendFactor, BlendFactor>> pairs;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = json_pointer_child(section.child("pairs"), i);
        if (!list[i].is_array())
            section.fail_at(where, "each entry of 'pairs' must be a list of two blend factors, [source, destination], not " +
                                       json_type_phrase(list[i]));
        if (list[i].size() != 2)
            section.fail_at(where, "each entry of 'pairs' must be two blend factors, [source, destination]; this one has " +
                                       std::to_string(list[i].size()));
        std::pair<BlendFactor, BlendFactor> pair;
        for (std::size_t side = 0; side < 2; ++side) {
            const std::string at = json_pointer_child(where, side);
            const BlendFactor factor = enum_at<BlendFactor>(section, list[i][side], at, side == 0 ? "a pair's source factor"
                                                                                               : "a pair's destination factor");
            const auto& listed = side == 0 ? caps.source_factors : caps.destination_factors;
            if (std::find(listed.begin(), listed.end(), factor) == listed.end())
                section.fail_at(at, std::string(name_of(factor)) + " is not listed in '" +
                                        (side == 0 ? "source_factors" : "destination_factors") + "'");
            (side == 0 ? pair.first : pair.second) = factor;
        }
        if (std::find(pairs.begin(), pairs.end(), pair) != pairs.end())
            section.fail_at(where, "the pair [" + std::string(name_of(pair.first)) + ", " + std::string(name_of(pair.second)) +
                                       "] is listed twice in 'pairs'");
        pairs.push_back(pair);
    }
    return pairs;
}

BlendCaps read_blend(const JsonDocument& document) {
    const JsonObjectReader section = section_at(document, "/blend", "blend",
        {"source_factors", "destination_factors", "equations", "separate_func", "separate_equation",
         "constant_color", "pairs"});
    BlendCaps caps;
    caps.source_factors = enum_list<BlendFactor>(section, "source_factors", false);
    caps.destination_factors = enum_list<BlendFactor>(section, "destination_factors", false);
    caps.equations = enum_list<BlendEquation>(section, "equations", false);
    caps.separate_func = section.boolean("separate_func");
    caps.separate_equation = section.boolean("separate_equation");
    caps.constant_color = section.boolean("constant_color");

    for (const char* key : {"source_factors", "destination_factors"}) {
        const auto& factors = std::string(key) == "source_factors" ? caps.source_factors : caps.destination_factors;
        for (std::size_t i = 0; i < factors.size(); ++i) {
            std::string where = json_pointer_child(section.child(key), i);
            if (is_constant_blend_factor(factors[i]) && !caps.constant_color)
                document.fail(where, std::string(name_of(factors[i])) + " needs \"constant_color\": true");
            if (factors[i] == BlendFactor::SrcAlphaSaturate && &factors == &caps.destination_factors)
                document.fail(where, "SRC_ALPHA_SATURATE is a source factor only");
        }
    }
    if (section.has("pairs")) caps.pairs = read_blend_pairs(section, caps);
    return caps;
}

FramebufferCaps read_framebuffer(const JsonDocument& document) {
    const JsonObjectReader section = section_at(document, "/framebuffer", "framebuffer",
        {"format", "destination_alpha_bits", "depth_bits", "stencil_bits"});
    FramebufferCaps caps;
    std::string format_name = section.string("format");
    auto format = pixel_format_from_name(format_name);
    if (!format) {
        std::vector<std::string> names;
        for (const auto& entry : pixel_formats) names.emplace_back(entry.name);
        section.fail("format", section.unknown_name_message("framebuffer format", format_name, or_list(names)));
    }
    caps.format = *format;
    int stored_alpha_bits = info(caps.format).bits[3];
    caps.destination_alpha_bits = stored_alpha_bits;
    if (section.has("destination_alpha_bits")) {
        int bits = int(section.integer("destination_alpha_bits", 0, 32));
        if (bits != stored_alpha_bits)
            section.fail("destination_alpha_bits", "'destination_alpha_bits' is " + std::to_string(bits) + " but " +
                                                       format_name + " stores " + std::to_string(stored_alpha_bits) +
                                                       " alpha bits");
    }
    caps.depth_bits = int(section.integer("depth_bits", 0, 0, 32));
    caps.stencil_bits = int(section.integer("stencil_bits", 0, 0, 8));
    return caps;
}

TemporaryCaps read_temporaries(const JsonDocument& document) {
    const JsonObjectReader section = section_at(document, "/temporaries", "temporaries",
        {"copy_to_texture", "render_to_texture", "max_temporaries"});
    TemporaryCaps caps;
    caps.copy_to_texture = section.boolean("copy_to_texture");
    caps.render_to_texture = section.boolean("render_to_texture");
    caps.max_temporaries = int(section.integer("max_temporaries", 0, 16));
    if (caps.max_temporaries > 0 && !caps.copy_to_texture && !caps.render_to_texture)
        section.fail("max_temporaries", "'max_temporaries' is " + std::to_string(caps.max_temporaries) +
                                            " but neither copy_to_texture nor render_to_texture is available");
    return caps;
}

} // namespace

std::string_view name_of(CombinerKind kind) {
    for (const auto& [entry, name] : combiner_kind_names)
        if (entry == kind) return name;
    return "?";
}

Target load_target(const JsonDocument& document) {
    const JsonObjectReader top = section_at(document, "", "the target",
        {"name", "description", "texture_units", "combiner", "blend", "framebuffer", "temporaries", "rounding"});
    Target target;
    target.name = top.string("name");
    if (target.name.empty()) top.fail("name", "'name' must not be empty");
    target.description = top.string("description", "");
    target.texture_units = int(top.integer("texture_units", 1, max_texture_units));
    top.required("combiner");
    target.combiner = read_combiner(document);
    top.required("blend");
    target.blend = read_blend(document);
    top.required("framebuffer");
    target.framebuffer = read_framebuffer(document);
    top.required("temporaries");
    target.temporaries = read_temporaries(document);
    target.rounding = top.name("rounding", RoundingModel::Exact,
                               JsonNames<RoundingModel>(EnumNames<RoundingModel>::table), enum_noun<RoundingModel>);
    return target;
}

Target load_target_file(const std::string& path) { return load_target(read_json_file(path)); }

std::vector<std::string> builtin_target_names() {
    std::vector<std::string> names;
    for (const auto& text : builtin_target_texts()) names.emplace_back(text.name);
    std::sort(names.begin(), names.end());
    return names;
}

Target builtin_target(std::string_view name) {
    for (const auto& text : builtin_target_texts())
        if (text.name == name)
            return load_target(JsonDocument(std::string(text.json), "compiler/targets/" + std::string(name) + ".json"));
    std::string list;
    for (const auto& known : builtin_target_names()) list += (list.empty() ? "" : ", ") + known;
    throw InputError("unknown target '" + std::string(name) + "' (built-in targets: " + list +
                     "; or give a file ending in .json)");
}

void use_framebuffer_format(Target& target, PixelFormat format) {
    target.framebuffer.format = format;
    target.framebuffer.destination_alpha_bits = info(format).bits[3];
}

Target resolve_target(std::string_view name_or_path) {
    if (name_or_path.ends_with(".json")) return load_target_file(std::string(name_or_path));
    return builtin_target(name_or_path);
}

} // namespace passplan::compiler
