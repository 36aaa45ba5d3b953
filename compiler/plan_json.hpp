#pragma once
// Plans as versioned JSON, the contract that other tools read (docs/plan-format.md has every
// field, its type and default).
//
// The writer is canonical: every field is written, in a fixed order, absent optional values as
// null, so the same plan always gives the same bytes and files diff well. The loader is
// forgiving only where GL is: any field but "version" and a step's "kind" may be omitted and
// then takes the value of a default-constructed plan::Plan / Pass / ... (GL's initial state).
// Everything else that is wrong is an InputError located at the offending value: unknown or
// misspelt fields, wrong types, unknown GL names (the accepted ones are listed), out-of-range
// numbers, and plans that cannot run (a texture read before the copy that writes it, a
// crossbar unit outside the pass, a copy that needs alpha from a framebuffer without it).
//
// For every plan the loader accepts, load_plan(plan_to_json(p), ...) == p.

#include "compiler/plan.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

namespace passplan::plan {

// --- the fields of each struct, for the writer and the reader alike -----------------------
// Fields<S>::table lists the JSON members of S in the order they are written; the reader
// accepts exactly these (and a step's "kind"), so a field is listed here and nowhere else.

inline constexpr double unbounded = std::numeric_limits<double>::infinity();

// A member of S, written as `name`.
template <class S, class M> struct Field {
    std::string_view name;
    M S::*member;
    double lowest = -unbounded;          // numbers: the accepted range
    double highest = unbounded;
    std::string_view what = "";          // objects: what messages call them ("the blend state")
    bool (*written)(const S&) = nullptr; // a member written only when this holds
};

template <class S, class M>
constexpr Field<S, M> field(std::string_view name, M S::*member, double lowest = -unbounded,
                            double highest = unbounded) {
    return {name, member, lowest, highest, "", nullptr};
}

// A member that is an object, or a list or an optional of objects; `what` names one.
template <class S, class M>
constexpr Field<S, M> object_field(std::string_view name, M S::*member, std::string_view what) {
    return {name, member, -unbounded, unbounded, what, nullptr};
}

// A member written only when `written` holds (the reader accepts it always).
template <class S, class M>
constexpr Field<S, M> optional_field(std::string_view name, M S::*member, bool (*written)(const S&)) {
    return {name, member, -unbounded, unbounded, "", written};
}

// What the writer and the reader ask of a member's type: optional, or a sequence.
template <class T> struct IsOptional : std::false_type {};
template <class T> struct IsOptional<std::optional<T>> : std::true_type {};
template <class T> struct IsSequence : std::false_type {};
template <class T> struct IsSequence<std::vector<T>> : std::true_type {};
template <class T, std::size_t N> struct IsSequence<std::array<T, N>> : std::true_type {};

template <class S> struct Fields; // specialised below: static constexpr `table`, a tuple of Field

inline constexpr double max_int32 = 0x7FFFFFFF;
inline constexpr double max_uint32 = 0xFFFFFFFFu;
// Fog distances and densities are kept within float range with room for their products.
inline constexpr double max_fog_distance = 1e9;

template <> struct Fields<CombineArgument> {
    static constexpr auto table = std::tuple{
        field("source", &CombineArgument::source),
        Field<CombineArgument, int>{"unit", &CombineArgument::unit, 0, 31, "",
                                    [](const CombineArgument& argument) {
                                        return argument.source == CombineSource::TextureUnit;
                                    }},
        field("operand", &CombineArgument::operand)};
};

template <> struct Fields<Combiner> {
    static constexpr auto table =
        std::tuple{field("function", &Combiner::function),
                   object_field("arguments", &Combiner::arguments, "a combiner argument"),
                   field("scale", &Combiner::scale)};
};

template <> struct Fields<TextureStage> {
    static constexpr auto table = std::tuple{
        field("texture", &TextureStage::texture), field("mode", &TextureStage::mode),
        object_field("rgb", &TextureStage::rgb, "the rgb combiner"),
        object_field("alpha", &TextureStage::alpha, "the alpha combiner"), field("constant", &TextureStage::constant)};
};

template <> struct Fields<BlendState> {
    static constexpr auto table = std::tuple{
        field("enabled", &BlendState::enabled), field("source_rgb", &BlendState::source_rgb),
        field("destination_rgb", &BlendState::destination_rgb), field("source_alpha", &BlendState::source_alpha),
        field("destination_alpha", &BlendState::destination_alpha), field("equation_rgb", &BlendState::equation_rgb),
        field("equation_alpha", &BlendState::equation_alpha), field("constant", &BlendState::constant)};
};

template <> struct Fields<AlphaTest> {
    static constexpr auto table = std::tuple{field("enabled", &AlphaTest::enabled),
                                             field("function", &AlphaTest::function),
                                             field("reference", &AlphaTest::reference, 0, 255)};
};

template <> struct Fields<StencilState> {
    static constexpr auto table = std::tuple{
        field("enabled", &StencilState::enabled), field("function", &StencilState::function),
        field("reference", &StencilState::reference, 0, max_uint32),
        field("value_mask", &StencilState::value_mask, 0, max_uint32),
        field("write_mask", &StencilState::write_mask, 0, max_uint32), field("fail", &StencilState::fail),
        field("depth_fail", &StencilState::depth_fail), field("depth_pass", &StencilState::depth_pass)};
};

template <> struct Fields<DepthState> {
    static constexpr auto table = std::tuple{
        field("enabled", &DepthState::enabled), field("function", &DepthState::function),
        field("write", &DepthState::write), field("offset_factor", &DepthState::offset_factor),
        field("offset_units", &DepthState::offset_units), field("quad_depth", &DepthState::quad_depth, 0, 1)};
};

template <> struct Fields<Scissor> {
    static constexpr auto table = std::tuple{
        field("x", &Scissor::x, -max_int32, max_int32), field("y", &Scissor::y, -max_int32, max_int32),
        field("width", &Scissor::width, 0, max_int32), field("height", &Scissor::height, 0, max_int32)};
};

template <> struct Fields<FogState> {
    static constexpr auto table = std::tuple{
        field("mode", &FogState::mode), field("start", &FogState::start, -max_fog_distance, max_fog_distance),
        field("end", &FogState::end, -max_fog_distance, max_fog_distance),
        field("density", &FogState::density, 0, max_fog_distance), field("color", &FogState::color)};
};

template <> struct Fields<Pass> {
    static constexpr std::string_view kind = "pass";
    static constexpr auto table = std::tuple{
        field("result", &Pass::result), object_field("stages", &Pass::stages, "a texture stage"),
        field("primary_color", &Pass::primary_color), object_field("blend", &Pass::blend, "the blend state"),
        object_field("alpha_test", &Pass::alpha_test, "the alpha test"),
        object_field("stencil", &Pass::stencil, "the stencil state"),
        object_field("depth", &Pass::depth, "the depth state"),
        object_field("scissor", &Pass::scissor, "the scissor rectangle"),
        // Written only when on, so that plans without fog read as they always have.
        Field<Pass, std::optional<FogState>>{"fog", &Pass::fog, -unbounded, unbounded, "the fog state",
                                             [](const Pass& pass) { return pass.fog.has_value(); }},
        field("dither", &Pass::dither),
        field("logic_op", &Pass::logic_op), field("color_mask", &Pass::color_mask)};
};

template <> struct Fields<Copy> {
    static constexpr std::string_view kind = "copy";
    static constexpr auto table = std::tuple{field("result", &Copy::result), field("temporary", &Copy::temporary),
                                             field("format", &Copy::format)};
};

template <> struct Fields<Clear> {
    static constexpr std::string_view kind = "clear";
    static constexpr auto table = std::tuple{field("color", &Clear::color), field("depth", &Clear::depth, 0, 1),
                                             field("stencil", &Clear::stencil, 0, max_uint32)};
};

// Plans that bind every input RGBA leave texture_formats out.
inline bool has_texture_formats(const Plan& plan) { return !plan.texture_formats.empty(); }

template <> struct Fields<Plan> {
    static constexpr auto table = std::tuple{
        field("version", &Plan::version), field("target", &Plan::target), field("expression", &Plan::expression),
        field("framebuffer", &Plan::framebuffer), field("rounding", &Plan::rounding),
        field("depth_bits", &Plan::depth_bits, 0, 32), field("stencil_bits", &Plan::stencil_bits, 0, 32),
        field("textures", &Plan::textures), field("uses_primary_color", &Plan::uses_primary_color),
        optional_field("texture_formats", &Plan::texture_formats, &has_texture_formats),
        object_field("steps", &Plan::steps, "a step")};
};

// The names of S's fields, in order.
template <class S> std::vector<std::string> field_names() {
    return std::apply([](const auto&... field) { return std::vector<std::string>{std::string(field.name)...}; },
                      Fields<S>::table);
}

// Pretty-printed JSON, two-space indent, ending in a newline.
std::string plan_to_json(const Plan& plan);

// Parses and validates a plan; `where` names the text in diagnostics (usually its file name).
Plan load_plan(const std::string& text, const std::string& where);

// Reads `path` and loads it; diagnostics name `path`.
Plan load_plan_file(const std::string& path);

} // namespace passplan::plan
