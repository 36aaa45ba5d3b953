#include "compiler/emit_text.hpp"

#include "compiler/plan_json.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

// Set PASSPLAN_UPDATE_GOLDEN=1 to rewrite the golden listings from the current output.

namespace passplan::plan {
namespace {

const std::string golden_dir = std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/plans";

void expect_golden(const std::string& path, const std::string& actual) {
    if (std::getenv("PASSPLAN_UPDATE_GOLDEN")) write_file_atomically(path, actual);
    EXPECT_EQ(actual, read_file(path)) << path;
}

// Every sample plan tests/golden/plans/NAME.json lists as NAME.txt.
TEST(EmitText, EverySamplePlanListsAsItsGoldenFile) {
    int samples = 0;
    for (const auto& entry : std::filesystem::directory_iterator(golden_dir)) {
        if (entry.path().extension() != ".json") continue;
        std::string listing = emit_text(load_plan_file(entry.path().string()));
        expect_golden((entry.path().parent_path() / (entry.path().stem().string() + ".txt")).string(), listing);
        ++samples;
    }
    EXPECT_EQ(samples, 5);
}

TEST(EmitText, TheDocumentedListingIsCurrent) {
    std::string doc = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/docs/plan-format.md");
    std::string listing = emit_text(load_plan_file(golden_dir + "/ab_cd_gles11.json"));
    EXPECT_NE(doc.find("```\n" + listing + "```\n"), std::string::npos) << listing;
}

Plan one_pass(const Pass& pass) {
    Plan plan;
    plan.target = "gles11";
    plan.expression = "x";
    plan.textures = {"A"};
    plan.steps = {pass};
    return plan;
}

TEST(EmitText, ADefaultPassShowsNoStateAtAll) {
    Pass pass;
    pass.result = "color";
    Plan plan = one_pass(pass);
    plan.textures.clear();
    plan.uses_primary_color = true;
    EXPECT_EQ(emit_text(plan), "expression    x\n"
                               "target        gles11 (rgba8888, exact rounding)\n"
                               "inputs        color\n"
                               "\n"
                               "pass 1 → framebuffer\n"
                               "  units       none (primary colour only)\n"
                               "  result      color\n"
                               "\n"
                               "1 pass, 0 copies, 0 stages, 1 sync point\n");
}

TEST(EmitText, MatchingRgbAndAlphaCombinersShareOneLine) {
    TextureStage stage;
    stage.texture = "A";
    stage.mode = TexEnvMode::Combine;
    stage.rgb.arguments[1] = {CombineSource::Previous, 0, CombineOperand::OneMinusSrcAlpha};
    stage.alpha.arguments[1] = {CombineSource::Previous, 0, CombineOperand::OneMinusSrcAlpha};
    stage.rgb.scale = stage.alpha.scale = 2;
    Pass pass;
    pass.stages = {stage};
    EXPECT_NE(emit_text(one_pass(pass)).find("  unit 0      A  rgba   MODULATE(TEXTURE, 1-PREVIOUS.a) ×2\n"),
              std::string::npos);

    pass.stages[0].alpha.scale = 1; // now they differ
    std::string listing = emit_text(one_pass(pass));
    EXPECT_NE(listing.find("  unit 0      A  rgb    MODULATE(TEXTURE, 1-PREVIOUS.a) ×2\n"
                           "                 alpha  MODULATE(TEXTURE, 1-PREVIOUS)\n"),
              std::string::npos)
        << listing;
}

TEST(EmitText, TheConstantShowsWhenAUnitReadsIt) {
    TextureStage stage;
    stage.texture = "A";
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = CombineFunction::Replace;
    stage.rgb.arguments[0].source = CombineSource::Constant;
    Pass pass;
    pass.stages = {stage};
    EXPECT_NE(emit_text(one_pass(pass)).find("                 const  (0, 0, 0, 0)\n"), std::string::npos);
    pass.stages[0].rgb.arguments[0].source = CombineSource::Texture;
    EXPECT_EQ(emit_text(one_pass(pass)).find("const"), std::string::npos);
}

TEST(EmitText, BlendEquationsReadAsFormulas) {
    Pass pass;
    pass.blend.enabled = true;
    pass.blend.source_rgb = pass.blend.source_alpha = BlendFactor::SrcAlpha;
    pass.blend.destination_rgb = pass.blend.destination_alpha = BlendFactor::OneMinusSrcAlpha;
    EXPECT_NE(emit_text(one_pass(pass)).find("  blend       src·SRC_ALPHA + dst·ONE_MINUS_SRC_ALPHA\n"),
              std::string::npos);
    pass.blend.equation_alpha = BlendEquation::Max;
    pass.blend.equation_rgb = BlendEquation::ReverseSubtract;
    std::string listing = emit_text(one_pass(pass));
    EXPECT_NE(listing.find("  blend       rgb    dst·ONE_MINUS_SRC_ALPHA - src·SRC_ALPHA\n"
                           "              alpha  max(src, dst)\n"),
              std::string::npos)
        << listing;
}

TEST(EmitText, TheSummaryCountsInTheSingularToo) {
    Plan plan = one_pass(Pass{});
    TextureStage stage;
    stage.texture = "A";
    std::get<Pass>(plan.steps[0]).stages = {stage};
    Copy copy;
    copy.temporary = "T0";
    plan.steps.push_back(copy);
    std::string listing = emit_text(plan);
    EXPECT_EQ(listing.substr(listing.rfind('\n', listing.size() - 2) + 1), "1 pass, 1 copy, 1 stage, 2 sync points\n");
}

} // namespace
} // namespace passplan::plan
