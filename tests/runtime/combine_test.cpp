#include "runtime/combine.hpp"

#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace passplan::runtime {
namespace {

using plan::CombineArgument;
using plan::TextureStage;
using Color4 = std::array<int, 4>;

constexpr Color4 texel{200, 100, 50, 128};
constexpr Color4 previous{100, 150, 250, 64};
constexpr Color4 primary{7, 8, 9, 10};
constexpr Rgba8 environment{10, 20, 30, 40};

void fill(Lanes& lanes, const Color4& value) {
    for (int channel = 0; channel < 4; ++channel)
        for (int i = 0; i < span_capacity; ++i) lanes.channel[channel][i] = std::uint16_t(value[std::size_t(channel)]);
}

// Runs one unit over a span whose every lane holds the same inputs; returns lane 0 and
// checks that every lane agrees.
Color4 run_unit(TextureStage stage, std::optional<TextureFormat> base_format, RoundingModel model = RoundingModel::Exact,
              const Color4& texel_value = texel, const Color4& previous_value = previous) {
    stage.constant = environment;
    if (base_format) stage.texture = "T";
    auto span = std::make_unique<SpanState>();
    span->count = span_capacity;
    // The texture is sampled through the base-format mapping, as the executor does.
    Texture texture;
    texture.width = span_capacity;
    texture.height = 1;
    texture.base_format = base_format.value_or(TextureFormat::Rgba);
    texture.texels.assign(span_capacity, Rgba8{std::uint8_t(texel_value[0]), std::uint8_t(texel_value[1]),
                                               std::uint8_t(texel_value[2]), std::uint8_t(texel_value[3])});
    SampleContext sample{&texture, 0};
    sample_stage(texture.base_format)(*span, &sample);
    fill(span->previous, previous_value);
    fill(span->primary, primary);
    const UnitProgram program = resolve_unit(stage, 0, {base_format}, "pass 1, unit 0");
    unit_stage(model)(*span, &program);
    Color4 result;
    for (int channel = 0; channel < 4; ++channel) {
        result[std::size_t(channel)] = span->previous.channel[channel][0];
        for (int i = 1; i < span_capacity; ++i) EXPECT_EQ(span->previous.channel[channel][i], result[std::size_t(channel)]);
    }
    return result;
}

TextureStage classic(TexEnvMode mode) {
    TextureStage stage;
    stage.mode = mode;
    return stage;
}

TEST(Combine, ClassicModesFollowTable314) {
    EXPECT_EQ(run_unit(classic(TexEnvMode::Modulate), TextureFormat::Rgba), (Color4{78, 59, 49, 32}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Modulate), TextureFormat::Rgb), (Color4{78, 59, 49, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Modulate), TextureFormat::Alpha), (Color4{100, 150, 250, 32}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Modulate), TextureFormat::Luminance), (Color4{78, 118, 196, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Modulate), TextureFormat::LuminanceAlpha), (Color4{78, 118, 196, 32}));

    EXPECT_EQ(run_unit(classic(TexEnvMode::Replace), TextureFormat::Rgba), (Color4{200, 100, 50, 128}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Replace), TextureFormat::Rgb), (Color4{200, 100, 50, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Replace), TextureFormat::Alpha), (Color4{100, 150, 250, 128}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Replace), TextureFormat::Luminance), (Color4{200, 200, 200, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Replace), TextureFormat::LuminanceAlpha), (Color4{200, 200, 200, 128}));

    EXPECT_EQ(run_unit(classic(TexEnvMode::Decal), TextureFormat::Rgba), (Color4{150, 125, 150, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Decal), TextureFormat::Rgb), (Color4{200, 100, 50, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Decal), TextureFormat::Luminance), (Color4{100, 150, 250, 64})); // undefined: Cp, as Mesa

    EXPECT_EQ(run_unit(classic(TexEnvMode::Blend), TextureFormat::Rgba), (Color4{29, 99, 207, 32}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Blend), TextureFormat::Rgb), (Color4{29, 99, 207, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Blend), TextureFormat::Luminance), (Color4{29, 48, 77, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Blend), TextureFormat::Alpha), (Color4{100, 150, 250, 32}));

    EXPECT_EQ(run_unit(classic(TexEnvMode::Add), TextureFormat::Rgba), (Color4{255, 250, 255, 32}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Add), TextureFormat::Rgb), (Color4{255, 250, 255, 64}));
    EXPECT_EQ(run_unit(classic(TexEnvMode::Add), TextureFormat::Alpha), (Color4{100, 150, 250, 32}));
}

TEST(Combine, ClassicScalesHaveNoEffect) {
    TextureStage stage = classic(TexEnvMode::Modulate);
    stage.rgb.scale = 4;
    stage.alpha.scale = 4;
    EXPECT_EQ(run_unit(stage, TextureFormat::Rgba), (Color4{78, 59, 49, 32}));
    EXPECT_EQ(as_combine(stage, TextureFormat::Rgba).rgb.scale, 1);
}

TEST(Combine, AsCombineMapsLikeMesa) {
    const TextureStage decal = as_combine(classic(TexEnvMode::Decal), TextureFormat::Rgba);
    EXPECT_EQ(decal.mode, TexEnvMode::Combine);
    EXPECT_EQ(decal.rgb.function, CombineFunction::Interpolate);
    EXPECT_EQ(decal.rgb.arguments[2], (CombineArgument{CombineSource::Texture, 0, CombineOperand::SrcAlpha}));
    EXPECT_EQ(decal.alpha.function, CombineFunction::Replace);
    EXPECT_EQ(decal.alpha.arguments[0].source, CombineSource::Previous);
    const TextureStage blend = as_combine(classic(TexEnvMode::Blend), TextureFormat::LuminanceAlpha);
    EXPECT_EQ(blend.rgb.arguments[0].source, CombineSource::Constant);
    EXPECT_EQ(blend.alpha.function, CombineFunction::Modulate);
}

TextureStage combine(CombineFunction function, std::array<CombineArgument, 3> arguments, int scale = 1) {
    TextureStage stage;
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = function;
    stage.rgb.arguments = arguments;
    stage.rgb.scale = scale;
    stage.alpha.function = function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba
                               ? CombineFunction::Modulate
                               : function;
    for (std::size_t i = 0; i < 3; ++i) {
        stage.alpha.arguments[i] = arguments[i];
        const bool complement = arguments[i].operand == CombineOperand::OneMinusSrcColor ||
                                arguments[i].operand == CombineOperand::OneMinusSrcAlpha;
        stage.alpha.arguments[i].operand = complement ? CombineOperand::OneMinusSrcAlpha : CombineOperand::SrcAlpha;
    }
    stage.alpha.scale = scale;
    return stage;
}

constexpr CombineArgument T{CombineSource::Texture, 0, CombineOperand::SrcColor};
constexpr CombineArgument P{CombineSource::Previous, 0, CombineOperand::SrcColor};
constexpr CombineArgument K_alpha{CombineSource::Constant, 0, CombineOperand::SrcAlpha};

TEST(Combine, FunctionsScalesAndOperands) {
    using enum CombineFunction;
    const auto rgba = TextureFormat::Rgba;
    EXPECT_EQ(run_unit(combine(Modulate, {T, P, K_alpha}, 2), rgba), (Color4{157, 118, 98, 64}));
    EXPECT_EQ(run_unit(combine(Modulate, {T, P, K_alpha}, 4), rgba), (Color4{255, 235, 196, 129}));
    // a0 + a1 − 127.5, ties half up: 172.5 → 173, 122.5 → 123, 64.5 → 65.
    EXPECT_EQ(run_unit(combine(AddSigned, {T, P, K_alpha}), rgba), (Color4{173, 123, 173, 65}));
    EXPECT_EQ(run_unit(combine(AddSigned, {T, P, K_alpha}), rgba, RoundingModel::Truncate), (Color4{172, 122, 172, 64}));
    EXPECT_EQ(run_unit(combine(Subtract, {T, P, K_alpha}), rgba), (Color4{100, 0, 0, 64}));
    EXPECT_EQ(run_unit(combine(Subtract, {T, P, K_alpha}, 2), rgba), (Color4{200, 0, 0, 128}));
    EXPECT_EQ(run_unit(combine(Add, {T, P, K_alpha}), rgba), (Color4{255, 250, 255, 192}));
    EXPECT_EQ(run_unit(combine(Interpolate, {T, P, K_alpha}), rgba), (Color4{116, 142, 219, 74}));
    EXPECT_EQ(run_unit(combine(Replace, {T, P, K_alpha}, 2), rgba), (Color4{255, 200, 100, 255}));
    const CombineArgument one_minus_texture{CombineSource::Texture, 0, CombineOperand::OneMinusSrcColor};
    EXPECT_EQ(run_unit(combine(Replace, {one_minus_texture, P, K_alpha}), rgba), (Color4{55, 155, 205, 127}));
    const CombineArgument texture_alpha{CombineSource::Texture, 0, CombineOperand::SrcAlpha};
    EXPECT_EQ(run_unit(combine(Replace, {texture_alpha, P, K_alpha}), rgba), (Color4{128, 128, 128, 128}));
    const CombineArgument one_minus_texture_alpha{CombineSource::Texture, 0, CombineOperand::OneMinusSrcAlpha};
    EXPECT_EQ(run_unit(combine(Replace, {one_minus_texture_alpha, P, K_alpha}), rgba), (Color4{127, 127, 127, 127}));
    const CombineArgument primary_color{CombineSource::PrimaryColor, 0, CombineOperand::SrcColor};
    EXPECT_EQ(run_unit(combine(Replace, {primary_color, P, K_alpha}), rgba), (Color4{7, 8, 9, 10}));
    const CombineArgument constant{CombineSource::Constant, 0, CombineOperand::SrcColor};
    EXPECT_EQ(run_unit(combine(Replace, {constant, P, K_alpha}), rgba), (Color4{10, 20, 30, 40}));
}

TEST(Combine, Dot3) {
    using enum CombineFunction;
    const auto rgba = TextureFormat::Rgba;
    const Color4 normal{255, 128, 128, 9};
    const Color4 light{200, 128, 128, 99};
    // N = 255·145 + 1 + 1 = 36977; 36977/255 = 145.008 → 145.
    EXPECT_EQ(run_unit(combine(Dot3Rgb, {T, P, K_alpha}), rgba, RoundingModel::Exact, normal, light),
              (Color4{145, 145, 145, 3}));
    EXPECT_EQ(run_unit(combine(Dot3Rgba, {T, P, K_alpha}), rgba, RoundingModel::Exact, normal, light),
              (Color4{145, 145, 145, 145}));
    EXPECT_EQ(run_unit(combine(Dot3Rgba, {T, P, K_alpha}, 2), rgba, RoundingModel::Exact, normal, light),
              (Color4{255, 255, 255, 255}));
    EXPECT_EQ(run_unit(combine(Dot3Rgb, {T, P, K_alpha}), rgba), (Color4{0, 0, 0, 32})); // negative clamps to 0
}

TEST(Combine, StageWithoutTextureMayUseConstantAndPrevious) {
    TextureStage stage = combine(CombineFunction::Modulate, {P, CombineArgument{CombineSource::Constant, 0, CombineOperand::SrcColor}, K_alpha});
    stage.alpha.arguments[0].source = CombineSource::Previous;
    stage.alpha.arguments[1].source = CombineSource::Constant;
    EXPECT_EQ(run_unit(stage, std::nullopt), (Color4{4, 12, 29, 10})); // 100·10/255 = 3.9, 150·20/255 = 11.8, …
}

TEST(Combine, CrossbarReadsAnotherUnitsTexel) {
    auto span = std::make_unique<SpanState>();
    span->count = 1;
    for (int channel = 0; channel < 4; ++channel) {
        span->texel[0].channel[channel][0] = std::uint16_t(10 * (channel + 1));
        span->texel[1].channel[channel][0] = 255;
        span->previous.channel[channel][0] = 0;
    }
    TextureStage stage = combine(CombineFunction::Replace, {CombineArgument{CombineSource::TextureUnit, 0, CombineOperand::SrcColor}, P, K_alpha});
    const UnitProgram program =
        resolve_unit(stage, 1, {TextureFormat::Rgba, TextureFormat::Rgba}, "pass 1, unit 1");
    unit_stage(RoundingModel::Exact)(*span, &program);
    EXPECT_EQ(span->previous.channel[0][0], 10);
    EXPECT_EQ(span->previous.channel[2][0], 30);
    EXPECT_EQ(span->previous.channel[3][0], 40);
}

std::string resolve_error(const TextureStage& stage, std::vector<std::optional<TextureFormat>> base_formats, int unit = 0) {
    try {
        (void)resolve_unit(stage, unit, base_formats, "pass 2, unit " + std::to_string(unit));
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "no error";
}

TEST(Combine, InvalidStagesAreInputErrors) {
    using enum CombineFunction;
    EXPECT_EQ(resolve_error(combine(Modulate, {T, P, K_alpha}), {std::nullopt}),
              "pass 2, unit 0: reads TEXTURE but the stage names no texture");
    EXPECT_EQ(resolve_error(classic(TexEnvMode::Modulate), {std::nullopt}),
              "pass 2, unit 0: TEXTURE_ENV_MODE MODULATE needs a texture but the stage names none");
    EXPECT_EQ(resolve_error(combine(Replace, {CombineArgument{CombineSource::TextureUnit, 3, CombineOperand::SrcColor}, P, K_alpha}),
                            {TextureFormat::Rgba}),
              "pass 2, unit 0: reads TEXTURE3 but that unit has no texture");
    EXPECT_EQ(resolve_error(combine(Replace, {CombineArgument{CombineSource::TextureUnit, 0, CombineOperand::SrcColor}, P, K_alpha}),
                            {std::nullopt, TextureFormat::Rgba}, 1),
              "pass 2, unit 1: reads TEXTURE0 but that unit has no texture");
    TextureStage color_operand = combine(Replace, {T, P, K_alpha});
    color_operand.alpha.arguments[0].operand = CombineOperand::SrcColor;
    EXPECT_EQ(resolve_error(color_operand, {TextureFormat::Rgba}),
              "pass 2, unit 0: alpha operand 0 is SRC_COLOR, not SRC_ALPHA or ONE_MINUS_SRC_ALPHA");
    TextureStage dot3_alpha = combine(Replace, {T, P, K_alpha});
    dot3_alpha.alpha.function = Dot3Rgb;
    EXPECT_EQ(resolve_error(dot3_alpha, {TextureFormat::Rgba}), "pass 2, unit 0: DOT3_RGB is not an alpha function");
    EXPECT_EQ(resolve_error(combine(Replace, {T, P, K_alpha}, 3), {TextureFormat::Rgba}),
              "pass 2, unit 0: RGB scale 3 is not 1, 2 or 4");
    // Arguments a function does not read are not checked.
    EXPECT_EQ(resolve_error(combine(Replace, {P, T, K_alpha}), {std::nullopt}), "no error");
}

TEST(Combine, ArgumentCounts) {
    EXPECT_EQ(argument_count(CombineFunction::Replace), 1);
    EXPECT_EQ(argument_count(CombineFunction::Dot3Rgba), 2);
    EXPECT_EQ(argument_count(CombineFunction::Interpolate), 3);
}

TEST(Combine, PrimaryColourBecomesUnitZerosPrevious) {
    auto span = std::make_unique<SpanState>();
    span->count = 3;
    PrimaryContext constant_primary;
    constant_primary.constant = {1, 2, 3, 4};
    load_primary(*span, &constant_primary);
    EXPECT_EQ(span->previous.channel[3][2], 4);
    Texture image;
    image.width = 3;
    image.height = 2;
    image.texels = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {9, 9, 9, 9}, {10, 11, 12, 13}, {9, 9, 9, 9}};
    PrimaryContext image_primary;
    image_primary.image = &image;
    span->row = 1;
    load_primary(*span, &image_primary);
    EXPECT_EQ(span->primary.channel[0][1], 10);
    EXPECT_EQ(span->previous.channel[3][1], 13);
}

} // namespace
} // namespace passplan::runtime
