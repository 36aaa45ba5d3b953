#include "compiler/target.hpp"

#include "compiler/builtin_targets.hpp"
#include "support/input_file.hpp"
#include "support/json_document.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace passplan::compiler {
namespace {

const std::string golden_dir = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/targets";

// Loads a target from text; "" when it loads, else the rendered diagnostic.
std::string load_error(const std::string& text, const std::string& where = "t.json") {
    try {
        load_target(JsonDocument(text, where));
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

// Every bad file in tests/golden/targets/ gives exactly the diagnostic in its .expected file.
TEST(TargetFile, EveryBadFileGivesItsGoldenDiagnostic) {
    int cases = 0;
    for (const auto& entry : std::filesystem::directory_iterator(golden_dir)) {
        if (entry.path().extension() != ".json") continue;
        std::string name = entry.path().filename().string();
        std::string expected_path = entry.path().parent_path() / (entry.path().stem().string() + ".expected");
        ASSERT_TRUE(std::filesystem::exists(expected_path)) << expected_path;
        EXPECT_EQ(load_error(read_file(entry.path().string()), name), read_file(expected_path)) << name;
        ++cases;
    }
    EXPECT_EQ(cases, 43);
}

TEST(TargetFile, BlendPairsLimitTheFactorsToFixedPresets) {
    const Target target = load_target_file(golden_dir + "/good/presets.json");
    using F = BlendFactor;
    EXPECT_EQ(target.blend.pairs, (std::vector<std::pair<F, F>>{{F::One, F::Zero},
                                                                {F::SrcAlpha, F::OneMinusSrcAlpha},
                                                                {F::SrcAlpha, F::One},
                                                                {F::DstColor, F::Zero},
                                                                {F::DstColor, F::SrcColor}}));
    const BlendEquation add = BlendEquation::Add;
    EXPECT_TRUE(target.allows_blend(F::SrcAlpha, F::One, add));
    EXPECT_TRUE(target.allows_blend(F::DstColor, F::SrcColor, add));
    // Both factors are listed, but not as a pair: no ONE, ONE.
    EXPECT_TRUE(target.has_source_factor(F::One) && target.has_destination_factor(F::One));
    EXPECT_FALSE(target.allows_blend(F::One, F::One, add));
    EXPECT_FALSE(target.allows_blend(F::SrcAlpha, F::Zero, add));
    EXPECT_FALSE(target.allows_blend(F::SrcAlpha, F::One, BlendEquation::Subtract));
    // Without pairs, every listed source goes with every listed destination.
    EXPECT_TRUE(builtin_target("gles11").allows_blend(F::One, F::One, add));
    EXPECT_TRUE(builtin_target("gles11").blend.pairs.empty());
}

TEST(TargetFile, ASmallValidFileLoadsEveryField) {
    Target target = load_target_file(golden_dir + "/good/small.json");
    EXPECT_EQ(target.name, "small");
    EXPECT_EQ(target.description, "");
    EXPECT_EQ(target.texture_units, 2);
    EXPECT_EQ(target.combiner.kind, CombinerKind::Combine);
    EXPECT_EQ(target.combiner.texenv_modes, (std::vector{TexEnvMode::Replace, TexEnvMode::Modulate}));
    EXPECT_EQ(target.combiner.rgb_functions,
              (std::vector{CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Dot3Rgb}));
    EXPECT_EQ(target.combiner.alpha_functions, (std::vector{CombineFunction::Replace, CombineFunction::Modulate}));
    EXPECT_EQ(target.combiner.rgb_operands, (std::vector{CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor}));
    EXPECT_EQ(target.combiner.alpha_operands, (std::vector{CombineOperand::SrcAlpha}));
    EXPECT_EQ(target.combiner.sources, (std::vector{CombineSource::Texture, CombineSource::Previous}));
    EXPECT_EQ(target.combiner.scales, (std::vector{1, 2}));
    EXPECT_TRUE(target.combiner.constant_color_per_unit);
    EXPECT_EQ(target.blend.source_factors, (std::vector{BlendFactor::Zero, BlendFactor::One, BlendFactor::SrcAlpha}));
    EXPECT_EQ(target.blend.destination_factors,
              (std::vector{BlendFactor::Zero, BlendFactor::One, BlendFactor::OneMinusSrcAlpha}));
    EXPECT_EQ(target.blend.equations, (std::vector{BlendEquation::Add}));
    EXPECT_FALSE(target.blend.separate_func);
    EXPECT_FALSE(target.blend.separate_equation);
    EXPECT_FALSE(target.blend.constant_color);
    EXPECT_EQ(target.framebuffer.format, PixelFormat::Rgba8888);
    EXPECT_EQ(target.framebuffer.destination_alpha_bits, 8); // taken from the format
    EXPECT_EQ(target.framebuffer.depth_bits, 16);
    EXPECT_EQ(target.framebuffer.stencil_bits, 0); // absent: no stencil buffer
    EXPECT_TRUE(target.temporaries.copy_to_texture);
    EXPECT_FALSE(target.temporaries.render_to_texture);
    EXPECT_EQ(target.temporaries.max_temporaries, 2);
    EXPECT_EQ(target.rounding, RoundingModel::Exact); // absent: exact
    EXPECT_TRUE(target.has_dot3());
    EXPECT_TRUE(target.has_scale(2));
    EXPECT_FALSE(target.has_scale(4));
    EXPECT_FALSE(target.has_crossbar());
}

TEST(TargetFile, AFormatWithoutAlphaHasNoDestinationAlpha) {
    std::string text = read_file(golden_dir + "/good/small.json");
    std::string old_format = "\"format\": \"rgba8888\"";
    text.replace(text.find(old_format), old_format.size(), "\"format\": \"rgb565\", \"destination_alpha_bits\": 0");
    Target target = load_target(JsonDocument(text, "t.json"));
    EXPECT_EQ(target.framebuffer.format, PixelFormat::Rgb565);
    EXPECT_EQ(target.framebuffer.destination_alpha_bits, 0);
}

TEST(TargetFile, AnUnreadableFileIsAnInputError) {
    EXPECT_THROW(load_target_file(golden_dir + "/no_such_file.json"), InputError);
}

TEST(BuiltinTargets, AreTheDocumentedOnes) {
    EXPECT_EQ(builtin_target_names(), (std::vector<std::string>{"gl11", "gl13", "gl14", "gles11", "gles11-ext", "m3g", "mesa-gles11"}));
}

// The library carries the files' texts; they must be the files in the source tree, and each
// file's "name" must be its file name.
TEST(BuiltinTargets, EmbeddedTextsAreTheSourceFiles) {
    for (const auto& text : builtin_target_texts()) {
        std::string path = std::string(PASSPLAN_SOURCE_DIR) + "/compiler/targets/" + std::string(text.name) + ".json";
        EXPECT_EQ(std::string(text.json), read_file(path)) << text.name;
        EXPECT_EQ(builtin_target(text.name), load_target_file(path)) << text.name;
        EXPECT_EQ(builtin_target(text.name).name, text.name);
    }
}

// M3G 1.1: Texture2D's five functions on two units, CompositingMode's presets as M3G
// implementations on GL set them, and neither stencil nor temporaries.
TEST(BuiltinTargets, M3gHasTheClassicFunctionsAndTheFiveBlendPresets) {
    Target target = builtin_target("m3g");
    EXPECT_EQ(target.texture_units, 2);
    EXPECT_EQ(target.combiner.kind, CombinerKind::TexEnv);
    EXPECT_EQ(target.combiner.texenv_modes, (std::vector{TexEnvMode::Replace, TexEnvMode::Modulate, TexEnvMode::Decal,
                                                         TexEnvMode::Blend, TexEnvMode::Add}));
    using F = BlendFactor;
    EXPECT_EQ(target.blend.pairs, (std::vector<std::pair<F, F>>{{F::One, F::Zero}, {F::SrcAlpha, F::OneMinusSrcAlpha},
                                                               {F::SrcAlpha, F::One}, {F::Zero, F::SrcColor},
                                                               {F::DstColor, F::SrcColor}}));
    EXPECT_EQ(target.blend.equations, std::vector{BlendEquation::Add});
    EXPECT_FALSE(target.allows_blend(F::One, F::One, BlendEquation::Add));
    EXPECT_FALSE(target.allows_blend(F::DstColor, F::Zero, BlendEquation::Add));
    EXPECT_EQ(target.framebuffer.stencil_bits, 0);
    EXPECT_EQ(target.temporaries.max_temporaries, 0);
}

TEST(BuiltinTargets, Gl11IsOneUnitOfClassicTextureEnvironments) {
    Target target = builtin_target("gl11");
    EXPECT_EQ(target.texture_units, 1);
    EXPECT_EQ(target.combiner.kind, CombinerKind::TexEnv);
    EXPECT_EQ(target.combiner.texenv_modes, (std::vector{TexEnvMode::Replace, TexEnvMode::Modulate, TexEnvMode::Decal,
                                                         TexEnvMode::Blend, TexEnvMode::Add}));
    EXPECT_TRUE(target.combiner.rgb_functions.empty());
    EXPECT_FALSE(target.has_combine());
    EXPECT_FALSE(target.has_dot3());
    EXPECT_EQ(target.blend.equations, (std::vector{BlendEquation::Add}));
    EXPECT_FALSE(target.has_source_factor(BlendFactor::SrcColor));
    EXPECT_FALSE(target.has_destination_factor(BlendFactor::DstColor));
    EXPECT_TRUE(target.has_source_factor(BlendFactor::SrcAlphaSaturate));
    EXPECT_FALSE(target.blend.constant_color);
}

TEST(BuiltinTargets, Gles11IsTwoCombineUnitsWithAddOnlyBlending) {
    Target target = builtin_target("gles11");
    EXPECT_EQ(target.texture_units, 2);
    EXPECT_EQ(target.combiner.kind, CombinerKind::Combine);
    EXPECT_EQ(target.combiner.rgb_functions,
              (std::vector{CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add,
                           CombineFunction::AddSigned, CombineFunction::Interpolate, CombineFunction::Subtract,
                           CombineFunction::Dot3Rgb, CombineFunction::Dot3Rgba}));
    EXPECT_EQ(target.combiner.alpha_functions,
              (std::vector{CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add,
                           CombineFunction::AddSigned, CombineFunction::Interpolate, CombineFunction::Subtract}));
    EXPECT_EQ(target.combiner.rgb_operands, (std::vector{CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor,
                                                         CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha}));
    EXPECT_EQ(target.combiner.alpha_operands, (std::vector{CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha}));
    EXPECT_EQ(target.combiner.sources, (std::vector{CombineSource::Texture, CombineSource::Constant,
                                                    CombineSource::PrimaryColor, CombineSource::Previous}));
    EXPECT_EQ(target.combiner.scales, (std::vector{1, 2, 4}));
    EXPECT_TRUE(target.combiner.constant_color_per_unit);
    EXPECT_EQ(target.blend.source_factors,
              (std::vector{BlendFactor::Zero, BlendFactor::One, BlendFactor::DstColor, BlendFactor::OneMinusDstColor,
                           BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendFactor::DstAlpha,
                           BlendFactor::OneMinusDstAlpha, BlendFactor::SrcAlphaSaturate}));
    EXPECT_EQ(target.blend.destination_factors,
              (std::vector{BlendFactor::Zero, BlendFactor::One, BlendFactor::SrcColor, BlendFactor::OneMinusSrcColor,
                           BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendFactor::DstAlpha,
                           BlendFactor::OneMinusDstAlpha}));
    EXPECT_EQ(target.blend.equations, (std::vector{BlendEquation::Add}));
    EXPECT_FALSE(target.blend.separate_func);
    EXPECT_FALSE(target.blend.separate_equation);
    EXPECT_FALSE(target.blend.constant_color);
    EXPECT_TRUE(target.temporaries.copy_to_texture);
    EXPECT_FALSE(target.has_crossbar());
    EXPECT_TRUE(target.has_dot3());
}

TEST(BuiltinTargets, Gles11ExtAddsCrossbarAndTheBlendExtensions) {
    Target target = builtin_target("gles11-ext");
    EXPECT_EQ(target.texture_units, 4);
    EXPECT_TRUE(target.has_crossbar());
    EXPECT_TRUE(target.has_source(CombineSource::TextureUnit));
    EXPECT_EQ(target.blend.equations,
              (std::vector{BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract}));
    EXPECT_TRUE(target.blend.separate_func);
    EXPECT_TRUE(target.blend.separate_equation);
    EXPECT_FALSE(target.blend.constant_color);
    // OES_blend_func_separate does not clearly allow blend squaring: keep ES 1.1's rule.
    EXPECT_FALSE(target.has_source_factor(BlendFactor::SrcColor));
    EXPECT_FALSE(target.has_destination_factor(BlendFactor::DstColor));
}

TEST(BuiltinTargets, Gl13HasCombineAndDot3ButNoCrossbar) {
    Target target = builtin_target("gl13");
    EXPECT_EQ(target.texture_units, 4);
    EXPECT_EQ(target.combiner.kind, CombinerKind::Combine);
    EXPECT_TRUE(target.has_dot3());
    EXPECT_FALSE(target.has_source(CombineSource::TextureUnit));
    EXPECT_EQ(target.blend.equations, (std::vector{BlendEquation::Add}));
}

TEST(BuiltinTargets, Gl14HasCrossbarBlendColourEveryEquationAndSeparateFactors) {
    Target target = builtin_target("gl14");
    EXPECT_EQ(target.texture_units, 4);
    EXPECT_TRUE(target.has_crossbar());
    EXPECT_EQ(target.blend.equations, (std::vector{BlendEquation::Add, BlendEquation::Subtract,
                                                   BlendEquation::ReverseSubtract, BlendEquation::Min,
                                                   BlendEquation::Max}));
    EXPECT_TRUE(target.blend.constant_color);
    EXPECT_TRUE(target.blend.separate_func);
    EXPECT_FALSE(target.blend.separate_equation); // GL 2.0
    EXPECT_TRUE(target.has_source_factor(BlendFactor::SrcColor));      // blend squaring
    EXPECT_TRUE(target.has_destination_factor(BlendFactor::DstColor)); // blend squaring
    EXPECT_TRUE(target.has_source_factor(BlendFactor::ConstantAlpha));
    EXPECT_FALSE(target.has_destination_factor(BlendFactor::SrcAlphaSaturate));
}

TEST(ResolveTarget, ANameIsABuiltinAndAJsonPathIsAFile) {
    EXPECT_EQ(resolve_target("gles11"), builtin_target("gles11"));
    EXPECT_EQ(resolve_target(golden_dir + "/good/small.json").name, "small");
}

TEST(ResolveTarget, AnUnknownNameListsTheBuiltins) {
    try {
        resolve_target("gles2");
        FAIL();
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(),
                  "passplan: error: unknown target 'gles2' (built-in targets: gl11, gl13, gl14, gles11, gles11-ext, m3g, mesa-gles11; or give "
                  "a file ending in .json)\n");
    }
}

TEST(CombinerKindNames, AreTheOnesTargetFilesUse) {
    EXPECT_EQ(name_of(CombinerKind::TexEnv), "texenv");
    EXPECT_EQ(name_of(CombinerKind::Combine), "combine");
    EXPECT_EQ(name_of(CombinerKind::CombineCrossbar), "combine+crossbar");
}

} // namespace
} // namespace passplan::compiler
