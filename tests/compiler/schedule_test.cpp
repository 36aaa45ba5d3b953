// The pass planner against hand-solved cases: the fewest passes (then copies) each built-in
// target allows. Every row was solved on paper; a row changing means the search lost (or,
// if fewer, that the row was wrong and must be re-derived).
#include "compiler/compile.hpp"

#include "compiler/bound.hpp"
#include "compiler/emit_text.hpp"
#include "compiler/lower_bound.hpp"
#include "compiler/schedule.hpp"
#include "tests/common/let_chains.hpp"
#include "tests/common/pass_count_table.hpp"

#include "support/input_file.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace passplan::compiler {
namespace {

using test_support::product_sum_chain;
using test_support::squaring_chain;

using Row = test_support::PassCountRow;

plan::PlanSummary compile_summary(const std::string& target, const std::string& expression, std::string* listing = nullptr) {
    Compiled compiled = compile(expression, "<expr>", builtin_target(target));
    if (listing) *listing = plan::emit_text(compiled.plan);
    return plan::summarize(compiled.plan);
}

class PassCountTable : public ::testing::TestWithParam<Row> {};

TEST_P(PassCountTable, FindsTheHandSolvedMinimum) {
    const Row& row = GetParam();
    std::string listing;
    plan::PlanSummary summary = compile_summary(row.target, row.expression, &listing);
    EXPECT_EQ(summary.passes, row.passes) << row.expression << " on " << row.target << "\n" << listing;
    EXPECT_EQ(summary.copies, row.copies) << row.expression << " on " << row.target << "\n" << listing;
}

// The independent lower bound (textures ÷ units) never exceeds a hand-solved row; where a
// row meets it with no copy, the row is proven minimal, and --verbose says so; elsewhere it
// names the gap, which the table's notes explain.
TEST_P(PassCountTable, IsAtLeastTheLowerBound) {
    const Row& row = GetParam();
    const Target target = builtin_target(row.target);
    std::ostringstream log;
    CompileOptions options;
    options.log = &log;
    Compiled compiled = compile(row.expression, "<expr>", target, options);
    const PassLowerBound bound = pass_lower_bound(compiled.graph, target);
    EXPECT_LE(bound.passes, row.passes) << row.expression << " on " << row.target;
    const bool minimal = row.copies == 0 && row.passes == bound.passes;
    EXPECT_EQ(log.str().find("passplan: minimal (meets the lower bound: ") != std::string::npos, minimal)
        << row.expression << " on " << row.target << "\n" << log.str();
    if (!minimal) {
        EXPECT_NE(log.str().find(" above the lower bound ("), std::string::npos) << log.str();
    }
}

INSTANTIATE_TEST_SUITE_P(BuiltinTargets, PassCountTable, ::testing::ValuesIn(test_support::pass_count_rows));

TEST(LowerBound, CountsDistinctTexturesOverUnits) {
    auto bound = [](const char* target, const char* expression) {
        return pass_lower_bound(lower_source(expression, "<expr>"), builtin_target(target));
    };
    EXPECT_EQ(bound("gles11", "A").passes, 1);
    EXPECT_EQ(bound("gles11", "color * 0.5").passes, 1); // no texture: still one pass
    EXPECT_EQ(bound("gles11", "AB + CD").passes, 2);
    EXPECT_EQ(bound("gles11", "AB + AC").textures, 3); // A counts once
    EXPECT_EQ(bound("gles11", "AB + AC").passes, 2);
    EXPECT_EQ(bound("gles11", "(AB + CD)(EF + GH)").passes, 4);
    EXPECT_EQ(bound("gles11-ext", "ABCD").passes, 1);
    EXPECT_EQ(bound("gl11", "AB").passes, 2);
    EXPECT_EQ(bound("gles11", "A*0 + B").textures, 1); // simplified away before counting
}

TEST(LowerBound, DescribesTheGap) {
    const Target target = builtin_target("gles11");
    Compiled five = compile("(AB + CD)(EF + GH)", "<expr>", target);
    EXPECT_EQ(describe_against(five.plan, pass_lower_bound(five.graph, target)),
              "5 passes, 1 copy: 1 pass and 1 copy above the lower bound (4 passes for 8 textures on 2 units)");
    Compiled two = compile("AB + CD", "<expr>", target);
    EXPECT_EQ(describe_against(two.plan, pass_lower_bound(two.graph, target)),
              "minimal (meets the lower bound: 2 passes for 4 textures on 2 units)");
}

TEST(Schedule, TheClassicAbPlusCdAddsTheSecondPassWithOneOne) {
    Compiled compiled = compile("AB + CD", "<expr>", builtin_target("gles11"));
    ASSERT_EQ(compiled.plan.steps.size(), 2u);
    const auto& first = std::get<plan::Pass>(compiled.plan.steps[0]);
    const auto& second = std::get<plan::Pass>(compiled.plan.steps[1]);
    EXPECT_FALSE(first.blend.enabled);
    EXPECT_TRUE(second.blend.enabled);
    EXPECT_EQ(second.blend.source_rgb, BlendFactor::One);
    EXPECT_EQ(second.blend.destination_rgb, BlendFactor::One);
    EXPECT_EQ(second.blend.equation_rgb, BlendEquation::Add);
    ASSERT_EQ(first.stages.size(), 2u);
    EXPECT_EQ(first.stages[0].texture, "A");
    EXPECT_EQ(first.stages[1].texture, "B");
    EXPECT_EQ(first.stages[1].rgb.function, CombineFunction::Modulate);
    EXPECT_EQ(second.stages[0].texture, "C");
    EXPECT_EQ(second.stages[1].texture, "D");
    EXPECT_EQ(compiled.plan.textures, (std::vector<std::string>{"A", "B", "C", "D"}));
}

TEST(Schedule, ClassicUnitsChainInOnePass) {
    // Two units with classic modes only: A·B is REPLACE then MODULATE in one pass, and
    // AB + CD two passes added with ONE, ONE, as with GL_COMBINE.
    Target target = builtin_target("gl11");
    target.texture_units = 2;
    Compiled compiled = compile("AB + CD", "<expr>", target);
    ASSERT_EQ(compiled.plan.steps.size(), 2u);
    for (const plan::Step& step : compiled.plan.steps) {
        const auto& pass = std::get<plan::Pass>(step);
        ASSERT_EQ(pass.stages.size(), 2u);
        EXPECT_EQ(pass.stages[0].mode, TexEnvMode::Replace);
        EXPECT_EQ(pass.stages[1].mode, TexEnvMode::Modulate);
    }
    const auto& second = std::get<plan::Pass>(compiled.plan.steps[1]);
    EXPECT_EQ(second.blend.source_rgb, BlendFactor::One);
    EXPECT_EQ(second.blend.destination_rgb, BlendFactor::One);
    EXPECT_EQ(plan::summarize(compile("ABC", "<expr>", target).plan).passes, 2);
    target.texture_units = 3;
    EXPECT_EQ(plan::summarize(compile("ABC", "<expr>", target).plan).passes, 1);
}

TEST(Schedule, NoPassStoresAPartThatClampsForNearlyEveryInput) {
    // D − (D·D + C·C) = 1 − ((1 − D) + D·D + C·C) in ADD-only blends could be split as
    // (D·D + 1) + (C·C − D), whose first pass clamps to 1 for every D > 0 (63.7 LSB off).
    // Such splits are not taken: the sum goes to a temporary and D − t0 is one SUBTRACT,
    // 3 passes and a copy within 2·127/255 LSB.
    const Compiled compiled = compile("D - (D*D + C*C)", "<expr>", builtin_target("gles11"));
    const plan::PlanSummary summary = plan::summarize(compiled.plan);
    EXPECT_EQ(summary.passes, 3);
    EXPECT_EQ(summary.copies, 1);
    const ErrorBound bound = bound_plan(compiled.plan, bound_facts_for(compiled.graph, compiled.meaning));
    EXPECT_EQ(bound.saturation_lsb, 0.0);
    EXPECT_NEAR(bound.max_lsb, 2 * 127.0 / 255.0, 1e-9);
}

TEST(Schedule, BlendPresetsAreTheOnlyBlends) {
    // Fixed presets (REPLACE, ALPHA, ALPHA_ADD, MODULATE, MODULATE_X2) on two classic units:
    // products blend by MODULATE (DST_COLOR, ZERO), twice a product by MODULATE_X2
    // (DST_COLOR, SRC_COLOR), and a sum has no ONE, ONE to add with.
    const Target target = load_target_file(std::string(PASSPLAN_SOURCE_DIR) + "/tests/golden/targets/good/presets.json");
    const Compiled abc = compile("ABC", "<expr>", target);
    ASSERT_EQ(abc.plan.steps.size(), 2u);
    const auto& times_c = std::get<plan::Pass>(abc.plan.steps[1]).blend;
    EXPECT_EQ(std::pair(times_c.source_rgb, times_c.destination_rgb), std::pair(BlendFactor::DstColor, BlendFactor::Zero));
    const Compiled twice = compile("2AB", "<expr>", target);
    ASSERT_EQ(twice.plan.steps.size(), 2u);
    const auto& doubled = std::get<plan::Pass>(twice.plan.steps[1]).blend;
    EXPECT_EQ(std::pair(doubled.source_rgb, doubled.destination_rgb), std::pair(BlendFactor::DstColor, BlendFactor::SrcColor));
    try {
        compile("AB + CD", "<expr>", target);
        ADD_FAILURE() << "AB + CD compiled without ONE, ONE";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(),
                  "<expr>:1:1: error: target 'presets' cannot compute this add in rgb with its texture units, blending and "
                  "temporaries\nAB + CD\n^\n");
    }
}

// A search that cannot succeed stops at the search limit with its own message. The fuzzed
// product of 3 and 88 textures tried some 10^6 forms and 24 s before it (1.2 GB) on gles11.
TEST(Schedule, AFailingSearchStopsAtTheSearchLimit) {
    const std::string source = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/tests/fuzz/regressions/compile/timeout_scaled_long_product.pp");
    try {
        compile(source, "p.pp", builtin_target("gles11"));
        ADD_FAILURE() << "3·G^50… compiled";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().message,
                  "target 'gles11' found no plan for this expression's rgb within 200000 search steps");
    }
    // The limit is an option. A search that reaches it keeps the best plan found by then
    // (here after 3 of its 72 steps); one within it plans as before.
    CompileOptions options;
    options.schedule.search_limit = 3;
    EXPECT_GE(plan::summarize(compile("AB + CD + EF + GH", "<expr>", builtin_target("gles11"), options).plan).passes, 4);
    options.schedule.search_limit = 1000;
    EXPECT_EQ(plan::summarize(compile("AB + CD + EF + GH", "<expr>", builtin_target("gles11"), options).plan).passes, 4);
}

TEST(Schedule, GreedyPassesTakeAsManyFactorsAsTheirUnits) {
    // Past the exhaustive search's 12 operations a product is planned greedily, and past 16
    // factors from a subtree and its last 15; each pass still multiplies in two textures on
    // two units: ⌈n / 2⌉ passes, the lower bound.
    for (int count : {14, 16, 17, 40, 110}) {
        std::string product = "T0";
        for (int i = 1; i < count; ++i) product += " * T" + std::to_string(i);
        const Compiled compiled = compile(product, "<expr>", builtin_target("gles11"));
        EXPECT_EQ(plan::summarize(compiled.plan).passes, (count + 1) / 2) << count;
        EXPECT_EQ(plan::summarize(compiled.plan).copies, 0) << count;
    }
}

TEST(Schedule, OneMinusAcIsOneInterpolateStage) {
    Compiled compiled = compile("1 - AC", "<expr>", builtin_target("gles11"));
    ASSERT_EQ(compiled.plan.steps.size(), 1u);
    const auto& pass = std::get<plan::Pass>(compiled.plan.steps[0]);
    ASSERT_EQ(pass.stages.size(), 2u);
    EXPECT_EQ(pass.stages[1].rgb.function, CombineFunction::Interpolate);
    EXPECT_EQ(pass.stages[1].rgb.arguments[0].source, CombineSource::Previous);
    EXPECT_EQ(pass.stages[1].rgb.arguments[0].operand, CombineOperand::OneMinusSrcColor);
    EXPECT_EQ(pass.stages[1].rgb.arguments[1].source, CombineSource::Constant);
    EXPECT_EQ(pass.stages[1].constant, (plan::Rgba8{255, 255, 255, 255}));
    EXPECT_EQ(pass.stages[1].texture, "C");
}

TEST(Schedule, ConstantsRoundHalfUpIntoTheUnitsColour) {
    Compiled compiled = compile("0.5A", "<expr>", builtin_target("gles11"));
    const auto& pass = std::get<plan::Pass>(compiled.plan.steps[0]);
    EXPECT_EQ(pass.stages[0].constant, (plan::Rgba8{128, 128, 128, 128}));
}

TEST(Schedule, SeparateAlphaSharesPassesWhereBlendingAgrees) {
    // Colour needs two passes; alpha is a constant written by the first.
    Compiled compiled = compile("out.rgb = AB + CD; out.a = 1;", "<expr>", builtin_target("gles11"));
    EXPECT_EQ(plan::summarize(compiled.plan).passes, 2);
    const auto& second = std::get<plan::Pass>(compiled.plan.steps[1]);
    EXPECT_EQ(second.color_mask, (std::array<bool, 4>{true, true, true, false}));
}

TEST(Schedule, WithoutStoredAlphaOnlyColourIsPlanned) {
    Target target = builtin_target("gles11");
    target.framebuffer.format = PixelFormat::Rgb565;
    Compiled compiled = compile("AB + CD", "<expr>", target);
    EXPECT_EQ(plan::summarize(compiled.plan).passes, 2);
}

std::string compile_error(const std::string& target, const std::string& expression) {
    try {
        compile(expression, "<expr>", builtin_target(target));
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

TEST(Schedule, Dot3OnGl11NamesTheMissingCombiner) {
    EXPECT_EQ(compile_error("gl11", "A + dot3(B, C)"),
              "<expr>:1:5: error: target 'gl11' has no DOT3 combiner (DOT3_RGB)\n"
              "A + dot3(B, C)\n"
              "    ^\n");
}

TEST(Schedule, MinWithoutMinEquationNamesIt) {
    EXPECT_EQ(compile_error("gles11", "min(A, B)"),
              "<expr>:1:1: error: target 'gles11' has no MIN blend equation, and no combiner computes min\n"
              "min(A, B)\n"
              "^\n");
}

TEST(Schedule, ChannelMovesAreRefusedWithACaret) {
    EXPECT_EQ(compile_error("gles11", "A + (BC).r"),
              "<expr>:1:5: error: target 'gles11' cannot move one colour channel into another here: stages read .rgb, .a and .aaa of textures, constants and colour only\n"
              "A + (BC).r\n"
              "    ^\n");
}

TEST(Schedule, ValueRangesPickTheSumOrderThatDoesNotSaturate) {
    // A + B leaves [0,1] while A − C stays inside: the framebuffer first holds A − C.
    // Two units and a reverse-subtracting blend: both orders take two passes.
    Target target = builtin_target("gles11");
    target.blend.equations.push_back(BlendEquation::ReverseSubtract);
    CompileOptions options;
    options.schedule.facts.set("A", Interval{0.75, 1}).set("B", Interval{0.5, 1}).set("C", Interval{0, 0.25});
    Compiled compiled = compile("A + B - C", "<expr>", target, options);
    ASSERT_EQ(plan::summarize(compiled.plan).passes, 2);
    EXPECT_EQ(std::get<plan::Pass>(compiled.plan.steps[0]).result, "(A - C)");
    // Without the facts every order may saturate and the written order stays.
    Compiled unknown = compile("A + B - C", "<expr>", target);
    EXPECT_EQ(std::get<plan::Pass>(unknown.plan.steps[0]).result, "(A + B)");
}

std::string texture_sum(int terms) {
    std::string sum = "T0";
    for (int i = 1; i < terms; ++i) sum += " + T" + std::to_string(i);
    return sum;
}

// Thirteen textures and two units: six passes of two and one of one, the search within its
// budget (it took 3^13 steps before a pass's lower bound, textures ÷ units, cut it short).
TEST(Schedule, ThirteenTermSumIsSolvedExactly) {
    Compiled compiled = compile(texture_sum(13), "<expr>", builtin_target("gles11"));
    EXPECT_EQ(plan::summarize(compiled.plan).passes, 7);
    EXPECT_EQ(plan::summarize(compiled.plan).copies, 0);
}

// (A+B)^4: A + B, a copy to T, then T·T and PREVIOUS·PREVIOUS in the two units of one pass.
// (A+B)^16: the same twice. (A·B)^8: A·B, a copy, T^4 in one pass, T^4 again multiplied
// in by (DST_COLOR, ZERO); two passes reach (A·B)^5 at most, and no copy means (A·B)^3.
TEST(Schedule, SquaringChainsSpillTheirSharedValues) {
    auto summary = [](const std::string& program) { return compile_summary("gles11", program); };
    EXPECT_EQ(summary(squaring_chain("A + B", 2)).passes, 2);
    EXPECT_EQ(summary(squaring_chain("A + B", 2)).copies, 1);
    EXPECT_EQ(summary(squaring_chain("A + B", 4)).passes, 3);
    EXPECT_EQ(summary(squaring_chain("A + B", 4)).copies, 2);
    EXPECT_EQ(summary(squaring_chain("A * B", 3)).passes, 3);
    EXPECT_EQ(summary(squaring_chain("A * B", 3)).copies, 1);
}

// Forty squarings are 2^40 factors as a tree: the scheduler never expands it. Past twelve
// operations each shared value is planned once: (A + B)² in two passes (the second
// multiplies by DST_COLOR), then thirteen times a copy, T⁴ in the two units of one pass and
// T⁴ again multiplied in by (DST_COLOR, ZERO) — three squarings for each copy.
TEST(Schedule, FortySquaringsCompileWithoutExpandingTheTree) {
    Compiled compiled = compile(squaring_chain("A + B", 40), "<expr>", builtin_target("gles11"));
    EXPECT_EQ(plan::summarize(compiled.plan).passes, 2 + 13 * 2);
    EXPECT_EQ(plan::summarize(compiled.plan).copies, 13);
    EXPECT_EQ(compiled.plan.expression.rfind("let v0 = (A + B); let v1 = (v0 * v0); ", 0), 0u)
        << compiled.plan.expression;
}

// Each level reads its predecessor twice: the scheduler spills it once and both products
// read it, so one temporary serves every level (the one before is dead by then), at any
// depth — past twelve operations as well, where the plan is found greedily. (compile()
// does better still: the equal form (A + B)·(C + D)ⁿ, tests/compiler/equal_forms_test.cpp.)
TEST(Schedule, SharedValuesOfAChainAreSpilledOncePerLevel) {
    for (int depth : {1, 2, 3, 4, 5, 8, 16, 40}) {
        SCOPED_TRACE(depth);
        ir::Graph graph = lower_source(product_sum_chain(depth), "<expr>");
        const Target target = builtin_target("gles11");
        Scheduler scheduler(graph, target);
        auto schedule = scheduler.schedule(graph.output.rgb, ChannelGroup::Rgb);
        ASSERT_TRUE(schedule);
        EXPECT_EQ(schedule->cost.passes, 2 * depth + 1);
        EXPECT_EQ(schedule->cost.copies, depth);
        EXPECT_EQ(schedule->cost.temporaries, 1);
    }
}

// A search past its budget finishes greedily, and says so.
TEST(Schedule, ASearchPastItsBudgetTurnsGreedy) {
    Target target = builtin_target("gles11");
    ir::Graph graph = lower_source(texture_sum(8), "<expr>");
    ScheduleOptions options;
    options.search_budget = 10;
    Scheduler cut(graph, target, options);
    auto greedy = cut.schedule(graph.output.rgb, ChannelGroup::Rgb);
    ASSERT_TRUE(greedy);
    EXPECT_TRUE(cut.search_was_cut());
    EXPECT_EQ(greedy->cost.passes, 7); // greedy: the first pass that fits, one term, until two are left

    Scheduler full(graph, target);
    auto best = full.schedule(graph.output.rgb, ChannelGroup::Rgb);
    ASSERT_TRUE(best);
    EXPECT_FALSE(full.search_was_cut());
    EXPECT_EQ(best->cost.passes, 4);
}

TEST(Schedule, LongSumsAreScheduledGreedilyInLinearTime) {
    std::string expression = "T0T1";
    for (int i = 1; i < 200; ++i) expression += " + T" + std::to_string(2 * i) + "T" + std::to_string(2 * i + 1);
    plan::PlanSummary summary = compile_summary("gles11", expression);
    EXPECT_EQ(summary.passes, 200);
    EXPECT_EQ(summary.copies, 0);
}

} // namespace
} // namespace passplan::compiler
