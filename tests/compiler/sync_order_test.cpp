// The order of a plan's independent pieces (compiler/sync_order.hpp): a pass does not read a
// temporary right after its copy where another piece can run in between, and every
// dependency between pieces keeps its order.
#include "compiler/sync_order.hpp"

#include "compiler/compile.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace passplan::compiler {
namespace {

// A pass of `textures` (unit 0 REPLACE, then MODULATE), blended ONE + ONE when `blended`.
plan::Step pass(std::vector<std::string> textures, std::string result, bool blended = false) {
    plan::Pass pass;
    for (std::string& texture : textures) {
        plan::TextureStage stage;
        stage.texture = std::move(texture);
        stage.mode = pass.stages.empty() ? TexEnvMode::Replace : TexEnvMode::Modulate;
        pass.stages.push_back(std::move(stage));
    }
    pass.blend.enabled = blended;
    pass.blend.destination_rgb = pass.blend.destination_alpha = blended ? BlendFactor::One : BlendFactor::Zero;
    pass.result = std::move(result);
    return pass;
}

plan::Step copy(std::string temporary) {
    plan::Copy copy;
    copy.temporary = std::move(temporary);
    return copy;
}

// Each step as its pass's result or "copy t".
std::vector<std::string> texts(const plan::Plan& plan) {
    std::vector<std::string> result;
    for (const plan::Step& step : plan.steps) {
        if (const auto* p = std::get_if<plan::Pass>(&step)) result.push_back(p->result);
        else result.push_back("copy " + std::get<plan::Copy>(step).temporary);
    }
    return result;
}

// A meaning whose step i is tagged with node i, so that its order can be followed.
PlanMeaning tagged(const plan::Plan& plan) {
    PlanMeaning meaning;
    for (std::size_t i = 0; i < plan.steps.size(); ++i) meaning.steps.push_back({ir::NodeId(i), std::nullopt});
    return meaning;
}

using Texts = std::vector<std::string>;

TEST(SyncOrder, AnIndependentPieceRunsBetweenACopyAndItsReader) {
    plan::Plan plan;
    plan.steps = {pass({"A", "B"}, "AB"), copy("t0"), pass({"C", "D"}, "CD"), copy("t1"),
                  pass({"M", "t1"}, "M t1"), pass({"N", "t0"}, "N t0", true)};
    PlanMeaning meaning = tagged(plan);
    EXPECT_EQ(copies_read_at_once(plan), 1);
    order_for_sync(plan, meaning);
    EXPECT_EQ(texts(plan), (Texts{"CD", "copy t1", "AB", "copy t0", "M t1", "N t0"}));
    EXPECT_EQ(copies_read_at_once(plan), 0);
    // The meaning follows its steps.
    const std::vector<std::size_t> from = {2, 3, 0, 1, 4, 5};
    for (std::size_t i = 0; i < from.size(); ++i) EXPECT_EQ(meaning.steps[i].rgb, ir::NodeId(from[i]));
}

TEST(SyncOrder, APieceThatReadsWhatAnotherCopiedStaysAfterIt) {
    plan::Plan plan;
    plan.steps = {pass({"A", "B"}, "AB"), copy("t0"), pass({"t0", "C"}, "t0 C"), copy("t1"), pass({"t1", "D"}, "t1 D")};
    const plan::Plan planned = plan;
    PlanMeaning meaning = tagged(plan);
    order_for_sync(plan, meaning);
    EXPECT_EQ(plan, planned); // every piece reads the one before it: nothing can move
}

TEST(SyncOrder, AReusedTemporaryIsWrittenAgainOnlyAfterItsLastReader) {
    // t0 holds AB for the second piece, then CD (its name reused) for the last; the third
    // piece may not move before the second, which would read CD instead of AB.
    plan::Plan plan;
    plan.steps = {pass({"A", "B"}, "AB"), copy("t0"),           pass({"E", "t0"}, "E t0"),
                  copy("t1"),              pass({"C", "D"}, "CD"), copy("t0"),
                  pass({"t0", "F"}, "t0 F"), pass({"t1", "G"}, "t1 G", true)};
    const plan::Plan planned = plan;
    PlanMeaning meaning = tagged(plan);
    EXPECT_EQ(copies_read_at_once(plan), 2);
    order_for_sync(plan, meaning);
    EXPECT_EQ(plan, planned);
}

TEST(SyncOrder, PlansWithTestsOrMasksKeepTheirOrder) {
    plan::Plan plan;
    plan.steps = {pass({"A", "B"}, "AB"), copy("t0"), pass({"C", "D"}, "CD"), copy("t1"),
                  pass({"M", "t1"}, "M t1"), pass({"N", "t0"}, "N t0", true)};
    for (int change = 0; change < 3; ++change) {
        plan::Plan changed = plan;
        plan::Pass& first = std::get<plan::Pass>(changed.steps[2]);
        if (change == 0) first.alpha_test.enabled = true;
        if (change == 1) first.color_mask[3] = false;
        if (change == 2) first.scissor = plan::Scissor{0, 0, 8, 8};
        const plan::Plan planned = changed;
        PlanMeaning meaning = tagged(changed);
        order_for_sync(changed, meaning);
        EXPECT_EQ(changed, planned) << change;
    }
}

TEST(SyncOrder, CompiledPlansReadNoTemporaryRightAfterItsCopyWhereAPieceCanRunBetween) {
    // Two DOT3s of sums on two units: each sum is copied, and the pass of the one copied
    // last no longer follows its copy.
    for (const char* expression : {"dot3(A + B, N) * dot3(C + D, M)", "dot3(A + B, N) + dot3(C + D, M)"}) {
        const Compiled compiled = compile(expression, "<expr>", builtin_target("gles11"));
        EXPECT_EQ(plan::summarize(compiled.plan).copies, 2) << expression;
        EXPECT_EQ(copies_read_at_once(compiled.plan), 0) << expression;
        EXPECT_EQ(compiled.meaning.steps.size(), compiled.plan.steps.size());
    }
    // Where the last pass reads both, one copy is read at once whatever the order.
    const Compiled both = compile("dot3(A + B, C + D)", "<expr>", builtin_target("gles11"));
    EXPECT_EQ(copies_read_at_once(both.plan), 1);
}

} // namespace
} // namespace passplan::compiler
