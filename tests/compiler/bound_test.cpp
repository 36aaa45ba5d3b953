// The static bound on small plans whose worst cases are known exactly; soundness over random
// plans against the runtime is tests/runtime/bound_soundness_test.cpp.

#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/target.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

namespace passplan::compiler {
namespace {

plan::TextureStage combine_stage(const std::string& texture, CombineFunction function,
                                 std::array<plan::CombineArgument, 3> arguments, int scale = 1) {
    plan::TextureStage stage;
    stage.texture = texture;
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = function;
    stage.rgb.arguments = arguments;
    stage.rgb.scale = scale;
    stage.alpha = plan::default_alpha_combiner();
    stage.alpha.function = CombineFunction::Replace;
    stage.alpha.arguments[0] = {CombineSource::Texture, 0, CombineOperand::SrcAlpha};
    return stage;
}

const plan::CombineArgument texture{CombineSource::Texture, 0, CombineOperand::SrcColor};
const plan::CombineArgument previous{CombineSource::Previous, 0, CombineOperand::SrcColor};

plan::Pass replace_pass(const std::string& name) {
    plan::Pass pass;
    pass.stages.push_back(combine_stage(name, CombineFunction::Replace, {texture, previous, previous}));
    return pass;
}

TEST(Bound, ABPlusCDOnGles11IsTwoProductRoundingsUnderExact) {
    const Compiled compiled = compile("AB + CD", "<expr>", builtin_target("gles11"));
    const ErrorBound bound = bound_plan(compiled.plan, bound_facts_for(compiled.graph, compiled.meaning));
    ASSERT_EQ(bound.steps.size(), 2u);
    EXPECT_DOUBLE_EQ(bound.steps[0].bound_lsb, 127.0 / 255.0);
    EXPECT_DOUBLE_EQ(bound.steps[1].bound_lsb, 254.0 / 255.0);
    EXPECT_DOUBLE_EQ(bound.max_lsb, 254.0 / 255.0);
    EXPECT_EQ(bound.saturation_lsb, 0.0);
    EXPECT_EQ(bound.constant_lsb, 0.0);
    EXPECT_FALSE(bound.steps[0].may_saturate);
    EXPECT_TRUE(bound.steps[1].may_saturate); // AB + CD may exceed 1: clamped once, as the meaning is
    EXPECT_EQ(bound.steps[0].rounding_steps, 1);
    EXPECT_EQ(bound.steps[1].rounding_steps, 1); // ONE·s + ONE·d of codes rounds nothing
    ASSERT_EQ(bound.attribution.size(), 2u);
    EXPECT_DOUBLE_EQ(bound.attribution[0].lsb, 127.0 / 255.0);
    EXPECT_EQ(bound.sources[bound.attribution[0].source].description, "step 1 (pass 1), unit 1: MODULATE rounds");
    EXPECT_EQ(bound.sources[bound.attribution[1].source].description, "step 2 (pass 2), unit 1: MODULATE rounds");
}

// M3G adds by ALPHA_ADD (SRC_ALPHA, ONE) with a source alpha of code 255: s·255 + d·255 is a
// whole code, as ONE, ONE's is, so the bound is gles11's two product roundings.
TEST(Bound, AnAddBySourceAlphaOfOneRoundsNothing) {
    const Compiled m3g = compile("out.rgb = AB + CD;", "<expr>", builtin_target("m3g"));
    const auto& second = std::get<plan::Pass>(m3g.plan.steps[1]);
    ASSERT_EQ(std::pair(second.blend.source_rgb, second.blend.destination_rgb), std::pair(BlendFactor::SrcAlpha, BlendFactor::One));
    const ErrorBound bound = bound_plan(m3g.plan, bound_facts_for(m3g.graph, m3g.meaning));
    ASSERT_EQ(bound.steps.size(), 2u);
    EXPECT_NEAR(bound.steps[1].bound_lsb, 254.0 / 255.0, 1e-8); // and the vertex alpha's 1 as a constant
    EXPECT_EQ(bound.steps[1].rounding_steps, 1);
    // An RGBA input's alpha could be anything: then the product by it rounds.
    plan::Plan rgba = m3g.plan;
    rgba.texture_formats.clear();
    EXPECT_GT(bound_plan(rgba, bound_facts_for(m3g.graph, m3g.meaning)).max_lsb, 1.0);
}

// dot3(A, B) on a crossbar target is DOT3_RGBA on unit 0 (reading unit 1's texture), then
// REPLACE(PREVIOUS) on unit 1: the pass-through clamps nothing the DOT3 did not, so the bound
// is the DOT3's rounding alone, as on gles11 where the DOT3 is the last unit.
TEST(Bound, APassThroughAfterAClampingUnitClampsNothingNew) {
    for (const char* target : {"gles11", "gles11-ext"}) {
        const Compiled compiled = compile("dot3(A, B)", "<expr>", builtin_target(target));
        const ErrorBound bound = bound_plan(compiled.plan, bound_facts_for(compiled.graph, compiled.meaning));
        EXPECT_DOUBLE_EQ(bound.max_lsb, 127.0 / 255.0) << target;
        EXPECT_EQ(bound.saturation_lsb, 0.0) << target;
    }
}

TEST(Bound, APassWhoseExactValueStaysInTheUnitIntervalCannotSaturate) {
    // lerp(A, B, C)·D on gles11: (1 − C)·A, then C·B added by (ONE, ONE), then ×D. Over the
    // plan alone the sum of two products lies in [0, 2]; its meaning, lerp(A, B, C), lies in
    // [0, 1], so clamping it loses nothing: three roundings of half an LSB (0.498 each, the
    // last one's scaled by D ≤ 1), no saturation.
    const Compiled compiled = compile("lerp(A, B, C) * D", "<expr>", builtin_target("gles11"));
    ASSERT_EQ(compiled.plan.steps.size(), 3u);
    ASSERT_EQ(compiled.meaning.steps.size(), 3u);
    const ErrorBound alone = bound_plan(compiled.plan, bound_facts_for(compiled.graph));
    EXPECT_EQ(alone.saturation_lsb, 255.0);
    const ErrorBound bound = bound_plan(compiled.plan, bound_facts_for(compiled.graph, compiled.meaning));
    EXPECT_EQ(bound.saturation_lsb, 0.0);
    EXPECT_NEAR(bound.max_lsb, 3 * 127.0 / 255.0, 1e-9);
    EXPECT_FALSE(bound.steps[1].may_saturate);
}

TEST(Bound, StepValuesCoverEveryWrittenChannelAndTemporariesTheirValues) {
    // A − BC on gles11 spills BC: pass, copy, pass. The copy writes nothing; the temporary
    // (one copy for the RGB and the alpha half) has BC's range, [0, 1], so the last pass's
    // exact value A − BC lies in [−1, 1].
    const Compiled compiled = compile("A - BC", "<expr>", builtin_target("gles11"));
    ASSERT_EQ(compiled.meaning.steps.size(), compiled.plan.steps.size());
    ASSERT_EQ(compiled.meaning.temporaries.size(), 2u);
    const BoundFacts facts = bound_facts_for(compiled.graph, compiled.meaning);
    for (std::size_t step = 0; step < compiled.plan.steps.size(); ++step) {
        const bool is_pass = std::holds_alternative<plan::Pass>(compiled.plan.steps[step]);
        EXPECT_EQ(facts.step_values.count(step), is_pass ? 1u : 0u) << step;
    }
    const auto& last = facts.step_values.at(compiled.plan.steps.size() - 1);
    for (int channel = 0; channel < 4; ++channel)
        EXPECT_EQ(last[std::size_t(channel)], (std::pair<double, double>{-1.0, 1.0})) << channel;

    // (AB + CD)(EF + GH): a temporary holds one sum, in [0, 2] (not a texture's [0, 1]), so
    // the product the last pass leaves lies in [0, 4].
    const Compiled spilled = compile("(AB + CD)(EF + GH)", "<expr>", builtin_target("gles11"));
    ASSERT_FALSE(spilled.meaning.temporaries.empty());
    const BoundFacts spilled_facts = bound_facts_for(spilled.graph, spilled.meaning);
    EXPECT_EQ(spilled_facts.step_values.at(spilled.plan.steps.size() - 1)[0], (std::pair<double, double>{0.0, 4.0}));
}

TEST(Bound, LlvmpipeOverChargesBothMulNormTerms) {
    plan::Plan plan;
    plan.steps.push_back(replace_pass("A"));
    plan::Pass over = replace_pass("B");
    over.blend.enabled = true;
    over.blend.source_rgb = over.blend.source_alpha = BlendFactor::SrcAlpha;
    over.blend.destination_rgb = over.blend.destination_alpha = BlendFactor::OneMinusSrcAlpha;
    plan.steps.push_back(over);
    EXPECT_DOUBLE_EQ(bound_plan(plan, RoundingModel::Llvmpipe, PixelFormat::Rgba8888).channel_lsb[0], 256.0 / 255.0);
    EXPECT_DOUBLE_EQ(bound_plan(plan, RoundingModel::Exact, PixelFormat::Rgba8888).channel_lsb[0], 127.0 / 255.0);
    EXPECT_DOUBLE_EQ(bound_plan(plan, RoundingModel::Truncate, PixelFormat::Rgba8888).channel_lsb[0], 254.0 / 255.0);
}

TEST(Bound, Rgb565StoresInTheFormatsOwnLsb) {
    plan::Plan plan;
    plan.steps.push_back(replace_pass("A"));
    const ErrorBound nearest = bound_plan(plan, RoundingModel::Exact, PixelFormat::Rgb565);
    EXPECT_DOUBLE_EQ(nearest.channel_lsb[0], 127.0 / 255.0); // k·31/255 to nearest
    EXPECT_DOUBLE_EQ(nearest.channel_lsb[1], 42.0 / 85.0);   // k·63/255 = k·21/85
    EXPECT_EQ(nearest.channel_lsb[3], 0.0);                  // not stored
    const ErrorBound dropped = bound_plan(plan, RoundingModel::Llvmpipe, PixelFormat::Rgb565);
    EXPECT_NEAR(dropped.channel_lsb[0], 217.0 / 255.0, 1e-12); // k >> 3: at k = 7, 7·31/255
}

TEST(Bound, SwrastScalesItsRoundedProduct) {
    plan::Plan plan;
    plan::Pass pass = replace_pass("A");
    pass.stages.push_back(combine_stage("B", CombineFunction::Modulate, {previous, texture, previous}, 4));
    plan.steps.push_back(pass);
    EXPECT_DOUBLE_EQ(bound_plan(plan, RoundingModel::Swrast, PixelFormat::Rgba8888).channel_lsb[0], 4 * 254.0 / 255.0);
    EXPECT_DOUBLE_EQ(bound_plan(plan, RoundingModel::Exact, PixelFormat::Rgba8888).channel_lsb[0], 127.0 / 255.0);
}

TEST(Bound, AnIntermediateThatClampsIsSaturationAtItsUnit) {
    // (A + B) − C: A + B may reach 2 and clamps at unit 0 although the meaning does not.
    plan::Plan plan;
    plan::Pass pass = replace_pass("A");
    pass.stages[0] = combine_stage("A", CombineFunction::Add, {texture, {CombineSource::TextureUnit, 1, CombineOperand::SrcColor}, previous});
    pass.stages.push_back(combine_stage("B", CombineFunction::Replace, {previous, previous, previous}));
    pass.stages.push_back(combine_stage("C", CombineFunction::Subtract, {previous, texture, previous}));
    plan.steps.push_back(pass);
    const ErrorBound bound = bound_plan(plan, RoundingModel::Exact, PixelFormat::Rgba8888);
    EXPECT_EQ(bound.rounding_lsb, 0.0);
    EXPECT_DOUBLE_EQ(bound.saturation_lsb, 255.0);
    // Unit 1 passes the value on (its clamp changes nothing more); unit 2's is the final one.
    ASSERT_EQ(bound.saturation_sites.size(), 3u);
    EXPECT_EQ(bound.saturation_sites[0].unit, 0);
    EXPECT_DOUBLE_EQ(bound.saturation_sites[0].distance_lsb, 255.0);
    EXPECT_EQ(bound.saturation_sites[1].unit, 1);
    EXPECT_EQ(bound.saturation_sites[2].unit, 2);
    // Clamping commutes with unit 1's REPLACE, so the clamp that costs is charged to the last
    // unit before the SUBTRACT, with which it does not commute.
    ASSERT_EQ(bound.attribution.size(), 1u);
    EXPECT_EQ(bound.sources[bound.attribution[0].source].description,
              "step 1 (pass 1), unit 1 (REPLACE) may leave [0,1] and clamp");
    // A + B + C instead: every clamp is at the top and commutes with the final one.
    plan.steps[0] = pass;
    std::get<plan::Pass>(plan.steps[0]).stages[2].rgb.function = CombineFunction::Add;
    EXPECT_EQ(bound_plan(plan, RoundingModel::Exact, PixelFormat::Rgba8888).saturation_lsb, 0.0);
}

TEST(Bound, ConstantsCountHalfAnLsbUnlessTheGraphSaysLess) {
    const Compiled compiled = compile("lerp(A, B, 0.25)", "<expr>", builtin_target("gles11"));
    EXPECT_NEAR(bound_facts_for(compiled.graph).constant_error_lsb, 0.25, 1e-6);
    EXPECT_GT(bound_plan(compiled.plan).constant_lsb, bound_plan(compiled.plan, bound_facts_for(compiled.graph)).constant_lsb);
    // 0 and 1 are stored exactly (codes 0 and 255): a graph with no other constant has none off.
    EXPECT_EQ(bound_facts_for(compile("AB", "<expr>", builtin_target("gles11")).graph).constant_error_lsb, 0.0);
    EXPECT_EQ(bound_facts_for(compile("1 - A*B", "<expr>", builtin_target("gles11")).graph).constant_error_lsb, 0.0);
}

TEST(Bound, APlanTheRuntimeRejectsIsAnInputError) {
    plan::Plan plan;
    plan::Pass pass;
    pass.stages.push_back(combine_stage("", CombineFunction::Replace, {texture, previous, previous}));
    plan.steps.push_back(pass);
    try {
        bound_plan(plan);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_STREQ(error.what(),
                     "passplan: error: step 1 (pass 1), unit 0: reads TEXTURE but the stage names no texture\n");
    }
}

} // namespace
} // namespace passplan::compiler
