#include "compiler/emit_c.hpp"

#include "compiler/compile.hpp"

#include "compiler/plan_json.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

// Set PASSPLAN_UPDATE_GOLDEN=1 to rewrite the golden C files from the current output.

namespace passplan::plan {
namespace {

const std::string golden_dir = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/plans";

void expect_golden(const std::string& path, const std::string& actual) {
    if (std::getenv("PASSPLAN_UPDATE_GOLDEN")) write_file_atomically(path, actual);
    EXPECT_EQ(actual, read_file(path)) << path;
}

struct CompileResult {
    int exit_status = -1;
    std::string messages;
};

// Compiles `source` with the system C compiler against <GLES/gl.h> and <GLES/glext.h>; no GL
// context is needed, only the headers.
CompileResult compile_c(const std::string& source, const std::string& name) {
    std::string directory = testing::scratch_directory("emit_c_" + name);
    std::string source_path = directory + "/" + name + ".c";
    write_file_atomically(source_path, source);
    std::string command = "cc -c -std=c99 -Wall -Wextra -Werror -pedantic " + testing::shell_quote(source_path) +
                          " -o " + testing::shell_quote(directory + "/" + name + ".o") + " 2>" +
                          testing::shell_quote(directory + "/messages");
    int status = std::system(command.c_str());
    CompileResult result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(directory + "/messages")};
    std::filesystem::remove_all(directory);
    return result;
}

TEST(EmitC, TheCompileCheckRejectsBrokenC) {
    CompileResult result = compile_c("#include <GLES/gl.h>\nvoid f(void) { glEnable(GL_NO_SUCH_THING); }\n", "broken");
    EXPECT_NE(result.exit_status, 0);
    EXPECT_NE(result.messages.find("GL_NO_SUCH_THING"), std::string::npos) << result.messages;
}

// Every sample plan tests/golden/plans/NAME.json emits NAME.c, and that C compiles.
TEST(EmitC, EverySamplePlanEmitsItsGoldenCAndItCompiles) {
    int samples = 0;
    for (const auto& entry : std::filesystem::directory_iterator(golden_dir)) {
        if (entry.path().extension() != ".json") continue;
        std::string source = emit_c(load_plan_file(entry.path().string()));
        std::string stem = entry.path().stem().string();
        expect_golden((entry.path().parent_path() / (stem + ".c")).string(), source);
        CompileResult result = compile_c(source, stem);
        EXPECT_EQ(result.exit_status, 0) << stem << ":\n" << result.messages;
        ++samples;
    }
    EXPECT_EQ(samples, 5);
}

TEST(EmitC, TheCompilersAbPlusCdPlanCompilesForEveryGLES1Target) {
    for (const char* target_name : {"gles11", "gles11-ext"}) {
        Plan plan = compiler::compile("A*B + C*D", "<expr>", compiler::builtin_target(target_name)).plan;
        CompileResult result = compile_c(emit_c(plan), std::string("compiled_") + (target_name[6] ? "ext" : "core"));
        EXPECT_EQ(result.exit_status, 0) << target_name << ":\n" << result.messages;
    }
}

// The text between "/* pass N" and the next step's comment.
std::string pass_section(const std::string& source, int number) {
    std::size_t begin = source.find("/* pass " + std::to_string(number));
    std::size_t end = source.find("/* ", begin + 1);
    return source.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

TEST(EmitC, ASecondPassWritesOnlyTheStateThatChanges) {
    std::string source = emit_c(load_plan_file(golden_dir + "/ab_cd_gles11.json"));
    std::string second = pass_section(source, 2);
    EXPECT_EQ(second.find("glTexEnv"), std::string::npos) << second;
    EXPECT_EQ(second.find("glEnable(GL_TEXTURE_2D)"), std::string::npos) << second;
    EXPECT_NE(second.find("glBindTexture(GL_TEXTURE_2D, textures->C);"), std::string::npos) << second;
    EXPECT_NE(second.find("glBindTexture(GL_TEXTURE_2D, textures->D);"), std::string::npos) << second;
    EXPECT_NE(second.find("glEnable(GL_BLEND);\n    glBlendFunc(GL_ONE, GL_ONE);"), std::string::npos) << second;
    // Core GL ES 1.1 only: no extension entry point, no prototypes macro.
    EXPECT_EQ(source.find("OES("), std::string::npos);
    EXPECT_EQ(source.find("GL_GLEXT_PROTOTYPES"), std::string::npos);
}

// One pass per value of every enum the emitter spells, so that every GL name it can write is
// checked against the real headers.
Plan every_name_plan() {
    Plan plan;
    plan.textures = {"A", "B"};
    auto add_pass = [&](const Pass& pass) { plan.steps.emplace_back(std::in_place_type<Pass>, pass); };
    TextureStage base;
    base.texture = "A";
    base.mode = TexEnvMode::Combine;
    for (const auto& [mode, name] : EnumNames<TexEnvMode>::table) {
        Pass pass;
        TextureStage stage = base;
        stage.mode = mode;
        pass.stages = {stage};
        add_pass(pass);
    }
    for (const auto& [function, name] : EnumNames<CombineFunction>::table) {
        for (const auto& [source, source_name] : EnumNames<CombineSource>::table) {
            for (const auto& [operand, operand_name] : EnumNames<CombineOperand>::table) {
                Pass pass;
                TextureStage stage = base, second = base;
                second.texture = "B";
                second.rgb.function = function;
                for (auto& argument : second.rgb.arguments) argument = {source, 1, operand};
                for (auto& argument : second.alpha.arguments)
                    argument = {source, 0, operand == CombineOperand::OneMinusSrcColor ||
                                                   operand == CombineOperand::OneMinusSrcAlpha
                                               ? CombineOperand::OneMinusSrcAlpha
                                               : CombineOperand::SrcAlpha};
                second.rgb.scale = 4;
                second.alpha.scale = 2;
                second.constant = {1, 2, 3, 4};
                pass.stages = {stage, second};
                add_pass(pass);
            }
        }
    }
    for (const auto& [factor, name] : EnumNames<BlendFactor>::table) {
        bool constant = factor == BlendFactor::ConstantColor || factor == BlendFactor::OneMinusConstantColor ||
                        factor == BlendFactor::ConstantAlpha || factor == BlendFactor::OneMinusConstantAlpha;
        if (constant) continue; // not in GL ES 1.1
        for (const auto& [equation, equation_name] : EnumNames<BlendEquation>::table) {
            Pass pass;
            pass.blend.enabled = true;
            pass.blend.source_rgb = factor;
            pass.blend.destination_alpha = factor;
            pass.blend.equation_rgb = equation;
            add_pass(pass);
            pass.blend.equation_alpha = equation;
            add_pass(pass);
        }
    }
    for (const auto& [function, name] : EnumNames<CompareFunction>::table) {
        Pass pass;
        pass.alpha_test = {true, function, 200};
        pass.depth.enabled = true;
        pass.depth.function = function;
        pass.depth.offset_units = 1;
        pass.stencil.enabled = true;
        pass.stencil.function = function;
        pass.stencil.reference = 0xFFFFFFFFu;
        add_pass(pass);
    }
    for (const auto& [op, name] : EnumNames<StencilOp>::table) {
        Pass pass;
        pass.stencil = {true, CompareFunction::Always, 1, 0xFF, 0xFF, op, op, op};
        add_pass(pass);
    }
    for (const auto& [op, name] : EnumNames<LogicOp>::table) {
        Pass pass;
        pass.logic_op = op;
        pass.color_mask = {false, true, false, true};
        pass.scissor = Scissor{1, 2, 3, 4};
        pass.dither = true;
        add_pass(pass);
    }
    for (const auto& [format, name] : EnumNames<TextureFormat>::table) {
        Copy copy;
        copy.temporary = "T_" + std::string(name);
        copy.format = format;
        plan.steps.emplace_back(std::in_place_type<Copy>, copy);
    }
    Clear clear;
    clear.color = Rgba8{1, 2, 3, 4};
    clear.depth = 0.25;
    clear.stencil = 0xFFFFFFFFu;
    plan.steps.emplace_back(std::in_place_type<Clear>, clear);
    return plan;
}

TEST(EmitC, EveryGLNameTheEmitterWritesCompiles) {
    std::string source = emit_c(every_name_plan(), "every_name");
    CompileResult result = compile_c(source, "every_name");
    EXPECT_EQ(result.exit_status, 0) << result.messages;
    // Extension entry points go through eglGetProcAddress: libGLESv1_CM does not export them.
    EXPECT_NE(source.find("#include <EGL/egl.h>\n"), std::string::npos);
    EXPECT_NE(source.find("static PFNGLBLENDEQUATIONSEPARATEOESPROC every_name_glBlendEquationSeparateOES;\n"), std::string::npos);
    EXPECT_NE(source.find("        every_name_glBlendEquationSeparateOES = (PFNGLBLENDEQUATIONSEPARATEOESPROC)"
                          "eglGetProcAddress(\"glBlendEquationSeparateOES\");\n"),
              std::string::npos);
    EXPECT_NE(source.find("{\n    every_name_load_entry_points();\n"), std::string::npos);
    EXPECT_NE(source.find("every_name_glBlendEquationSeparateOES(GL_MIN_EXT, GL_FUNC_ADD_OES);"), std::string::npos);
    EXPECT_EQ(source.find("GL_GLEXT_PROTOTYPES"), std::string::npos);
    EXPECT_NE(source.find("glStencilOp(GL_INCR_WRAP_OES, GL_INCR_WRAP_OES, GL_INCR_WRAP_OES);"), std::string::npos);
    EXPECT_NE(source.find("glTexEnvi(GL_TEXTURE_ENV, GL_SRC2_RGB, GL_TEXTURE1);"), std::string::npos);
}

// The emitted C links with -lGLESv1_CM -lEGL alone, as Debian's libraries are.
TEST(EmitC, TheEmittedCLinksWithGlesAndEglAlone) {
    const std::string directory = testing::scratch_directory("emit_c_link");
    write_file_atomically(directory + "/every_name.c", emit_c(every_name_plan(), "every_name"));
    write_file_atomically(directory + "/main.c",
                          "#include <GLES/gl.h>\n"
                          "struct every_name_textures;\n"
                          "typedef void (*quad_fn)(GLfloat, GLint, GLboolean, void *);\n"
                          "void every_name(const struct every_name_textures *, GLsizei, GLsizei, quad_fn, void *);\n"
                          "int main(int count, char **arguments) {\n"
                          "    (void)arguments;\n"
                          "    if (count > 99) every_name(0, 1, 1, 0, 0); /* linked, never run */\n"
                          "    return 0;\n"
                          "}\n");
    const std::string command = "cd " + testing::shell_quote(directory) +
                                " && cc -std=c99 -Wall -Wextra -Werror main.c every_name.c -lGLESv1_CM -lEGL -o linked 2>messages";
    const int status = std::system(command.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0) << read_file(directory + "/messages");
}

TEST(EmitC, TheFunctionNameNamesTheStructAndCallbackType) {
    Plan plan;
    plan.textures = {"A"};
    std::string source = emit_c(plan, "draw_sky");
    EXPECT_NE(source.find("struct draw_sky_textures {\n    GLuint A;\n};"), std::string::npos) << source;
    EXPECT_NE(source.find("typedef void (*draw_sky_quad_fn)(GLfloat window_z, GLint texture_units, "
                          "GLboolean vertex_color, void *user_data);"),
              std::string::npos);
    EXPECT_NE(source.find("void draw_sky(const struct draw_sky_textures *textures, GLsizei width, GLsizei height,\n"
                          "              draw_sky_quad_fn draw_quad, void *user_data)\n{\n"),
              std::string::npos)
        << source;
    EXPECT_EQ(compile_c(source, "draw_sky").exit_status, 0);
}

TEST(EmitC, TextureNamesThatAreNotCIdentifiersAreSpeltAsMembers) {
    Plan plan;
    plan.textures = {"light map", "int", "2x", "light_map"};
    TextureStage stage;
    stage.texture = "light map";
    Pass pass;
    pass.stages = {stage};
    plan.steps.emplace_back(std::in_place_type<Pass>, pass);
    std::string source = emit_c(plan);
    EXPECT_NE(source.find("    GLuint light_map; /* light map */\n"
                          "    GLuint int_; /* int */\n"
                          "    GLuint t_2x; /* 2x */\n"
                          "    GLuint light_map_2; /* light_map */\n"),
              std::string::npos)
        << source;
    EXPECT_NE(source.find("glBindTexture(GL_TEXTURE_2D, textures->light_map);"), std::string::npos);
    EXPECT_EQ(compile_c(source, "names").exit_status, 0);
}

std::string emit_error(const Plan& plan, const std::string& function_name = "passplan_draw") {
    try {
        emit_c(plan, function_name);
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

TEST(EmitC, WhatGLES11CannotDoIsAnInputError) {
    Plan plan;
    Pass pass;
    pass.blend.enabled = true;
    pass.blend.destination_alpha = BlendFactor::OneMinusConstantAlpha;
    plan.steps.emplace_back(std::in_place_type<Pass>);
    plan.steps.emplace_back(std::in_place_type<Pass>, pass);
    EXPECT_EQ(emit_error(plan), "passplan: error: pass 2 blends with ONE_MINUS_CONSTANT_ALPHA, but GL ES 1.1 has "
                                "no constant blend colour; the C emitter writes GL ES 1.1 calls\n");
    EXPECT_EQ(emit_error(Plan{}, "draw-sky"),
              "passplan: error: 'draw-sky' is not a C identifier, so it cannot name the emitted function\n");
    EXPECT_EQ(emit_error(Plan{}, "int"),
              "passplan: error: 'int' is not a C identifier, so it cannot name the emitted function\n");
}

TEST(EmitC, AnEmptyPlanStillCompiles) {
    std::string source = emit_c(Plan{});
    EXPECT_NE(source.find("GLuint unused; /* this plan reads no texture */"), std::string::npos);
    EXPECT_EQ(compile_c(source, "empty").exit_status, 0);
}

} // namespace
} // namespace passplan::plan
