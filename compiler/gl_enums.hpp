#pragma once
// The fixed-function state vocabulary shared by targets, plans, the runtime and the C
// emitter. Each enumerator carries its OpenGL (ES 1.1) enum value; names are the GL names
// without the GL_ prefix, which is also how plans and target files spell them.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace passplan {

enum class TexEnvMode : std::uint16_t {
    Replace = 0x1E01, Modulate = 0x2100, Decal = 0x2101, Blend = 0x0BE2, Add = 0x0104,
    Combine = 0x8570,
};

// GL_COMBINE functions (ES 1.1 Table 3.17). DOT3_RGBA exists for the RGB combiner only.
enum class CombineFunction : std::uint16_t {
    Replace = 0x1E01,     // a0
    Modulate = 0x2100,    // a0·a1
    Add = 0x0104,         // a0 + a1
    AddSigned = 0x8574,   // a0 + a1 − ½
    Interpolate = 0x8575, // a0·a2 + a1·(1 − a2)
    Subtract = 0x84E7,    // a0 − a1
    Dot3Rgb = 0x86AE,     // 4·Σ(a0−½)(a1−½) over r,g,b, written to r,g,b
    Dot3Rgba = 0x86AF,    // the same, written to r,g,b and a
};

// Where a combiner argument comes from (Tables 3.18–3.19). TextureUnit is the crossbar
// source TEXTUREk (OES_texture_env_crossbar); its unit number is kept beside it.
enum class CombineSource : std::uint16_t {
    Texture = 0x1702, Constant = 0x8576, PrimaryColor = 0x8577, Previous = 0x8578,
    TextureUnit = 0x84C0,
};

enum class CombineOperand : std::uint16_t {
    SrcColor = 0x0300, OneMinusSrcColor = 0x0301, SrcAlpha = 0x0302, OneMinusSrcAlpha = 0x0303,
};

enum class BlendFactor : std::uint16_t {
    Zero = 0x0000, One = 0x0001,
    SrcColor = 0x0300, OneMinusSrcColor = 0x0301, SrcAlpha = 0x0302, OneMinusSrcAlpha = 0x0303,
    DstAlpha = 0x0304, OneMinusDstAlpha = 0x0305, DstColor = 0x0306, OneMinusDstColor = 0x0307,
    SrcAlphaSaturate = 0x0308,
    ConstantColor = 0x8001, OneMinusConstantColor = 0x8002,
    ConstantAlpha = 0x8003, OneMinusConstantAlpha = 0x8004,
};

enum class BlendEquation : std::uint16_t {
    Add = 0x8006, Subtract = 0x800A, ReverseSubtract = 0x800B, Min = 0x8007, Max = 0x8008,
};

// How many of a combine function's arguments it reads: REPLACE one, INTERPOLATE three, the
// others two.
constexpr int combine_argument_count(CombineFunction function) {
    switch (function) {
    case CombineFunction::Replace: return 1;
    case CombineFunction::Interpolate: return 3;
    default: return 2;
    }
}

// The factors that read the constant blend colour (GL 1.4, ARB_imaging); GL ES 1.1 has none.
constexpr bool is_constant_blend_factor(BlendFactor factor) {
    return factor == BlendFactor::ConstantColor || factor == BlendFactor::OneMinusConstantColor ||
           factor == BlendFactor::ConstantAlpha || factor == BlendFactor::OneMinusConstantAlpha;
}

// Alpha, stencil and depth comparisons: the test passes when `incoming OP reference`
// (for stencil: `(ref & mask) OP (stored & mask)`).
enum class CompareFunction : std::uint16_t {
    Never = 0x0200, Less = 0x0201, Equal = 0x0202, Lequal = 0x0203,
    Greater = 0x0204, Notequal = 0x0205, Gequal = 0x0206, Always = 0x0207,
};

enum class StencilOp : std::uint16_t {
    Keep = 0x1E00, Zero = 0x0000, Replace = 0x1E01, Incr = 0x1E02, Decr = 0x1E03,
    Invert = 0x150A, IncrWrap = 0x8507, DecrWrap = 0x8508,
};

// Bit i of (op & 0xF) is the result for (s, d) = (1,1), (1,0), (0,1), (0,0) for i = 0..3.
enum class LogicOp : std::uint16_t {
    Clear = 0x1500, And = 0x1501, AndReverse = 0x1502, Copy = 0x1503,
    AndInverted = 0x1504, Noop = 0x1505, Xor = 0x1506, Or = 0x1507,
    Nor = 0x1508, Equiv = 0x1509, Invert = 0x150A, OrReverse = 0x150B,
    CopyInverted = 0x150C, OrInverted = 0x150D, Nand = 0x150E, Set = 0x150F,
};

// GL_FOG_MODE (ES 1.1 §3.8): the fog factor f of the fog coordinate c.
enum class FogMode : std::uint16_t {
    Linear = 0x2601, // (end − c)/(end − start)
    Exp = 0x0800,    // exp(−density·c)
    Exp2 = 0x0801,   // exp(−(density·c)²)
};

// Internal formats a copy to a temporary texture may use (Table 3.9).
enum class TextureFormat : std::uint16_t {
    Alpha = 0x1906, Rgb = 0x1907, Rgba = 0x1908, Luminance = 0x1909, LuminanceAlpha = 0x190A,
};

// How each fixed-function unit rounds (docs/precision.md has the formulas).
enum class RoundingModel : std::uint8_t { Exact, Llvmpipe, Truncate, Swrast, Softpipe };

// --- names ------------------------------------------------------------------------------

template <class Enum> struct EnumNames; // specialised below: static constexpr `table`

#define PASSPLAN_ENUM_NAMES(Enum, ...)                                                         \
    template <> struct EnumNames<Enum> {                                                       \
        static constexpr std::pair<Enum, std::string_view> table[] = {__VA_ARGS__};            \
    };

PASSPLAN_ENUM_NAMES(TexEnvMode, {TexEnvMode::Replace, "REPLACE"}, {TexEnvMode::Modulate, "MODULATE"},
                    {TexEnvMode::Decal, "DECAL"}, {TexEnvMode::Blend, "BLEND"}, {TexEnvMode::Add, "ADD"},
                    {TexEnvMode::Combine, "COMBINE"})
PASSPLAN_ENUM_NAMES(CombineFunction, {CombineFunction::Replace, "REPLACE"},
                    {CombineFunction::Modulate, "MODULATE"}, {CombineFunction::Add, "ADD"},
                    {CombineFunction::AddSigned, "ADD_SIGNED"},
                    {CombineFunction::Interpolate, "INTERPOLATE"},
                    {CombineFunction::Subtract, "SUBTRACT"}, {CombineFunction::Dot3Rgb, "DOT3_RGB"},
                    {CombineFunction::Dot3Rgba, "DOT3_RGBA"})
PASSPLAN_ENUM_NAMES(CombineSource, {CombineSource::Texture, "TEXTURE"},
                    {CombineSource::Constant, "CONSTANT"},
                    {CombineSource::PrimaryColor, "PRIMARY_COLOR"},
                    {CombineSource::Previous, "PREVIOUS"}, {CombineSource::TextureUnit, "TEXTURE_UNIT"})
PASSPLAN_ENUM_NAMES(CombineOperand, {CombineOperand::SrcColor, "SRC_COLOR"},
                    {CombineOperand::OneMinusSrcColor, "ONE_MINUS_SRC_COLOR"},
                    {CombineOperand::SrcAlpha, "SRC_ALPHA"},
                    {CombineOperand::OneMinusSrcAlpha, "ONE_MINUS_SRC_ALPHA"})
PASSPLAN_ENUM_NAMES(BlendFactor, {BlendFactor::Zero, "ZERO"}, {BlendFactor::One, "ONE"},
                    {BlendFactor::SrcColor, "SRC_COLOR"},
                    {BlendFactor::OneMinusSrcColor, "ONE_MINUS_SRC_COLOR"},
                    {BlendFactor::SrcAlpha, "SRC_ALPHA"},
                    {BlendFactor::OneMinusSrcAlpha, "ONE_MINUS_SRC_ALPHA"},
                    {BlendFactor::DstAlpha, "DST_ALPHA"},
                    {BlendFactor::OneMinusDstAlpha, "ONE_MINUS_DST_ALPHA"},
                    {BlendFactor::DstColor, "DST_COLOR"},
                    {BlendFactor::OneMinusDstColor, "ONE_MINUS_DST_COLOR"},
                    {BlendFactor::SrcAlphaSaturate, "SRC_ALPHA_SATURATE"},
                    {BlendFactor::ConstantColor, "CONSTANT_COLOR"},
                    {BlendFactor::OneMinusConstantColor, "ONE_MINUS_CONSTANT_COLOR"},
                    {BlendFactor::ConstantAlpha, "CONSTANT_ALPHA"},
                    {BlendFactor::OneMinusConstantAlpha, "ONE_MINUS_CONSTANT_ALPHA"})
PASSPLAN_ENUM_NAMES(BlendEquation, {BlendEquation::Add, "FUNC_ADD"},
                    {BlendEquation::Subtract, "FUNC_SUBTRACT"},
                    {BlendEquation::ReverseSubtract, "FUNC_REVERSE_SUBTRACT"},
                    {BlendEquation::Min, "MIN"}, {BlendEquation::Max, "MAX"})
PASSPLAN_ENUM_NAMES(CompareFunction, {CompareFunction::Never, "NEVER"}, {CompareFunction::Less, "LESS"},
                    {CompareFunction::Equal, "EQUAL"}, {CompareFunction::Lequal, "LEQUAL"},
                    {CompareFunction::Greater, "GREATER"}, {CompareFunction::Notequal, "NOTEQUAL"},
                    {CompareFunction::Gequal, "GEQUAL"}, {CompareFunction::Always, "ALWAYS"})
PASSPLAN_ENUM_NAMES(StencilOp, {StencilOp::Keep, "KEEP"}, {StencilOp::Zero, "ZERO"},
                    {StencilOp::Replace, "REPLACE"}, {StencilOp::Incr, "INCR"},
                    {StencilOp::Decr, "DECR"}, {StencilOp::Invert, "INVERT"},
                    {StencilOp::IncrWrap, "INCR_WRAP"}, {StencilOp::DecrWrap, "DECR_WRAP"})
PASSPLAN_ENUM_NAMES(LogicOp, {LogicOp::Clear, "CLEAR"}, {LogicOp::And, "AND"},
                    {LogicOp::AndReverse, "AND_REVERSE"}, {LogicOp::Copy, "COPY"},
                    {LogicOp::AndInverted, "AND_INVERTED"}, {LogicOp::Noop, "NOOP"},
                    {LogicOp::Xor, "XOR"}, {LogicOp::Or, "OR"}, {LogicOp::Nor, "NOR"},
                    {LogicOp::Equiv, "EQUIV"}, {LogicOp::Invert, "INVERT"},
                    {LogicOp::OrReverse, "OR_REVERSE"}, {LogicOp::CopyInverted, "COPY_INVERTED"},
                    {LogicOp::OrInverted, "OR_INVERTED"}, {LogicOp::Nand, "NAND"},
                    {LogicOp::Set, "SET"})
PASSPLAN_ENUM_NAMES(FogMode, {FogMode::Linear, "LINEAR"}, {FogMode::Exp, "EXP"}, {FogMode::Exp2, "EXP2"})
PASSPLAN_ENUM_NAMES(TextureFormat, {TextureFormat::Alpha, "ALPHA"}, {TextureFormat::Rgb, "RGB"},
                    {TextureFormat::Rgba, "RGBA"}, {TextureFormat::Luminance, "LUMINANCE"},
                    {TextureFormat::LuminanceAlpha, "LUMINANCE_ALPHA"})
PASSPLAN_ENUM_NAMES(RoundingModel, {RoundingModel::Exact, "exact"},
                    {RoundingModel::Llvmpipe, "llvmpipe"}, {RoundingModel::Truncate, "truncate"},
                    {RoundingModel::Swrast, "swrast"}, {RoundingModel::Softpipe, "softpipe"})
#undef PASSPLAN_ENUM_NAMES

template <class Enum> constexpr std::string_view name_of(Enum value) {
    for (const auto& [entry, name] : EnumNames<Enum>::table)
        if (entry == value) return name;
    return "?";
}

template <class Enum> constexpr std::optional<Enum> enum_from_name(std::string_view name) {
    for (const auto& [entry, entry_name] : EnumNames<Enum>::table)
        if (entry_name == name) return entry;
    return std::nullopt;
}

// "A, B or C": the accepted names, for diagnostics.
template <class Enum> std::string enum_names_list() {
    std::string list;
    constexpr auto count = std::size(EnumNames<Enum>::table);
    for (std::size_t i = 0; i < count; ++i) {
        if (i > 0) list += (i + 1 == count) ? " or " : ", ";
        list += EnumNames<Enum>::table[i].second;
    }
    return list;
}

// What each kind of GL name is called in diagnostics ("unknown blend factor 'X'").
template <class Enum> inline constexpr const char* enum_noun = "";
template <> inline constexpr const char* enum_noun<TexEnvMode> = "texture environment mode";
template <> inline constexpr const char* enum_noun<CombineFunction> = "combine function";
template <> inline constexpr const char* enum_noun<CombineSource> = "combine source";
template <> inline constexpr const char* enum_noun<CombineOperand> = "combine operand";
template <> inline constexpr const char* enum_noun<BlendFactor> = "blend factor";
template <> inline constexpr const char* enum_noun<BlendEquation> = "blend equation";
template <> inline constexpr const char* enum_noun<CompareFunction> = "comparison function";
template <> inline constexpr const char* enum_noun<StencilOp> = "stencil operation";
template <> inline constexpr const char* enum_noun<LogicOp> = "logic op";
template <> inline constexpr const char* enum_noun<FogMode> = "fog mode";
template <> inline constexpr const char* enum_noun<TextureFormat> = "texture format";
template <> inline constexpr const char* enum_noun<RoundingModel> = "rounding model";

} // namespace passplan
