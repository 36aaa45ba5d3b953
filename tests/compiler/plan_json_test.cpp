#include "compiler/plan_json.hpp"

#include "compiler/compile.hpp"

#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>

// Set PASSPLAN_UPDATE_GOLDEN=1 to rewrite the golden files from the current output (then review
// the diff): the tests still compare, so a run that updates also passes.

namespace passplan::plan {
namespace {

const std::string golden_dir = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/plans";

void expect_golden(const std::string& path, const std::string& actual) {
    if (std::getenv("PASSPLAN_UPDATE_GOLDEN")) write_file_atomically(path, actual);
    EXPECT_EQ(actual, read_file(path)) << path;
}

// "" when the text loads, else the rendered diagnostic.
std::string load_error(const std::string& text, const std::string& where = "p.json") {
    try {
        load_plan(text, where);
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

// The classic two-pass plan for A·B + C·D on gles11: each pass multiplies two textures in two
// units, the second adds its product to the framebuffer with blend ONE, ONE.
Plan ab_plus_cd_plan() {
    auto multiply_pass = [](const std::string& first, const std::string& second) {
        Pass pass;
        TextureStage unit0;
        unit0.texture = first;
        unit0.mode = TexEnvMode::Combine;
        unit0.rgb.function = CombineFunction::Replace;
        unit0.alpha.function = CombineFunction::Replace;
        TextureStage unit1; // GL's default combiner is MODULATE(TEXTURE, PREVIOUS)
        unit1.texture = second;
        unit1.mode = TexEnvMode::Combine;
        pass.stages = {unit0, unit1};
        return pass;
    };
    Plan plan;
    plan.target = "gles11";
    plan.expression = "A*B + C*D";
    plan.textures = {"A", "B", "C", "D"};
    Pass first = multiply_pass("A", "B");
    first.result = "A*B";
    Pass second = multiply_pass("C", "D");
    second.blend.enabled = true;
    second.blend.source_rgb = second.blend.destination_rgb = BlendFactor::One;
    second.blend.source_alpha = second.blend.destination_alpha = BlendFactor::One;
    second.result = "A*B + C*D";
    plan.steps = {first, second};
    return plan;
}

TEST(PlanJson, TheAbPlusCdPlanWritesItsGoldenBytesAndLoadsBack) {
    Plan plan = ab_plus_cd_plan();
    std::string json = plan_to_json(plan);
    expect_golden(golden_dir + "/ab_cd_gles11.json", json);
    EXPECT_EQ(load_plan(json, "ab_cd_gles11.json"), plan);
    EXPECT_EQ(load_plan_file(golden_dir + "/ab_cd_gles11.json"), plan);
}

// The json block that follows `marker` in docs/plan-format.md.
std::string documented_example(const std::string& marker) {
    std::string doc = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/docs/plan-format.md");
    std::size_t at = doc.find(marker);
    if (at == std::string::npos) return "";
    std::size_t begin = doc.find("```json\n", at) + 8;
    return doc.substr(begin, doc.find("```", begin) - begin);
}

TEST(PlanJson, TheDocumentedExamplesAreTheAbPlusCdPlan) {
    EXPECT_EQ(documented_example("<!-- canonical example -->"), plan_to_json(ab_plus_cd_plan()));
    EXPECT_EQ(load_plan(documented_example("<!-- compact example -->"), "plan-format.md"), ab_plus_cd_plan());
}

TEST(PlanJson, FieldsComeInTheDocumentedOrder) {
    std::string json = plan_to_json(ab_plus_cd_plan());
    std::size_t last = 0;
    for (const char* key : {"\"version\": 1", "\"target\"", "\"expression\"", "\"framebuffer\": \"rgba8888\"",
                            "\"rounding\": \"exact\"", "\"depth_bits\"", "\"stencil_bits\"", "\"textures\"",
                            "\"uses_primary_color\"", "\"steps\""}) {
        std::size_t at = json.find(key);
        ASSERT_NE(at, std::string::npos) << key;
        EXPECT_GT(at, last) << key;
        last = at;
    }
    // Colours and short all-scalar objects stay on one line.
    EXPECT_NE(json.find("\"constant\": [0, 0, 0, 0]"), std::string::npos);
    EXPECT_NE(json.find("{\"source\": \"TEXTURE\", \"operand\": \"SRC_COLOR\"}"), std::string::npos);
    EXPECT_NE(json.find("\"alpha_test\": {\"enabled\": false, \"function\": \"ALWAYS\", \"reference\": 0}"),
              std::string::npos);
    EXPECT_EQ(json.back(), '\n');
}

// --- random plans ------------------------------------------------------------------------

class PlanGenerator {
public:
    explicit PlanGenerator(std::uint64_t seed) : random_(seed) {}

    Plan plan() {
        Plan plan;
        plan.target = pick<std::string>({"gles11", "gles11-ext", "gl14", "", "my \"own\" target"});
        plan.expression = pick<std::string>({"A*B + C*D", "lerp(A, B, color) - 0.5", "dot3(T, \\N)", "é × ü", ""});
        plan.framebuffer = pixel_formats[below(std::size(pixel_formats))].format;
        plan.rounding = any<RoundingModel>();
        plan.depth_bits = int(below(33));
        plan.stencil_bits = int(below(33));
        for (const char* name : {"A", "B", "C", "D", "base_map", "light map", "ü"})
            if (below(2)) plan.textures.push_back(name);
        plan.uses_primary_color = below(2);
        readable_ = plan.textures;
        int steps = int(below(7));
        for (int i = 0; i < steps; ++i) {
            std::size_t kind = below(10);
            if (kind < 6) plan.steps.emplace_back(std::in_place_type<Pass>, pass());
            else if (kind < 8) plan.steps.emplace_back(std::in_place_type<Copy>, copy(plan.framebuffer));
            else plan.steps.emplace_back(std::in_place_type<Clear>, clear());
        }
        return plan;
    }

private:
    std::mt19937_64 random_;
    std::vector<std::string> readable_; // inputs and temporaries written so far

    std::size_t below(std::size_t bound) { return std::size_t(random_() % bound); }
    template <class T> T pick(std::initializer_list<T> values) { return values.begin()[below(values.size())]; }
    template <class Enum> Enum any() {
        const auto& table = EnumNames<Enum>::table;
        return table[below(std::size(table))].first;
    }
    Rgba8 colour() { return {std::uint8_t(below(256)), std::uint8_t(below(256)), std::uint8_t(below(256)), std::uint8_t(below(256))}; }
    double unit_double() { return double(random_() >> 11) / double(1ull << 53); }
    std::string text() { return pick<std::string>({"", "A*B", "A*B + C*D", "say \"hi\"\n\ttab\\", "1 − x·y"}); }

    Combiner combiner(bool is_alpha, bool has_texture, int units) {
        Combiner combiner = is_alpha ? default_alpha_combiner() : Combiner{};
        do combiner.function = any<CombineFunction>();
        while (is_alpha && (combiner.function == CombineFunction::Dot3Rgb ||
                            combiner.function == CombineFunction::Dot3Rgba));
        int used = combiner.function == CombineFunction::Replace ? 1
                   : combiner.function == CombineFunction::Interpolate ? 3 : 2;
        for (int i = 0; i < 3; ++i) {
            auto& argument = combiner.arguments[std::size_t(i)];
            do argument.source = any<CombineSource>();
            while (argument.source == CombineSource::Texture && !has_texture);
            argument.unit = argument.source == CombineSource::TextureUnit ? int(below(std::size_t(units))) : 0;
            // The alpha combiner reads only alpha operands; unread arguments may hold anything.
            argument.operand = is_alpha && i < used ? pick({CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha})
                                                    : any<CombineOperand>();
        }
        combiner.scale = pick({1, 2, 4});
        return combiner;
    }

    Pass pass() {
        Pass pass;
        int units = int(below(5));
        for (int unit = 0; unit < units; ++unit) {
            TextureStage stage;
            bool has_texture = !readable_.empty() && below(5) != 0;
            if (has_texture) stage.texture = readable_[below(readable_.size())];
            stage.mode = has_texture ? any<TexEnvMode>() : TexEnvMode::Combine;
            stage.rgb = combiner(false, has_texture, units);
            stage.alpha = combiner(true, has_texture, units);
            if (below(2)) stage.constant = colour();
            pass.stages.push_back(stage);
        }
        if (below(2)) pass.primary_color = colour();
        pass.blend = {bool(below(2)), any<BlendFactor>(), any<BlendFactor>(), any<BlendFactor>(), any<BlendFactor>(),
                      any<BlendEquation>(), any<BlendEquation>(), below(2) ? colour() : Rgba8{0, 0, 0, 0}};
        pass.alpha_test = {bool(below(2)), any<CompareFunction>(), std::uint8_t(below(256))};
        pass.stencil = {bool(below(2)), any<CompareFunction>(), std::uint32_t(random_()), std::uint32_t(random_()),
                        below(2) ? 0xFFFFFFFFu : std::uint32_t(below(256)), any<StencilOp>(), any<StencilOp>(),
                        any<StencilOp>()};
        pass.depth = {bool(below(2)), any<CompareFunction>(), bool(below(2)), (unit_double() - 0.5) * 8,
                      below(2) ? 0.0 : double(int(below(9)) - 4), unit_double()};
        if (below(3) == 0)
            pass.scissor = Scissor{int(below(201)) - 100, int(below(201)) - 100, int(below(1000)), int(below(1000))};
        pass.dither = below(2);
        if (below(3) == 0) pass.logic_op = any<LogicOp>();
        for (auto& channel : pass.color_mask) channel = below(4) != 0;
        pass.result = text();
        return pass;
    }

    Copy copy(PixelFormat framebuffer) {
        Copy copy;
        copy.temporary = pick<std::string>({"T0", "T1", "spill #2"});
        if (framebuffer == PixelFormat::L8) copy.format = TextureFormat::Luminance;
        else if (framebuffer == PixelFormat::A8) copy.format = TextureFormat::Alpha;
        else if (!has_alpha(framebuffer)) copy.format = pick({TextureFormat::Luminance, TextureFormat::Rgb});
        else copy.format = any<TextureFormat>();
        copy.result = text();
        readable_.push_back(copy.temporary);
        return copy;
    }

    Clear clear() {
        Clear clear;
        if (below(2)) clear.color = colour();
        if (below(2)) clear.depth = below(2) ? unit_double() : 1.0;
        if (below(2)) clear.stencil = std::uint32_t(random_());
        return clear;
    }
};

TEST(PlanJson, RandomPlansRoundTripExactlyAndWriteStableBytes) {
    PlanGenerator generator(20240611);
    for (int i = 0; i < 3000; ++i) {
        Plan plan = generator.plan();
        std::string json = plan_to_json(plan);
        Plan loaded;
        ASSERT_NO_THROW(loaded = load_plan(json, "random.json")) << json;
        ASSERT_EQ(loaded, plan) << "plan " << i << ":\n" << json;
        ASSERT_EQ(plan_to_json(loaded), json) << "plan " << i;
    }
}

// The contract with the compiler: whatever plan it makes, the loader takes back unchanged.
TEST(PlanJson, PlansTheCompilerMakesRoundTrip) {
    int plans = 0;
    for (const auto& target_name : compiler::builtin_target_names()) {
        compiler::Target target = compiler::builtin_target(target_name);
        for (const char* expression : {"A*B + C*D", "A*B*C*D", "A - B", "dot3(A, B)", "lerp(A, B, color)",
                                       "1 - A*C", "(A + B) * (C + D)", "A*B + C*D + E*F", "A.a * B"}) {
            Plan plan;
            try {
                plan = compiler::compile(expression, "<expr>", target).plan;
            } catch (const InputError&) {
                continue; // the target cannot compute it
            }
            std::string json = plan_to_json(plan);
            EXPECT_EQ(load_plan(json, "compiled.json"), plan) << target_name << ": " << expression << "\n" << json;
            ++plans;
        }
    }
    EXPECT_GE(plans, 30);
}

// --- omitted fields ----------------------------------------------------------------------

TEST(PlanJson, OmittedFieldsTakeTheDefaultsOfAFreshPlan) {
    Plan loaded = load_plan(R"({"version": 1, "steps": [{"kind": "pass"}, {"kind": "copy", "temporary": "T"},
                                 {"kind": "clear"}]})",
                            "p.json");
    Plan expected;
    Copy copy;
    copy.temporary = "T";
    expected.steps = {Pass{}, copy, Clear{}};
    EXPECT_EQ(loaded, expected);
}

TEST(PlanJson, APartialStageKeepsGLDefaultsForWhatItLeavesOut) {
    Plan loaded = load_plan(R"({"version": 1, "textures": ["A"], "steps": [{"kind": "pass", "stages": [
        {"texture": "A", "mode": "COMBINE",
         "rgb": {"function": "INTERPOLATE", "arguments": [{"operand": "ONE_MINUS_SRC_COLOR"}, {"source": "CONSTANT"}]},
         "alpha": {"scale": 4}}],
        "blend": {"enabled": true, "destination_rgb": "ONE"}, "depth": {"enabled": true}}]})",
                            "p.json");
    const Pass& pass = std::get<Pass>(loaded.steps.at(0));
    TextureStage stage;
    stage.texture = "A";
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = CombineFunction::Interpolate;
    stage.rgb.arguments[0].operand = CombineOperand::OneMinusSrcColor;
    stage.rgb.arguments[1].source = CombineSource::Constant; // operand stays SRC_COLOR
    stage.alpha.scale = 4;
    ASSERT_EQ(pass.stages.size(), 1u);
    EXPECT_EQ(pass.stages[0], stage);
    BlendState blend;
    blend.enabled = true;
    blend.destination_rgb = BlendFactor::One;
    EXPECT_EQ(pass.blend, blend);
    DepthState depth;
    depth.enabled = true;
    EXPECT_EQ(pass.depth, depth);
    EXPECT_EQ(pass.depth.function, CompareFunction::Less);
}

TEST(PlanJson, NullMeansAbsentForOptionalFields) {
    Plan loaded = load_plan(R"({"version": 1, "steps": [
        {"kind": "pass", "primary_color": null, "scissor": null, "logic_op": null},
        {"kind": "clear", "color": null, "depth": null, "stencil": null}]})",
                            "p.json");
    EXPECT_EQ(loaded.steps.at(0), Step(Pass{}));
    EXPECT_EQ(loaded.steps.at(1), Step(Clear{}));
}

TEST(PlanJson, EveryGLNameOfEveryEnumIsAccepted) {
    for (const auto& [factor, name] : EnumNames<BlendFactor>::table) {
        Plan plan = load_plan(R"({"version": 1, "steps": [{"kind": "pass", "blend": {"source_alpha": ")" +
                                  std::string(name) + "\"}}]}",
                              "p.json");
        EXPECT_EQ(std::get<Pass>(plan.steps[0]).blend.source_alpha, factor) << name;
    }
    for (const auto& [op, name] : EnumNames<StencilOp>::table) {
        Plan plan = load_plan(R"({"version": 1, "steps": [{"kind": "pass", "stencil": {"depth_fail": ")" +
                                  std::string(name) + "\"}}]}",
                              "p.json");
        EXPECT_EQ(std::get<Pass>(plan.steps[0]).stencil.depth_fail, op) << name;
    }
    for (const auto& entry : pixel_formats) {
        Plan plan = load_plan(R"({"version": 1, "framebuffer": ")" + std::string(entry.name) + "\"}", "p.json");
        EXPECT_EQ(plan.framebuffer, entry.format) << entry.name;
    }
}

// Fog is written only when a pass has it, every field then, and reads back the same.
TEST(PlanJson, FogRoundTripsAndIsWrittenOnlyWhenOn) {
    Plan plan;
    Pass plain;
    Pass fogged;
    FogState fog;
    fog.mode = FogMode::Linear;
    fog.start = 0.25;
    fog.end = 3;
    fog.density = 0.5;
    fog.color = {10, 20, 30, 40};
    fogged.fog = fog;
    plan.steps = {plain, fogged};
    const std::string json = plan_to_json(plan);
    for (const char* member : {"\"mode\": \"LINEAR\"", "\"start\": 0.25", "\"end\": 3.0", "\"density\": 0.5",
                               "\"color\": [10, 20, 30, 40]"})
        EXPECT_NE(json.find(member), std::string::npos) << member << "\n" << json;
    EXPECT_EQ(json.find("\"fog\""), json.rfind("\"fog\"")); // the first pass writes none
    EXPECT_EQ(load_plan(json, "p.json"), plan);
    // Omitted fields take GL's defaults; null is off.
    const Plan loaded = load_plan(R"({"version": 1, "steps": [{"kind": "pass", "fog": {}}, {"kind": "pass", "fog": null}]})",
                                  "p.json");
    EXPECT_EQ(std::get<Pass>(loaded.steps[0]).fog, FogState{});
    EXPECT_EQ(std::get<Pass>(loaded.steps[0]).fog->mode, FogMode::Exp);
    EXPECT_FALSE(std::get<Pass>(loaded.steps[1]).fog.has_value());
    // end = start is fine for the modes that do not read them.
    EXPECT_EQ(load_error(R"({"version": 1, "steps": [{"kind": "pass", "fog": {"mode": "EXP", "start": 1, "end": 1}}]})"), "");
}

TEST(PlanJson, TextureFormatsRoundTripAndAreWrittenOnlyWhenSome) {
    Plan plan;
    plan.textures = {"A", "B"};
    EXPECT_EQ(plan_to_json(plan).find("texture_formats"), std::string::npos);
    plan.texture_formats = {{"A", TextureFormat::Rgb}, {"B", TextureFormat::LuminanceAlpha}};
    const std::string json = plan_to_json(plan);
    EXPECT_NE(json.find("\"texture_formats\": {\"A\": \"RGB\", \"B\": \"LUMINANCE_ALPHA\"}"), std::string::npos) << json;
    EXPECT_EQ(load_plan(json, "p.json"), plan);
    EXPECT_EQ(load_error(R"({"version": 1, "textures": ["A"], "texture_formats": ["A"]})"),
              "p.json:1:54: error: 'texture_formats' must be an object of input names and base formats, not an array\n"
              "{\"version\": 1, \"textures\": [\"A\"], \"texture_formats\": [\"A\"]}\n"
              "                                                     ^\n");
    EXPECT_EQ(load_error(R"({"version": 1, "textures": ["A"], "texture_formats": {"B": "RGB"}})"),
              "p.json:1:60: error: 'texture_formats' names 'B', which is not one of the plan's textures\n"
              "{\"version\": 1, \"textures\": [\"A\"], \"texture_formats\": {\"B\": \"RGB\"}}\n"
              "                                                           ^\n");
    EXPECT_NE(load_error(R"({"version": 1, "textures": ["A"], "texture_formats": {"A": "RGB8"}})").find("unknown"),
              std::string::npos);
}

// --- bad plans ---------------------------------------------------------------------------

// Every file in tests/golden/plans/bad/ gives exactly the diagnostic in its .expected file.
TEST(PlanJson, EveryBadPlanGivesItsGoldenDiagnostic) {
    int cases = 0;
    for (const auto& entry : std::filesystem::directory_iterator(golden_dir + "/bad")) {
        if (entry.path().extension() != ".json") continue;
        std::string name = entry.path().filename().string();
        std::string expected_path = (entry.path().parent_path() / (entry.path().stem().string() + ".expected")).string();
        std::string actual = load_error(read_file(entry.path().string()), name);
        EXPECT_NE(actual, "") << name << " loads, but should not";
        expect_golden(expected_path, actual);
        ++cases;
    }
    EXPECT_EQ(cases, 47);
}

TEST(PlanJson, UnknownFieldsPointAtTheirName) {
    EXPECT_EQ(load_error("{\"version\": 1,\n \"stpes\": []}"),
              "p.json:2:2: error: unknown field 'stpes' in a plan; did you mean 'steps'? (accepted: version, target, "
              "expression, framebuffer, rounding, depth_bits, stencil_bits, textures, uses_primary_color, texture_formats or steps)\n"
              " \"stpes\": []}\n"
              " ^\n");
    EXPECT_EQ(load_error("{\"version\": 1, \"zzz\": 0}"),
              "p.json:1:16: error: unknown field 'zzz' in a plan (accepted: version, target, expression, "
              "framebuffer, rounding, depth_bits, stencil_bits, textures, uses_primary_color, texture_formats or steps)\n"
              "{\"version\": 1, \"zzz\": 0}\n"
              "               ^\n");
}

TEST(PlanJson, SyntaxErrorsAreLocatedToo) {
    EXPECT_EQ(load_error("{\"version\": 1,}"),
              "p.json:1:15: error: expected a member name in double quotes\n{\"version\": 1,}\n              ^\n");
}

TEST(PlanJson, LoadPlanFileNamesThePath) {
    std::string path = golden_dir + "/bad/unknown_step_kind.json";
    try {
        load_plan_file(path);
        FAIL() << "loaded";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().where, path);
    }
    try {
        load_plan_file(golden_dir + "/no_such_plan.json");
        FAIL() << "loaded";
    } catch (const InputError& error) {
        EXPECT_NE(error.diagnostic().message.find("no_such_plan.json"), std::string::npos)
            << error.diagnostic().message;
    }
}

} // namespace
} // namespace passplan::plan
