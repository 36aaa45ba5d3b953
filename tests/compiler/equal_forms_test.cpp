// Equality saturation: every rule is exact on real inputs, and compile() plans the equal
// forms the e-graph holds (factoring a shared value, a chain of them).
#include "compiler/egraph.hpp"

#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/equality_rules.hpp"
#include "compiler/rewrite_rules.hpp"
#include "tests/common/let_chains.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <sstream>
#include <string>

namespace passplan::compiler {
namespace {

using ir::Graph;
using ir::NodeId;
using ir::Op;

// A random expression of +, −, ·, lerp over four textures and the constants 0, ½ and 1.
NodeId random_expression(Graph& graph, std::mt19937_64& random, int depth) {
    const int pick = int(random() % 8);
    if (depth == 0 || pick < 2) {
        if (random() % 4 == 0) return graph.constant(double(random() % 3) / 2.0);
        return graph.texture(std::string(1, char('A' + random() % 4)));
    }
    const NodeId a = random_expression(graph, random, depth - 1);
    const NodeId b = random_expression(graph, random, depth - 1);
    switch (pick % 4) {
    case 0: return graph.binary(Op::Add, a, b);
    case 1: return graph.binary(Op::Subtract, a, b);
    case 2: return graph.binary(Op::Multiply, a, b);
    default: return graph.lerp(a, b, random_expression(graph, random, depth - 1));
    }
}

// The value of every class under one assignment of real values to the textures, from its
// smallest term; and whether every e-node of every class has its class's value.
bool every_node_has_its_class_value(const EGraph& egraph, const std::map<std::string, ir::Vec4>& inputs) {
    const SmallestTerms terms(egraph);
    std::map<ClassId, ir::Vec4> value;
    auto node_value = [&](auto& self, const ir::Node& node) -> ir::Vec4 {
        if (node.op == Op::Texture) return inputs.at(node.name);
        std::array<ir::Vec4, 3> operands{};
        for (int k = 0; k < ir::arity(node.op); ++k) {
            const ClassId operand = egraph.find(node.operands[std::size_t(k)]);
            if (!value.count(operand)) value[operand] = self(self, terms.node(operand));
            operands[std::size_t(k)] = value[operand];
        }
        return fold_constant(node, operands);
    };
    for (ClassId id : egraph.classes()) {
        if (!value.count(id)) value[id] = node_value(node_value, terms.node(id));
        for (const ir::Node& node : egraph.nodes(id)) {
            const ir::Vec4 got = node_value(node_value, node);
            for (std::size_t c = 0; c < 4; ++c)
                if (std::abs(got[c] - value[id][c]) > 1e-9) return false;
        }
    }
    return true;
}

// Two hundred random expressions, saturated; under random real inputs in [−2, 2] every
// e-node of a class has the same value, so every equality any rule added is exact — and
// every rule added some.
TEST(EqualityRules, EveryRuleIsExactOnRandomRealInputs) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> real(-2.0, 2.0);
    std::vector<std::size_t> fired(equality_rules().size(), 0);
    for (int expression = 0; expression < 200; ++expression) {
        Graph graph;
        const NodeId root = random_expression(graph, random, 4);
        EGraph egraph;
        std::map<NodeId, ClassId> done;
        egraph.add_graph(graph, root, done);
        const SaturationLog log = saturate(egraph, SaturationLimits{600, 4});
        for (std::size_t r = 0; r < fired.size(); ++r) fired[r] += log.fired[r];
        for (int trial = 0; trial < 3; ++trial) {
            std::map<std::string, ir::Vec4> inputs;
            for (char name : std::string("ABCD")) inputs[std::string(1, name)] = {real(random), real(random), real(random), real(random)};
            ASSERT_TRUE(every_node_has_its_class_value(egraph, inputs)) << "expression " << expression;
        }
    }
    for (std::size_t r = 0; r < fired.size(); ++r) EXPECT_GT(fired[r], 0u) << equality_rules()[r].name;
}

TEST(EqualityRules, SaturationStopsAtItsNodeLimit) {
    Graph graph;
    NodeId sum = graph.texture("T0");
    for (int i = 1; i < 12; ++i)
        sum = graph.binary(Op::Multiply, graph.binary(Op::Add, sum, graph.texture("T" + std::to_string(i))), graph.texture("C"));
    EGraph egraph;
    std::map<NodeId, ClassId> done;
    egraph.add_graph(graph, sum, done);
    const SaturationLog log = saturate(egraph, SaturationLimits{500, 8});
    EXPECT_FALSE(log.saturated);
    // A round stops adding once past the limit; what the last class's rules added is the overshoot.
    EXPECT_LT(log.nodes, 500u + 200u);
}

TEST(EGraph, MergedClassesStayCongruent) {
    EGraph egraph;
    Graph graph;
    std::map<NodeId, ClassId> done;
    const ClassId a = egraph.add_graph(graph, graph.texture("A"), done);
    const ClassId b = egraph.add_graph(graph, graph.texture("B"), done);
    const ClassId c = egraph.add_graph(graph, graph.texture("C"), done);
    const ClassId ac = egraph.binary(Op::Multiply, a, c);
    const ClassId bc = egraph.binary(Op::Multiply, c, b); // commutative: operand order is canonical
    EXPECT_NE(egraph.find(ac), egraph.find(bc));
    egraph.merge(a, b);
    egraph.rebuild();
    EXPECT_EQ(egraph.find(ac), egraph.find(bc)); // A = B, so A·C = B·C
    EXPECT_EQ(egraph.binary(Op::Multiply, b, c), egraph.find(ac));
}

plan::PlanSummary summary_of(const std::string& program, std::string* expression = nullptr) {
    Compiled compiled = compile(program, "<expr>", builtin_target("gles11"));
    if (expression) *expression = compiled.plan.expression;
    return plan::summarize(compiled.plan);
}

// t·C + t·D with t = A + B shared: as written, t is spilled (3 passes, a copy); factored,
// (A + B)·(C + D) is two passes: A + B, then ×(C + D) by (DST_COLOR, ZERO).
TEST(EqualForms, AFactoredSharedValueNeedsNoCopy) {
    std::string expression;
    const plan::PlanSummary summary = summary_of("let t = A + B; out = t*C + t*D;", &expression);
    EXPECT_EQ(summary.passes, 2);
    EXPECT_EQ(summary.copies, 0);
    EXPECT_EQ(expression, "out = ((A + B) * (C + D));");
}

// The product-sum chain factors into (A + B)·(C + D)ⁿ: one pass for A + B and one for each
// factor at depths 1 and 2 (fewer passes than the scheduler's 2n + 1 with n copies).
TEST(EqualForms, AChainOfSharedValuesFactors) {
    const plan::PlanSummary one = summary_of(test_support::product_sum_chain(1));
    EXPECT_EQ(one.passes, 2);
    EXPECT_EQ(one.copies, 0);
    const plan::PlanSummary two = summary_of(test_support::product_sum_chain(2));
    EXPECT_EQ(two.passes, 3);
    EXPECT_EQ(two.copies, 0);
    for (int depth : {3, 4, 8, 16}) {
        SCOPED_TRACE(depth);
        const plan::PlanSummary deep = summary_of(test_support::product_sum_chain(depth));
        EXPECT_LE(deep.passes + deep.copies, 2 * depth + 1 + depth); // never worse than spilling each level
    }
}

// A − B·C equals (1 − B·C) − (1 − A), two passes with no copy, but that form's second pass
// computes A − 1 < 0, which the combiner clamps: its bound rules it out.
TEST(EqualForms, AFormThatClampsOnTheWayIsNotTaken) {
    std::string expression;
    const plan::PlanSummary summary = summary_of("A - BC", &expression);
    EXPECT_EQ(summary.passes, 2);
    EXPECT_EQ(summary.copies, 1);
    EXPECT_EQ(expression, "out = (A - (B * C));");
}

struct FormFound {
    plan::PlanSummary summary;
    ErrorBound bound;
    std::string expression;
    std::vector<CombineFunction> functions; // the rgb function of each unit of the first pass
};

FormFound form_found(const std::string& program, const char* target_name, ScheduleObjective objective) {
    CompileOptions options;
    options.schedule.objective = objective;
    const Compiled compiled = compile(program, "<expr>", builtin_target(target_name), options);
    FormFound found{plan::summarize(compiled.plan), bound_plan(compiled.plan, bound_facts_for(compiled.graph, compiled.meaning)),
                    compiled.plan.expression, {}};
    for (const plan::TextureStage& stage : std::get<plan::Pass>(compiled.plan.steps.front()).stages)
        found.functions.push_back(stage.rgb.function);
    return found;
}

// One pass, no copy, no clamp on the way, within `bound` LSB, with `function` on a unit.
void expect_one_clamp_free_pass(const FormFound& found, CombineFunction function, double bound) {
    EXPECT_EQ(found.summary.passes, 1);
    EXPECT_EQ(found.summary.copies, 0);
    EXPECT_EQ(found.bound.saturation_lsb, 0.0);
    EXPECT_NEAR(found.bound.max_lsb, bound, 1e-9);
    EXPECT_NE(std::find(found.functions.begin(), found.functions.end(), function), found.functions.end())
        << found.expression;
}

// A − B + ½ as written clamps A − B at 0 (up to 128 LSB off). The signed offset
// A + (1 − B) − ½ is ADD_SIGNED, which clamps once at the end: one pass within ½ LSB, on
// gles11 (was 2 passes) and on gl13 at the same single pass, in time and in error alike.
TEST(EqualForms, ASignedOffsetIsAddSignedAndClampsOnlyAtTheEnd) {
    for (const char* target : {"gles11", "gl13"})
        for (ScheduleObjective objective : {ScheduleObjective::Time, ScheduleObjective::Error}) {
            SCOPED_TRACE(target);
            expect_one_clamp_free_pass(form_found("A - B + 0.5", target, objective), CombineFunction::AddSigned, 0.5);
        }
}

// (A − B)·½ + ½, a signed difference encoded in [0, 1] (emboss bump mapping's form), is
// ½A + ½(1 − B) = lerp(1 − B, A, ½): one INTERPOLATE by a constant ½, which clamps nothing.
// As written it takes 2 passes and a copy, and clamps A − B at 0 (128 LSB).
TEST(EqualForms, ASignedDifferenceHalvedIsOneInterpolate) {
    // One rounding (127/255 LSB) and the constant ½ stored as 128/255 (½ LSB of weight).
    expect_one_clamp_free_pass(form_found("(A - B)*0.5 + 0.5", "gles11", ScheduleObjective::Time),
                               CombineFunction::Interpolate, 127.0 / 255.0 + 0.5);
}

// 2A·2B as written doubles A first, which clamps for A > ½ (255 LSB). Hoisted, 4·(A·B) is one
// MODULATE with the combiner's scale 4, rounded once; (2A·B)·½ folds its scales to A·B.
TEST(EqualForms, ScalesLeaveProductsForTheCombinersScale) {
    const FormFound doubled = form_found("(2*A)*(2*B)", "gles11", ScheduleObjective::Time);
    EXPECT_EQ(doubled.summary.passes, 1);
    EXPECT_EQ(doubled.expression, "out = ((A * B) * 4);");
    EXPECT_EQ(doubled.bound.saturation_lsb, 0.0);
    EXPECT_NEAR(doubled.bound.max_lsb, 127.0 / 255.0, 1e-9);
    const FormFound cancelled = form_found("(A*2)*B*0.5", "gles11", ScheduleObjective::Time);
    EXPECT_EQ(cancelled.summary.passes, 1);
    EXPECT_EQ(cancelled.expression, "out = (A * B);");
    EXPECT_NEAR(cancelled.bound.max_lsb, 127.0 / 255.0, 1e-9);
}

TEST(EqualForms, VerboseReportsTheEGraph) {
    std::ostringstream log;
    CompileOptions options;
    options.log = &log;
    compile("let t = A + B; out = t*C + t*D;", "<expr>", builtin_target("gles11"), options);
    EXPECT_NE(log.str().find("passplan: equality saturation ("), std::string::npos) << log.str();
    EXPECT_NE(log.str().find(" e-nodes in "), std::string::npos) << log.str();
    EXPECT_NE(log.str().find("kept out = ((A + B) * (C + D));"), std::string::npos) << log.str();
}

} // namespace
} // namespace passplan::compiler
