#include "compiler/target.hpp"

#include "compiler/builtin_targets.hpp"
#include "support/json_document.hpp"
#include "support/wording.hpp"

#include <initializer_list>

namespace passplan::compiler {

namespace {

constexpr std::pair<CombinerKind, std::string_view> combiner_kind_names[] = {
    {CombinerKind::TexEnv, "texenv"},
    {CombinerKind::Combine, "combine"},
    {CombinerKind::CombineCrossbar, "combine+crossbar"},
};

std::string type_description(const nlohmann::json& value) {
    switch (value.type()) {
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::number_float: return "a fractional number";
    default: return "a number";
    }
}

// The names a target file may use for each enum. COMBINE is a TEXTURE_ENV_MODE, but a
// target says whether it has GL_COMBINE through the combiner kind instead.
template <class Enum> std::string accepted_names() { return enum_names_list<Enum>(); }
template <> std::string accepted_names<TexEnvMode>() { return "REPLACE, MODULATE, DECAL, BLEND or ADD"; }

// One JSON object of the target file: reads its members by name, each error located at the
// offending value, and rejects members it does not know.
class Section {
public:
    Section(const JsonDocument& document, std::string pointer, std::string title,
            std::initializer_list<std::string_view> fields)
        : document_(document), pointer_(std::move(pointer)), title_(std::move(title)), fields_(fields),
          value_(pointer_.empty() ? document.root() : document.root().at(nlohmann::json::json_pointer(pointer_))) {
        if (!value_.is_object()) {
            if (pointer_.empty()) fail_value("a target file must be a JSON object, not " + type_description(value_));
            fail_value("'" + key_of(pointer_) + "' must be an object, not " + type_description(value_));
        }
        for (const auto& [key, member] : value_.items()) {
            if (std::find(fields_.begin(), fields_.end(), key) != fields_.end()) continue;
            std::vector<std::string> accepted(fields_.begin(), fields_.end());
            document_.fail(json_pointer_child(pointer_, key), "unknown field '" + key + "' in " + title_ +
                                                                 " (accepted: " + or_list(accepted) + ")");
        }
    }

    bool has(const std::string& key) const { return value_.contains(key); }
    std::string pointer(const std::string& key) const { return json_pointer_child(pointer_, key); }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const {
        document_.fail(pointer(key), message);
    }

    const nlohmann::json& required(const std::string& key) const {
        if (!has(key)) document_.fail(pointer_, "missing required field '" + key + "' in " + title_);
        return value_.at(key);
    }

    std::string string(const std::string& key) const {
        const auto& value = required(key);
        if (!value.is_string()) fail(key, "'" + key + "' must be a string, not " + type_description(value));
        return value.get<std::string>();
    }

    bool boolean(const std::string& key) const {
        const auto& value = required(key);
        if (!value.is_boolean()) fail(key, "'" + key + "' must be true or false, not " + type_description(value));
        return value.get<bool>();
    }

    int integer(const std::string& key, int lowest, int highest) const {
        return integer_at(pointer(key), required(key), "'" + key + "'", lowest, highest);
    }

    template <class Enum> Enum enumerator(const std::string& key) const {
        return enum_at<Enum>(pointer(key), required(key), "'" + key + "'");
    }

    // A list of distinct enum names; `allow_empty` is false for lists the target needs.
    template <class Enum> std::vector<Enum> enum_list(const std::string& key, bool allow_empty) const {
        const auto& list = array(key, allow_empty);
        std::vector<Enum> result;
        for (std::size_t i = 0; i < list.size(); ++i) {
            std::string where = json_pointer_child(pointer(key), i);
            Enum entry = enum_at<Enum>(where, list[i], "each entry of '" + key + "'");
            if (std::find(result.begin(), result.end(), entry) != result.end())
                document_.fail(where, "'" + std::string(name_of(entry)) + "' is listed twice in '" + key + "'");
            result.push_back(entry);
        }
        return result;
    }

    std::vector<int> integer_list(const std::string& key, int lowest, int highest) const {
        const auto& list = array(key, false);
        std::vector<int> result;
        for (std::size_t i = 0; i < list.size(); ++i) {
            std::string where = json_pointer_child(pointer(key), i);
            int entry = integer_at(where, list[i], "each entry of '" + key + "'", lowest, highest);
            if (std::find(result.begin(), result.end(), entry) != result.end())
                document_.fail(where, std::to_string(entry) + " is listed twice in '" + key + "'");
            result.push_back(entry);
        }
        return result;
    }

private:
    const JsonDocument& document_;
    std::string pointer_;
    std::string title_;
    std::vector<std::string_view> fields_;
    const nlohmann::json& value_;

    static std::string key_of(const std::string& pointer) { return pointer.substr(pointer.rfind('/') + 1); }

    [[noreturn]] void fail_value(const std::string& message) const { document_.fail(pointer_, message); }

    const nlohmann::json& array(const std::string& key, bool allow_empty) const {
        const auto& value = required(key);
        if (!value.is_array()) fail(key, "'" + key + "' must be an array, not " + type_description(value));
        if (!allow_empty && value.empty()) fail(key, "'" + key + "' must not be empty");
        return value;
    }

    int integer_at(const std::string& where, const nlohmann::json& value, const std::string& what, int lowest,
                   int highest) const {
        if (!value.is_number_integer())
            document_.fail(where, what + " must be an integer, not " + type_description(value));
        auto number = value.get<long long>();
        if (number < lowest || number > highest)
            document_.fail(where, what + " must be between " + std::to_string(lowest) + " and " +
                                      std::to_string(highest) + ", not " + std::to_string(number));
        return int(number);
    }

    template <class Enum>
    Enum enum_at(const std::string& where, const nlohmann::json& value, const std::string& what) const {
        if (!value.is_string()) document_.fail(where, what + " must be a string, not " + type_description(value));
        auto name = value.get<std::string>();
        auto entry = enum_from_name<Enum>(name);
        if (!entry)
            document_.fail(where, "unknown " + std::string(enum_noun<Enum>) + " '" + name +
                                      "' (accepted: " + accepted_names<Enum>() + ")");
        return *entry;
    }
};

CombinerKind read_combiner_kind(const Section& section) {
    std::string name = section.string("kind");
    for (const auto& [kind, kind_name] : combiner_kind_names)
        if (kind_name == name) return kind;
    section.fail("kind", "unknown combiner kind '" + name + "' (accepted: texenv, combine or combine+crossbar)");
}

// The index of `value` in `list` (which holds it).
template <class T> std::size_t index_of(const std::vector<T>& list, T value) {
    return std::size_t(std::find(list.begin(), list.end(), value) - list.begin());
}

CombinerCaps read_combiner(const JsonDocument& document) {
    Section section(document, "/combiner", "combiner",
                    {"kind", "texenv_modes", "rgb_functions", "alpha_functions", "rgb_operands",
                     "alpha_operands", "sources", "scales", "constant_color_per_unit"});
    CombinerCaps caps;
    caps.kind = read_combiner_kind(section);
    caps.texenv_modes = section.enum_list<TexEnvMode>("texenv_modes", caps.kind != CombinerKind::TexEnv);
    for (TexEnvMode mode : caps.texenv_modes)
        if (mode == TexEnvMode::Combine)
            document.fail(json_pointer_child(section.pointer("texenv_modes"), index_of(caps.texenv_modes, mode)),
                          "COMBINE is not a classic mode: give 'kind' \"combine\" instead");
    caps.constant_color_per_unit = section.boolean("constant_color_per_unit");

    if (caps.kind == CombinerKind::TexEnv) {
        for (const char* key : {"rgb_functions", "alpha_functions", "rgb_operands", "alpha_operands", "sources", "scales"})
            if (section.has(key))
                section.fail(key, "'" + std::string(key) + "' needs a GL_COMBINE combiner, but 'kind' is \"texenv\"");
        return caps;
    }

    caps.rgb_functions = section.enum_list<CombineFunction>("rgb_functions", false);
    caps.alpha_functions = section.enum_list<CombineFunction>("alpha_functions", false);
    for (CombineFunction function : caps.alpha_functions)
        if (function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba)
            document.fail(json_pointer_child(section.pointer("alpha_functions"), index_of(caps.alpha_functions, function)),
                          std::string(name_of(function)) + " is not an alpha function: DOT3 is a COMBINE_RGB function only");

    caps.rgb_operands = section.enum_list<CombineOperand>("rgb_operands", false);
    caps.alpha_operands = section.enum_list<CombineOperand>("alpha_operands", false);
    for (CombineOperand operand : caps.alpha_operands)
        if (operand == CombineOperand::SrcColor || operand == CombineOperand::OneMinusSrcColor)
            document.fail(json_pointer_child(section.pointer("alpha_operands"), index_of(caps.alpha_operands, operand)),
                          std::string(name_of(operand)) +
                              " is not an alpha operand (accepted: SRC_ALPHA or ONE_MINUS_SRC_ALPHA)");

    caps.sources = section.enum_list<CombineSource>("sources", false);
    bool lists_texture_unit = std::find(caps.sources.begin(), caps.sources.end(), CombineSource::TextureUnit) !=
                              caps.sources.end();
    if (lists_texture_unit && caps.kind != CombinerKind::CombineCrossbar)
        document.fail(json_pointer_child(section.pointer("sources"), index_of(caps.sources, CombineSource::TextureUnit)),
                      "TEXTURE_UNIT needs 'kind' \"combine+crossbar\"");
    if (!lists_texture_unit && caps.kind == CombinerKind::CombineCrossbar)
        section.fail("sources", "a \"combine+crossbar\" combiner must list TEXTURE_UNIT in 'sources'");

    caps.scales = section.integer_list("scales", 1, 4);
    for (std::size_t i = 0; i < caps.scales.size(); ++i)
        if (caps.scales[i] == 3)
            document.fail(json_pointer_child(section.pointer("scales"), i), "scale 3 is not one of 1, 2 or 4");
    return caps;
}

bool is_constant_factor(BlendFactor factor) {
    return factor == BlendFactor::ConstantColor || factor == BlendFactor::OneMinusConstantColor ||
           factor == BlendFactor::ConstantAlpha || factor == BlendFactor::OneMinusConstantAlpha;
}

BlendCaps read_blend(const JsonDocument& document) {
    Section section(document, "/blend", "blend",
                    {"source_factors", "destination_factors", "equations", "separate_func", "separate_equation",
                     "constant_color"});
    BlendCaps caps;
    caps.source_factors = section.enum_list<BlendFactor>("source_factors", false);
    caps.destination_factors = section.enum_list<BlendFactor>("destination_factors", false);
    caps.equations = section.enum_list<BlendEquation>("equations", false);
    caps.separate_func = section.boolean("separate_func");
    caps.separate_equation = section.boolean("separate_equation");
    caps.constant_color = section.boolean("constant_color");

    for (const char* key : {"source_factors", "destination_factors"}) {
        const auto& factors = std::string(key) == "source_factors" ? caps.source_factors : caps.destination_factors;
        for (std::size_t i = 0; i < factors.size(); ++i) {
            std::string where = json_pointer_child(section.pointer(key), i);
            if (is_constant_factor(factors[i]) && !caps.constant_color)
                document.fail(where, std::string(name_of(factors[i])) + " needs \"constant_color\": true");
            if (factors[i] == BlendFactor::SrcAlphaSaturate && &factors == &caps.destination_factors)
                document.fail(where, "SRC_ALPHA_SATURATE is a source factor only");
        }
    }
    return caps;
}

FramebufferCaps read_framebuffer(const JsonDocument& document) {
    Section section(document, "/framebuffer", "framebuffer",
                    {"format", "destination_alpha_bits", "depth_bits", "stencil_bits"});
    FramebufferCaps caps;
    std::string format_name = section.string("format");
    auto format = pixel_format_from_name(format_name);
    if (!format) {
        std::vector<std::string> names;
        for (const auto& entry : pixel_formats) names.emplace_back(entry.name);
        section.fail("format", "unknown framebuffer format '" + format_name + "' (accepted: " + or_list(names) + ")");
    }
    caps.format = *format;
    int stored_alpha_bits = info(caps.format).bits[3];
    caps.destination_alpha_bits = stored_alpha_bits;
    if (section.has("destination_alpha_bits")) {
        int bits = section.integer("destination_alpha_bits", 0, 32);
        if (bits != stored_alpha_bits)
            section.fail("destination_alpha_bits", "'destination_alpha_bits' is " + std::to_string(bits) + " but " +
                                                       format_name + " stores " + std::to_string(stored_alpha_bits) +
                                                       " alpha bits");
    }
    caps.depth_bits = section.has("depth_bits") ? section.integer("depth_bits", 0, 32) : 0;
    caps.stencil_bits = section.has("stencil_bits") ? section.integer("stencil_bits", 0, 8) : 0;
    return caps;
}

TemporaryCaps read_temporaries(const JsonDocument& document) {
    Section section(document, "/temporaries", "temporaries",
                    {"copy_to_texture", "render_to_texture", "max_temporaries"});
    TemporaryCaps caps;
    caps.copy_to_texture = section.boolean("copy_to_texture");
    caps.render_to_texture = section.boolean("render_to_texture");
    caps.max_temporaries = section.integer("max_temporaries", 0, 16);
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
    Section top(document, "", "the target",
                {"name", "description", "texture_units", "combiner", "blend", "framebuffer", "temporaries",
                 "rounding"});
    Target target;
    target.name = top.string("name");
    if (target.name.empty()) top.fail("name", "'name' must not be empty");
    target.description = top.has("description") ? top.string("description") : "";
    target.texture_units = top.integer("texture_units", 1, max_texture_units);
    top.required("combiner");
    target.combiner = read_combiner(document);
    top.required("blend");
    target.blend = read_blend(document);
    top.required("framebuffer");
    target.framebuffer = read_framebuffer(document);
    top.required("temporaries");
    target.temporaries = read_temporaries(document);
    target.rounding = top.has("rounding") ? top.enumerator<RoundingModel>("rounding") : RoundingModel::Exact;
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
