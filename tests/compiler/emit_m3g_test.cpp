// The M3G emitter: golden Java for sample plans; the emitted classes compile with javac
// against tests/m3g (M3G 1.1's declarations), and the state each step's objects hold, read
// back through M3G's getters by tests/m3g/PlanPrinter.java, is what the plan asks for; and
// each plan M3G cannot express is refused with its reason.
#include "compiler/emit_m3g.hpp"

#include "compiler/compile.hpp"
#include "compiler/plan_json.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sys/wait.h>

// Set PASSPLAN_UPDATE_GOLDEN=1 to rewrite the golden Java files from the current output.

namespace passplan::plan {
namespace {

const std::string golden_dir = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/plans/m3g";
const std::string stub_dir = std::string(PASSPLAN_SOURCE_DIR) + "/tests/m3g";

std::string hex(std::uint32_t value, int digits) {
    char text[16];
    std::snprintf(text, sizeof text, "%0*x", digits, value);
    return text;
}

std::string bits(double value) { return hex(std::bit_cast<std::uint32_t>(float(value)), 8); }

std::uint32_t argb(const Rgba8& c) { return std::uint32_t(c[3]) << 24 | std::uint32_t(c[0]) << 16 | std::uint32_t(c[1]) << 8 | c[2]; }

// What PlanPrinter prints for `plan`'s class, from the plan and M3G's definitions alone.
std::string expected_state(const Plan& plan, const std::string& class_name) {
    using F = BlendFactor;
    const std::map<std::pair<F, F>, std::string> presets = {{{F::One, F::Zero}, "REPLACE"},
                                                            {{F::SrcAlpha, F::OneMinusSrcAlpha}, "ALPHA"},
                                                            {{F::SrcAlpha, F::One}, "ALPHA_ADD"},
                                                            {{F::Zero, F::SrcColor}, "MODULATE"},
                                                            {{F::DstColor, F::SrcColor}, "MODULATE_X2"}};
    bool dither = false;
    std::string steps;
    for (const Step& step : plan.steps) {
        if (const auto* clear = std::get_if<Clear>(&step)) {
            if (!clear->color && !clear->depth) continue;
            steps += "clear color=" + hex(clear->color ? argb(*clear->color) : 0, 8) +
                     " colorClear=" + (clear->color ? "true" : "false") + " depthClear=" + (clear->depth ? "true" : "false") +
                     "\n";
            continue;
        }
        const Pass& pass = std::get<Pass>(step);
        dither = pass.dither;
        const bool vertex_color = !pass.primary_color && plan.uses_primary_color;
        steps += std::string("pass vertexColor=") + (vertex_color ? "true" : "false") +
                 " defaultColor=" + hex(pass.primary_color ? argb(*pass.primary_color) : 0xFFFFFFFFu, 8) +
                 " windowDepth=" + bits(pass.depth.quad_depth) + "\n";
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) {
            const TextureStage& stage = pass.stages[unit];
            const std::uint32_t colour = stage.mode == TexEnvMode::Blend ? argb(stage.constant) & 0xFFFFFF : 0;
            steps += "  unit " + std::to_string(unit) + " " + stage.texture + " " + std::string(name_of(stage.mode)) +
                     " color=" + hex(colour, 6) + " filter=base,nearest wrap=clamp\n";
        }
        const bool threshold = pass.alpha_test.enabled && pass.alpha_test.function == CompareFunction::Gequal;
        const bool depth_test = pass.depth.enabled && pass.depth.function == CompareFunction::Lequal;
        steps += "  blending=" + (pass.blend.enabled ? presets.at({pass.blend.source_rgb, pass.blend.destination_rgb}) : "REPLACE") +
                 " threshold=" + bits(threshold ? float(pass.alpha_test.reference) / 255.0f : 0.0f) +
                 " depthTest=" + (depth_test ? "true" : "false") +
                 " depthWrite=" + (pass.depth.enabled && pass.depth.write ? "true" : "false") +
                 " colorWrite=" + (pass.color_mask[0] ? "true" : "false") +
                 " alphaWrite=" + (pass.color_mask[3] ? "true" : "false") +
                 " offset=" + bits(pass.depth.enabled ? pass.depth.offset_factor : 0) + "," +
                 bits(pass.depth.enabled ? pass.depth.offset_units : 0) + "\n";
        if (pass.fog) {
            const FogState& fog = *pass.fog;
            const bool linear = fog.mode == FogMode::Linear;
            steps += std::string("  fog ") + (linear ? "LINEAR" : "EXPONENTIAL") + " near=" + bits(linear ? fog.start : 0.0) +
                     " far=" + bits(linear ? fog.end : 1.0) + " density=" + bits(linear ? 1.0 : fog.density) +
                     " color=" + hex(argb(fog.color) & 0xFFFFFF, 6) + "\n";
        }
    }
    return class_name + " dither=" + (dither ? "true" : "false") + "\n" + steps;
}

struct CommandResult {
    int exit_status = -1;
    std::string output;
};

CommandResult run(const std::string& command, const std::string& directory) {
    const std::string output = directory + "/output";
    int status = std::system((command + " >" + testing::shell_quote(output) + " 2>&1").c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(output)};
}

// A plan of every state M3G can express: the five texture functions, a blend colour, each
// preset, an alpha threshold, LEQUAL and ALWAYS depth with an offset, both fog modes, write
// enables, dithering, a constant and a vertex colour, and clears.
Plan every_state_plan() {
    Plan plan;
    plan.target = "m3g";
    plan.expression = "(hand-written: every M3G state) */ \\u002a/";
    plan.textures = {"A", "B", "steps", "2x"};
    plan.uses_primary_color = true;
    plan.steps.push_back(Clear{Rgba8{10, 20, 30, 40}, 1.0, std::nullopt});
    auto stage = [](const std::string& texture, TexEnvMode mode) {
        TextureStage result;
        result.texture = texture;
        result.mode = mode;
        result.constant = {200, 100, 50, 25};
        return result;
    };
    using F = BlendFactor;
    const std::pair<F, F> pairs[] = {{F::One, F::Zero}, {F::SrcAlpha, F::OneMinusSrcAlpha}, {F::SrcAlpha, F::One},
                                     {F::Zero, F::SrcColor}, {F::DstColor, F::SrcColor}};
    const TexEnvMode modes[] = {TexEnvMode::Replace, TexEnvMode::Modulate, TexEnvMode::Decal, TexEnvMode::Blend, TexEnvMode::Add};
    for (int k = 0; k < 5; ++k) {
        Pass pass;
        pass.stages = {stage(plan.textures[std::size_t(k % 4)], modes[k]), stage(plan.textures[std::size_t((k + 1) % 4)], modes[(k + 3) % 5])};
        pass.blend.enabled = k != 0;
        pass.blend.source_rgb = pass.blend.source_alpha = pairs[k].first;
        pass.blend.destination_rgb = pass.blend.destination_alpha = pairs[k].second;
        if (k % 2 == 0) pass.primary_color = Rgba8{255, 128, 0, std::uint8_t(60 * k)};
        pass.alpha_test = {k >= 2, k == 4 ? CompareFunction::Always : CompareFunction::Gequal, std::uint8_t(51 * k)};
        pass.depth.enabled = k >= 1;
        pass.depth.function = k == 3 ? CompareFunction::Always : CompareFunction::Lequal;
        pass.depth.write = k != 2;
        pass.depth.offset_factor = k == 2 ? -1.5 : 0.0;
        pass.depth.offset_units = k == 2 ? 1.0 / 3.0 : 0.0;
        pass.depth.quad_depth = 0.25 * k;
        if (k == 1) pass.fog = FogState{FogMode::Linear, 0.5, 2.0, 1.0, {9, 8, 7, 6}};
        if (k == 3) pass.fog = FogState{FogMode::Exp, 0.0, 1.0, 0.75, {1, 2, 3, 4}};
        pass.color_mask = {k != 3, k != 3, k != 3, k != 4};
        pass.dither = true;
        pass.result = "pass " + std::to_string(k) + " \xc3\xa9 \\";
        plan.steps.push_back(pass);
    }
    plan.steps.push_back(Clear{std::nullopt, 1.0, std::nullopt});
    plan.steps.push_back(Clear{}); // clears nothing: left out
    return plan;
}

// The sample plans: compiled for m3g, and the hand-written one.
std::vector<std::pair<std::string, Plan>> samples() {
    std::vector<std::pair<std::string, Plan>> plans;
    const compiler::Target m3g = compiler::builtin_target("m3g");
    const std::pair<const char*, const char*> expressions[] = {
        {"ProductOfFour", "A*B*C*D"},       {"TwiceAB", "2*A*B"},
        {"RgbSum", "out.rgb = A + B;"},     {"VertexColour", "A*color*B"},
        {"Decal", "out.rgb = lerp(color, A, A.a);"}, {"SumOfProducts", "out.rgb = AB + CD;"},
    };
    for (const auto& [name, expression] : expressions)
        plans.emplace_back(name, compiler::compile(expression, "<expr>", m3g).plan);
    plans.emplace_back("EveryState", every_state_plan());
    return plans;
}

TEST(EmitM3g, SamplesEmitTheirGoldenJavaWhichCompilesAndHoldsThePlansState) {
    const std::string directory = testing::scratch_directory("emit_m3g");
    std::string sources, arguments, expected;
    for (const auto& [name, plan] : samples()) {
        const std::string java = emit_m3g(plan, name);
        if (std::getenv("PASSPLAN_UPDATE_GOLDEN")) write_file_atomically(golden_dir + "/" + name + ".java", java);
        EXPECT_EQ(java, read_file(golden_dir + "/" + name + ".java")) << name;
        write_file_atomically(directory + "/" + name + ".java", java);
        sources += " " + testing::shell_quote(directory + "/" + name + ".java");
        std::string inputs;
        for (const auto& texture : plan.textures) inputs += (inputs.empty() ? "" : ",") + texture;
        arguments += " " + testing::shell_quote(name + ":" + inputs);
        expected += expected_state(plan, name);
    }
    const std::string classes = directory + "/classes";
    std::filesystem::create_directories(classes);
    CommandResult compiled = run("javac -Xlint:all -Werror -encoding US-ASCII -d " + testing::shell_quote(classes) +
                                     " -sourcepath " + testing::shell_quote(stub_dir) + " " +
                                     testing::shell_quote(stub_dir + "/PlanPrinter.java") + sources,
                                 directory);
    ASSERT_EQ(compiled.exit_status, 0) << compiled.output;
    CommandResult printed = run("java -cp " + testing::shell_quote(classes) + " PlanPrinter" + arguments, directory);
    ASSERT_EQ(printed.exit_status, 0) << printed.output;
    EXPECT_EQ(printed.output, expected);
    std::filesystem::remove_all(directory);
}

TEST(EmitM3g, TheCompileCheckRejectsBrokenJava) {
    const std::string directory = testing::scratch_directory("emit_m3g_broken");
    write_file_atomically(directory + "/Broken.java",
                          "import javax.microedition.m3g.CompositingMode;\n"
                          "class Broken { int mode = CompositingMode.NO_SUCH_PRESET; }\n");
    CommandResult compiled = run("javac -d " + testing::shell_quote(directory) + " -sourcepath " + testing::shell_quote(stub_dir) +
                                     " " + testing::shell_quote(directory + "/Broken.java"),
                                 directory);
    EXPECT_NE(compiled.exit_status, 0);
    EXPECT_NE(compiled.output.find("NO_SUCH_PRESET"), std::string::npos) << compiled.output;
    std::filesystem::remove_all(directory);
}

TEST(EmitM3g, NamesBecomeJavaIdentifiers) {
    const std::string java = emit_m3g(every_state_plan(), "EveryState");
    // "steps" is the method's own array and "2x" is not an identifier.
    EXPECT_NE(java.find("steps(Image2D A, Image2D B, Image2D steps_, Image2D t_2x)"), std::string::npos) << java;
    // No comment ends early or holds a Unicode escape, and the source is ASCII.
    EXPECT_NE(java.find("* / \\\\u002a/"), std::string::npos) << java;
    EXPECT_EQ(java.find("\xc3"), std::string::npos);
}

TEST(EmitM3g, PlansM3gCannotExpressAreRefusedWithTheReason) {
    auto refusal = [](const Plan& plan, const std::string& class_name = "PassplanPlan") {
        try {
            emit_m3g(plan, class_name);
        } catch (const InputError& error) {
            return error.diagnostic().message;
        }
        return std::string("(emitted)");
    };
    const Plan good = every_state_plan();
    const std::string suffix = "; the M3G emitter writes M3G 1.1 calls";
    auto with_pass = [&](auto change) {
        Plan plan = good;
        change(std::get<Pass>(plan.steps[2]));
        return refusal(plan);
    };
    EXPECT_EQ(refusal(good), "(emitted)");
    EXPECT_EQ(refusal(good, "class"), "'class' is not a Java identifier, so it cannot name the emitted class");
    EXPECT_EQ(refusal(good, "a-b"), "'a-b' is not a Java identifier, so it cannot name the emitted class");
    EXPECT_EQ(with_pass([](Pass& p) { p.stages[0].mode = TexEnvMode::Combine; }),
              "step 3 combines unit 0 with GL_COMBINE, which M3G's Texture2D has not" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.stages[1].texture.clear(); }),
              "step 3 runs unit 1 without a texture, which M3G cannot" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.blend.destination_rgb = p.blend.destination_alpha = BlendFactor::Zero; }),
              "step 3 blends by (SRC_ALPHA, ZERO), which is none of M3G's presets REPLACE, ALPHA, ALPHA_ADD, MODULATE, "
              "MODULATE_X2" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.blend.destination_alpha = BlendFactor::One; }),
              "step 3 blends by (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) for RGB and (SRC_ALPHA, ONE) for alpha, which is none of "
              "M3G's presets REPLACE, ALPHA, ALPHA_ADD, MODULATE, MODULATE_X2" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.blend.equation_alpha = BlendEquation::Max; }),
              "step 3 blends by MAX, but M3G's presets only add" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.stencil.enabled = true; }), "step 3 tests stencil, which M3G has not" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.scissor = Scissor{0, 0, 1, 1}; }),
              "step 3 has a scissor rectangle, which M3G's CompositingMode has not" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.logic_op = LogicOp::Xor; }), "step 3 uses a logic op, which M3G has not" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.alpha_test = {true, CompareFunction::Less, 3}; }),
              "step 3 tests alpha by LESS, but M3G's alpha threshold is GEQUAL" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.depth.function = CompareFunction::Greater; }),
              "step 3 tests depth by GREATER, but M3G's depth test is LEQUAL" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.fog = FogState{FogMode::Exp2, 0, 1, 1, {}}; }),
              "step 3 fogs by EXP2, but M3G's Fog is LINEAR or EXPONENTIAL" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.color_mask = {true, false, true, true}; }),
              "step 3 writes only some of red, green and blue, but M3G's colour write enable covers all three" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.dither = false; }),
              "step 3 does not dither unlike an earlier pass, but M3G dithers a whole render target or none of it" + suffix);
    EXPECT_EQ(with_pass([](Pass& p) { p.stages[0].texture = "T"; }),
              "step 3 reads texture 'T', which the plan does not list in 'textures'" + suffix);
    Plan copy = good;
    copy.steps.insert(copy.steps.begin() + 1, Copy{"t0", TextureFormat::Rgba, ""});
    EXPECT_EQ(refusal(copy), "step 2 is a copy to a temporary, which M3G plans cannot make (compile for a target without "
                             "temporaries)" + suffix);
    Plan stencil_clear = good;
    stencil_clear.steps.push_back(Clear{std::nullopt, std::nullopt, 0u});
    EXPECT_EQ(refusal(stencil_clear), "step 9 clears stencil, which M3G has not" + suffix);
    Plan depth_clear = good;
    depth_clear.steps.push_back(Clear{std::nullopt, 0.5, std::nullopt});
    EXPECT_EQ(refusal(depth_clear), "step 9 clears depth to other than 1, which M3G's Background cannot" + suffix);
    // The GL ES 1.1 plan of AB + CD combines with GL_COMBINE.
    EXPECT_EQ(refusal(compiler::compile("A*B + C*D", "<expr>", compiler::builtin_target("gles11")).plan),
              "step 1 combines unit 0 with GL_COMBINE, which M3G's Texture2D has not" + suffix);
}

TEST(EmitM3g, TheClassIsNamedAfterAJavaOutputFile) {
    EXPECT_EQ(m3g_class_name_for("out/Effect.java"), "Effect");
    EXPECT_EQ(m3g_class_name_for("Effect.txt"), "PassplanPlan");
    EXPECT_EQ(m3g_class_name_for("my-effect.java"), "PassplanPlan");
    EXPECT_EQ(m3g_class_name_for("class.java"), "PassplanPlan");
    EXPECT_EQ(m3g_class_name_for(""), "PassplanPlan");
}

} // namespace
} // namespace passplan::plan
