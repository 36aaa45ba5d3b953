// Plans on the real GL ES 1.1 device (Mesa's llvmpipe through EGL surfaceless) against the
// emulator, byte for byte: compiled expressions under the exact and llvmpipe models, copies
// and clears, refusals. Where Mesa is installed these tests never skip; when no display
// opens they fail with the reason.

#include "compiler/base_format.hpp"
#include "compiler/compile.hpp"
#include "tests/common/pass_count_table.hpp"
#include "tests/gl/device_comparison.hpp"

namespace passplan::gl {
namespace {

Device& device() { return testing::device_on("llvmpipe"); }

runtime::Framebuffer emulated(const plan::Plan& plan, const runtime::Bindings& bindings, int width, int height) {
    return testing::emulate(plan, bindings, width, height, plan.rounding);
}

std::string compare(const runtime::Framebuffer& device_result, const runtime::Framebuffer& emulator_result) {
    return testing::differences(device_result, emulator_result);
}

using testing::noise_bindings;

TEST(GlDevice, OpensAnEs11ContextWithWhatPlansUse) {
    const DeviceInfo& info = device().info();
    EXPECT_EQ(info.platform, "surfaceless");
    EXPECT_NE(info.renderer.find("llvmpipe"), std::string::npos) << info.renderer;
    EXPECT_EQ(info.version.rfind("OpenGL ES-CM 1.1", 0), 0u) << info.version;
    EXPECT_GE(info.texture_units, 2);
    for (const char* extension : {"GL_OES_framebuffer_object", "GL_OES_rgb8_rgba8", "GL_OES_blend_subtract"})
        EXPECT_TRUE(info.has(extension)) << extension;
}

class OncePerPassPlans : public ::testing::TestWithParam<const char*> {};

TEST_P(OncePerPassPlans, MatchTheEmulatorByteForByte) {
    const compiler::Compiled compiled = compiler::compile(GetParam(), "<expr>", compiler::builtin_target("gles11"));
    const int width = 32, height = 24; // not a power of two: GL_OES_texture_npot
    const runtime::Bindings bindings = noise_bindings(compiled.plan, width, height);
    const GlRun run = execute_on_device(device(), compiled.plan, bindings, width, height);
    EXPECT_EQ(compare(run.framebuffer, emulated(compiled.plan, bindings, width, height)), "") << GetParam();
}

// Each of these rounds once per pass on gles11, so the exact model matches llvmpipe too.
INSTANTIATE_TEST_SUITE_P(Gles11, OncePerPassPlans,
                         ::testing::Values("A", "AB", "AB + CD", "A + B", "A - B", "1 - A", "lerp(A, B, C)",
                                           "dot3(A, B)", "2AB", "0.5A", "A - BC", "A + B + C"));

// mesa-gles11 offers what the driver does (MIN and MAX among them) under the llvmpipe model.
class MesaTargetPlans : public ::testing::TestWithParam<const char*> {};

TEST_P(MesaTargetPlans, MatchTheDeviceUnderTheLlvmpipeModel) {
    const compiler::Compiled compiled = compiler::compile(GetParam(), "<expr>", compiler::builtin_target("mesa-gles11"));
    ASSERT_EQ(compiled.plan.rounding, RoundingModel::Llvmpipe);
    const int width = 32, height = 32;
    const runtime::Bindings bindings = noise_bindings(compiled.plan, width, height);
    const GlRun run = execute_on_device(device(), compiled.plan, bindings, width, height);
    EXPECT_EQ(compare(run.framebuffer, emulated(compiled.plan, bindings, width, height)), "") << GetParam();
}

INSTANTIATE_TEST_SUITE_P(MesaGles11, MesaTargetPlans,
                         ::testing::Values("min(A, B)", "max(A, B)", "max(AB, CD)", "min(A, B) + C", "(A+B)(C+D)", "AB + CD",
                                           // chains of units, carried in float and rounded once
                                           "ABCD", "ABCDEFGH", "dot3(A, B) C", "lerp(A, B, C) D", "(A - B) C + D",
                                           "2(A + B - C) D"));

// The pass-count table's expressions on every ES target, under the llvmpipe model.
class PassCountTableOnLlvmpipe : public ::testing::TestWithParam<test_support::PassCountRow> {};

TEST_P(PassCountTableOnLlvmpipe, MatchesTheLlvmpipeModel) {
    const test_support::PassCountRow& row = GetParam();
    compiler::Compiled compiled = compiler::compile(row.expression, "<expr>", compiler::builtin_target(row.target));
    compiled.plan.rounding = RoundingModel::Llvmpipe;
    const int width = 32, height = 32;
    const runtime::Bindings bindings = noise_bindings(compiled.plan, width, height);
    const GlRun run = execute_on_device(device(), compiled.plan, bindings, width, height);
    EXPECT_EQ(compare(run.framebuffer, emulated(compiled.plan, bindings, width, height)), "")
        << row.expression << " on " << row.target;
}

INSTANTIATE_TEST_SUITE_P(EsTargets, PassCountTableOnLlvmpipe, ::testing::ValuesIn(test_support::es_pass_count_rows()));

// Every code of a narrow framebuffer copied into a texture, read back 16 times amplified
// (SUBTRACT(T, k)·4, then ·4 again) so that a one-code difference in the copied texel shows
// in the 5-bit result: llvmpipe copies by rounding, where its blender replicates bits.
TEST(GlExecute, CopiesFromNarrowFormatsMatchCodeForCode) {
    const runtime::Texture gradient = runtime::generate_procedural(runtime::Gradient{runtime::GradientAxis::X}, 256, 1);
    for (const PixelFormat format : {PixelFormat::Rgba5551, PixelFormat::Rgb565, PixelFormat::Rgba4444}) {
        for (const TextureFormat copy_format : {TextureFormat::Rgba, TextureFormat::Rgb, TextureFormat::Luminance,
                                                TextureFormat::LuminanceAlpha, TextureFormat::Alpha}) {
            if (!can_copy(format, copy_format)) continue;
            for (int k = 0; k < 256; k += 16) {
                plan::Plan plan;
                plan.framebuffer = format;
                plan.rounding = RoundingModel::Llvmpipe;
                plan.textures = {"A"};
                plan::Pass first;
                first.stages.push_back(plan::TextureStage{"A", TexEnvMode::Replace, {}, plan::default_alpha_combiner(), {0, 0, 0, 0}});
                plan::Pass amplify;
                plan::TextureStage subtract;
                subtract.texture = "T";
                subtract.mode = TexEnvMode::Combine;
                subtract.rgb = {CombineFunction::Subtract,
                                {{{CombineSource::Texture, 0, CombineOperand::SrcColor},
                                  {CombineSource::Constant, 0, CombineOperand::SrcColor},
                                  {CombineSource::Constant, 0, CombineOperand::SrcColor}}},
                                4};
                subtract.alpha = {CombineFunction::Subtract,
                                  {{{CombineSource::Texture, 0, CombineOperand::SrcAlpha},
                                    {CombineSource::Constant, 0, CombineOperand::SrcAlpha},
                                    {CombineSource::Constant, 0, CombineOperand::SrcAlpha}}},
                                  4};
                subtract.constant = {std::uint8_t(k), std::uint8_t(k), std::uint8_t(k), std::uint8_t(k)};
                plan::TextureStage scale;
                scale.mode = TexEnvMode::Combine;
                scale.rgb = {CombineFunction::Replace, {{{CombineSource::Previous, 0, CombineOperand::SrcColor}}}, 4};
                scale.alpha = {CombineFunction::Replace, {{{CombineSource::Previous, 0, CombineOperand::SrcAlpha}}}, 4};
                amplify.stages = {subtract, scale};
                plan.steps = {first, plan::Copy{"T", copy_format, ""}, amplify};
                runtime::Bindings bindings;
                bindings.textures["A"] = gradient;
                const GlRun run = execute_on_device(device(), plan, bindings, 256, 1);
                EXPECT_EQ(compare(run.framebuffer, emulated(plan, bindings, 256, 1)), "")
                    << info(format).name << " copied to " << name_of(copy_format) << ", k " << k;
            }
        }
    }
}

TEST(GlExecute, CopiesAndClearsMatchTheEmulator) {
    plan::Plan plan;
    plan.target = "gles11";
    plan.textures = {"A"};
    plan::Pass first;
    first.stages.push_back(plan::TextureStage{"A", TexEnvMode::Replace, {}, plan::default_alpha_combiner(), {0, 0, 0, 0}});
    plan::Pass second = first;
    second.stages[0].texture = "T";
    second.stages[0].mode = TexEnvMode::Modulate;
    second.primary_color = plan::Rgba8{128, 64, 255, 200};
    second.blend.enabled = true;
    second.blend.destination_rgb = second.blend.destination_alpha = BlendFactor::One;
    plan.steps = {plan::Clear{plan::Rgba8{10, 20, 30, 40}, std::nullopt, std::nullopt}, first,
                  plan::Copy{"T", TextureFormat::Rgba, ""}, plan::Clear{plan::Rgba8{1, 2, 3, 4}, std::nullopt, std::nullopt},
                  second};
    const runtime::Bindings bindings = noise_bindings(plan, 16, 16);
    const GlRun run = execute_on_device(device(), plan, bindings, 16, 16);
    EXPECT_EQ(compare(run.framebuffer, emulated(plan, bindings, 16, 16)), "");
}

std::string refusal(const plan::Plan& plan, int width = 8, int height = 8) {
    try {
        execute_on_device(device(), plan, noise_bindings(plan, width, height), width, height);
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "ran";
}

TEST(GlExecute, APlanTheDeviceCannotRunIsRefusedByName) {
    const std::string device_name = "the GL device (" + device().info().renderer + ") cannot run this plan: ";
    plan::Plan luminance;
    luminance.framebuffer = PixelFormat::L8;
    EXPECT_EQ(refusal(luminance), device_name + "it has no l8 framebuffer (rgba8888, rgb888, rgb565, rgba4444 and "
                                                "rgba5551 render to a framebuffer object)");

    plan::Plan constant;
    plan::Pass pass;
    pass.blend.enabled = true;
    pass.blend.source_rgb = BlendFactor::ConstantColor;
    constant.steps = {pass};
    EXPECT_EQ(refusal(constant), device_name + "step 1 blends with CONSTANT_COLOR, and GL ES 1.1 has no constant blend colour");

    plan::Plan wide;
    plan::Pass many;
    many.stages.resize(std::size_t(device().info().texture_units) + 1);
    wide.steps = {many};
    EXPECT_EQ(refusal(wide), device_name + "step 1 uses " + std::to_string(device().info().texture_units + 1) +
                                 " texture units, and the device has " + std::to_string(device().info().texture_units));
}

TEST(GlExecute, ExtensionsArePickedFromThePlan) {
    plan::Plan plan;
    plan.depth_bits = 24;
    plan.stencil_bits = 8;
    plan::Pass pass;
    pass.blend.enabled = true;
    pass.blend.equation_rgb = BlendEquation::Max;
    pass.blend.source_alpha = BlendFactor::Zero;
    pass.stencil.enabled = true;
    pass.stencil.depth_pass = StencilOp::IncrWrap;
    plan.steps = {pass};
    EXPECT_EQ(extensions_needed(plan),
              (std::vector<std::string>{"GL_EXT_blend_minmax", "GL_OES_blend_equation_separate",
                                        "GL_OES_blend_func_separate", "GL_OES_blend_subtract", "GL_OES_framebuffer_object",
                                        "GL_OES_packed_depth_stencil", "GL_OES_rgb8_rgba8", "GL_OES_stencil_wrap"}));
}

// --- fog --------------------------------------------------------------------------------

using testing::fog_of;

// Fog on the device: the fog coordinate is the quad's eye distance (a quad a pixel when it
// varies), glFog sets the state; the llvmpipe model agrees value for value.
TEST(GlExecute, FogMatchesTheLlvmpipeModel) {
    const std::pair<const char*, plan::FogState> cases[] = {
        {"linear 0..1", fog_of(FogMode::Linear, 0, 1, 1, {255, 255, 255, 0})},
        {"linear 0.2..0.7", fog_of(FogMode::Linear, 0.2, 0.7, 1, {30, 60, 200, 255})},
        {"linear reversed", fog_of(FogMode::Linear, 1, 0.1, 1, {128, 128, 128, 128})},
        {"exp 1", fog_of(FogMode::Exp, 0, 1, 1, {255, 255, 255, 0})},
        {"exp 3.7", fog_of(FogMode::Exp, 0, 1, 3.7, {30, 60, 200, 255})},
        {"exp2 1", fog_of(FogMode::Exp2, 0, 1, 1, {255, 255, 255, 0})},
        {"exp2 2.5", fog_of(FogMode::Exp2, 0, 1, 2.5, {0, 0, 0, 0})},
    };
    for (const auto& [name, fog] : cases)
        for (const bool with_unit : {true, false}) {
            const testing::Comparison comparison = testing::compare_fog(device(), fog, with_unit, RoundingModel::Llvmpipe);
            EXPECT_EQ(comparison.differing, 0u) << name << (with_unit ? "" : ", no unit") << ": " << comparison.first;
        }
}

// 60 fog states on every fog coordinate code and 64 colours each: the llvmpipe model agrees on
// all 3,932,160 values; the exact model (f in double) differs on a few hundred, where the
// blend lies within float error of a tie, so the comparison tells the models apart.
TEST(GlExecute, FogOfManyStatesMatchesTheLlvmpipeModel) {
    std::size_t llvmpipe = 0, exact = 0;
    for (const auto& [fog, with_unit] : testing::many_fog_states()) {
        llvmpipe += testing::compare_fog(device(), fog, with_unit, RoundingModel::Llvmpipe).differing;
        exact += testing::compare_fog(device(), fog, with_unit, RoundingModel::Exact).differing;
    }
    EXPECT_EQ(llvmpipe, 0u);
    EXPECT_GT(exact, 0u);
    std::printf("fog on llvmpipe: the llvmpipe model differs on %zu values, the exact model on %zu\n", llvmpipe, exact);
}

} // namespace
} // namespace passplan::gl
