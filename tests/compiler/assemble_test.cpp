// Assembly against hand-derived plans: how the RGB and alpha schedules pair into passes,
// what each pass sets, how temporaries are named, and which inputs the plan binds.
#include "compiler/assemble.hpp"

#include "compiler/compile.hpp"

#include <gtest/gtest.h>

namespace passplan::compiler {
namespace {

// Schedules `expression` on `target` and assembles the plan, as compile() does.
plan::Plan assembled(const std::string& target_name, const std::string& expression) {
    ir::Graph graph = lower_source(expression, "<expr>");
    const Target target = builtin_target(target_name);
    Scheduler scheduler(graph, target);
    const std::optional<Schedule> rgb = scheduler.schedule(graph.output.rgb, ChannelGroup::Rgb);
    const std::optional<Schedule> alpha = scheduler.schedule(graph.output.alpha, ChannelGroup::Alpha);
    EXPECT_TRUE(rgb && alpha) << expression;
    return assemble(graph, target, *rgb, &*alpha).plan;
}

// A step as "pass: (A * B)" or "copy t0: (B * C)".
std::vector<std::string> step_texts(const plan::Plan& plan) {
    std::vector<std::string> texts;
    for (const plan::Step& step : plan.steps) {
        if (const auto* pass = std::get_if<plan::Pass>(&step)) texts.push_back("pass: " + pass->result);
        else if (const auto* copy = std::get_if<plan::Copy>(&step)) texts.push_back("copy " + copy->temporary + ": " + copy->result);
        else texts.push_back("clear");
    }
    return texts;
}

const plan::Pass& pass_at(const plan::Plan& plan, std::size_t index) { return std::get<plan::Pass>(plan.steps.at(index)); }

using Texts = std::vector<std::string>;

TEST(Assemble, AProductIsOnePassSharedByRgbAndAlpha) {
    const plan::Plan plan = assembled("gles11", "AB");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: (A * B)"}));
    const plan::Pass& pass = pass_at(plan, 0);
    ASSERT_EQ(pass.stages.size(), 2u);
    EXPECT_EQ(pass.stages[0].texture, "A");
    EXPECT_EQ(pass.stages[0].mode, TexEnvMode::Combine);
    EXPECT_EQ(pass.stages[0].rgb.function, CombineFunction::Replace);
    EXPECT_EQ(pass.stages[0].alpha.function, CombineFunction::Replace);
    EXPECT_EQ(pass.stages[1].texture, "B");
    EXPECT_EQ(pass.stages[1].rgb.function, CombineFunction::Modulate);
    EXPECT_EQ(pass.stages[1].rgb.arguments[0].source, CombineSource::Previous);
    EXPECT_EQ(pass.stages[1].rgb.arguments[1].source, CombineSource::Texture);
    EXPECT_EQ(pass.stages[1].alpha.function, CombineFunction::Modulate);
    EXPECT_FALSE(pass.blend.enabled);
    EXPECT_EQ(pass.color_mask, (std::array<bool, 4>{true, true, true, true}));
    EXPECT_FALSE(pass.primary_color);
    EXPECT_EQ(plan.textures, (Texts{"A", "B"}));
    EXPECT_FALSE(plan.uses_primary_color);
    EXPECT_EQ(plan.target, "gles11");
}

TEST(Assemble, ASumOfProductsBlendsTheSecondPassOntoTheFirst) {
    const plan::Plan plan = assembled("gles11", "AB + CD");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: (A * B)", "pass: ((A * B) + (C * D))"}));
    EXPECT_FALSE(pass_at(plan, 0).blend.enabled);
    const plan::BlendState& blend = pass_at(plan, 1).blend;
    EXPECT_TRUE(blend.enabled);
    EXPECT_EQ(blend.source_rgb, BlendFactor::One);
    EXPECT_EQ(blend.destination_rgb, BlendFactor::One);
    EXPECT_EQ(blend.equation_rgb, BlendEquation::Add);
    EXPECT_EQ(pass_at(plan, 1).stages[0].texture, "C");
    EXPECT_EQ(pass_at(plan, 1).stages[1].texture, "D");
    EXPECT_EQ(plan.textures, (Texts{"A", "B", "C", "D"}));
}

TEST(Assemble, ASumOfTwoTexturesIsOnePassOnEveryCombineTarget) {
    for (const char* target : {"gles11", "gl13"}) {
        const plan::Plan plan = assembled(target, "A + B");
        EXPECT_EQ(step_texts(plan), (Texts{"pass: (A + B)"})) << target;
        EXPECT_EQ(pass_at(plan, 0).stages.size(), 2u) << target;
        EXPECT_EQ(pass_at(plan, 0).stages[1].rgb.function, CombineFunction::Add) << target;
    }
}

TEST(Assemble, FourUnitsTakeAProductOfFourInOnePass) {
    const plan::Plan plan = assembled("gl13", "ABCD");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: (((A * B) * C) * D)"}));
    EXPECT_EQ(plan::summarize(plan).stages, 4);
}

TEST(Assemble, ASumOfProductsTakesTwoPassesEvenWithFourUnits) {
    // A chain combines one computed value with leaves, so C·D cannot join A·B's chain.
    const plan::Plan plan = assembled("gl13", "AB + CD");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: (A * B)", "pass: ((A * B) + (C * D))"}));
}

TEST(Assemble, ASpillIsACopyToANamedTemporary) {
    // BC takes both units and ADD-only blending cannot subtract: BC goes to t0 first.
    const plan::Plan plan = assembled("gles11", "A - BC");
    // A pass's result is the value it leaves, in the expression's terms.
    EXPECT_EQ(step_texts(plan), (Texts{"pass: (B * C)", "copy t0: (B * C)", "pass: (A - (B * C))"}));
    const plan::Pass& last = pass_at(plan, 2);
    std::vector<std::string> bound;
    for (const auto& stage : last.stages) bound.push_back(stage.texture);
    EXPECT_EQ(bound, (Texts{"A", "t0"}));
    EXPECT_EQ(std::get<plan::Copy>(plan.steps[1]).format, TextureFormat::Rgba);
    EXPECT_EQ(plan.textures, (Texts{"A", "B", "C"})); // t0 is made, not bound
}

TEST(Assemble, HalvesThatCannotShareAPassWriteTheirOwnChannels) {
    // AB fills both units of gles11 and the alpha reads C: no unit is left for it.
    const plan::Plan plan = assembled("gles11", "out.rgb = AB; out.a = C;");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: rgb: (A * B)", "pass: alpha: C"}));
    EXPECT_EQ(pass_at(plan, 0).color_mask, (std::array<bool, 4>{true, true, true, false}));
    EXPECT_EQ(pass_at(plan, 1).color_mask, (std::array<bool, 4>{false, false, false, true}));
    EXPECT_EQ(plan.textures, (Texts{"A", "B", "C"}));
}

TEST(Assemble, HalvesThatFitShareOnePass) {
    const plan::Plan plan = assembled("gles11", "out.rgb = A; out.a = B.a;");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: rgb: A; alpha: B.a"}));
    EXPECT_EQ(pass_at(plan, 0).stages.size(), 2u);
}

TEST(Assemble, AConstantIsThePrimaryColourOfItsPass) {
    const plan::Plan plan = assembled("gles11", "0.5");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: 0.5"}));
    EXPECT_TRUE(pass_at(plan, 0).stages.empty());
    EXPECT_EQ(pass_at(plan, 0).primary_color, (plan::Rgba8{128, 128, 128, 128}));
    EXPECT_FALSE(plan.uses_primary_color);
}

TEST(Assemble, TheColourAloneIsBound) {
    const plan::Plan plan = assembled("gles11", "color");
    EXPECT_EQ(step_texts(plan), (Texts{"pass: color"}));
    EXPECT_TRUE(plan.uses_primary_color);
    EXPECT_TRUE(plan.textures.empty());
}

} // namespace
} // namespace passplan::compiler
