#include "compiler/simplify.hpp"

#include "compiler/print_ir.hpp"
#include "compiler/rewrite_rules.hpp"

#include <gtest/gtest.h>

#include <set>

namespace passplan::compiler {
namespace {

using ir::Graph;
using ir::NodeId;
using ir::Op;

// Builds graphs by hand: textures A, B, C, D, T and short names for every op.
struct Builder {
    Graph graph;
    NodeId A = graph.texture("A"), B = graph.texture("B"), C = graph.texture("C"), D = graph.texture("D"),
           T = graph.texture("T");
    NodeId k(double value) { return graph.constant(value); }
    NodeId k(ir::Vec4 value) { return graph.constant(value); }
    NodeId add(NodeId a, NodeId b) { return graph.binary(Op::Add, a, b); }
    NodeId sub(NodeId a, NodeId b) { return graph.binary(Op::Subtract, a, b); }
    NodeId mul(NodeId a, NodeId b) { return graph.binary(Op::Multiply, a, b); }
    NodeId min(NodeId a, NodeId b) { return graph.binary(Op::Min, a, b); }
    NodeId max(NodeId a, NodeId b) { return graph.binary(Op::Max, a, b); }
    NodeId dot3(NodeId a, NodeId b) { return graph.binary(Op::Dot3, a, b); }
    NodeId lerp(NodeId a, NodeId b, NodeId t) { return graph.lerp(a, b, t); }
    NodeId swizzle(NodeId a, std::array<std::uint8_t, 4> pattern) { return graph.swizzle(a, pattern); }
    NodeId complement(NodeId x) { return sub(k(1), x); }
};

struct Simplified {
    std::string text;                    // print_output of the result
    std::vector<std::string_view> rules; // the rules that fired
    std::size_t nodes = 0;               // nodes in the result
};

Simplified simplified(Builder& builder, NodeId output) {
    builder.graph.output = {output, output};
    SimplifyLog log;
    Graph result = simplify(builder.graph, &log);
    return {ir::print_output(result), log.rules_applied, result.size()};
}

std::string text_of(Builder& builder, NodeId output) { return simplified(builder, output).text; }

using Rules = std::vector<std::string_view>;

// --- one test per rule -------------------------------------------------------------------

TEST(Rule, FoldConstantsEveryOp) {
    Builder b;
    EXPECT_EQ(text_of(b, b.add(b.k(0.25), b.k(0.5))), "out = 0.75;");
    EXPECT_EQ(text_of(b, b.sub(b.k(0.25), b.k(0.5))), "out = (-0.25);");
    EXPECT_EQ(text_of(b, b.mul(b.k(0.5), b.k({1, 0.5, 0.25, 1}))), "out = rgba(0.5, 0.25, 0.125, 0.5);");
    EXPECT_EQ(text_of(b, b.lerp(b.k(0), b.k(1), b.k(0.25))), "out = 0.25;");
    EXPECT_EQ(text_of(b, b.lerp(b.k(0.5), b.k(1), b.k({0, 0.5, 1, 1}))), "out = rgb(0.5, 0.75, 1);");
    // 4·Σ(a − ½)(b − ½) over r, g, b: 4·(½·½ + 0 + (−½)·½) = 0, and 4·3·¼ = 3.
    EXPECT_EQ(text_of(b, b.dot3(b.k({1, 0.5, 0, 0}), b.k({1, 1, 1, 0}))), "out = 0;");
    EXPECT_EQ(text_of(b, b.dot3(b.k({1, 1, 1, 0}), b.k({1, 1, 1, 0}))), "out = 3;");
    EXPECT_EQ(text_of(b, b.min(b.k({1, 0, 0.5, 1}), b.k(0.25))), "out = rgba(0.25, 0, 0.25, 0.25);");
    EXPECT_EQ(text_of(b, b.max(b.k({1, 0, 0.5, 1}), b.k(0.25))), "out = rgb(1, 0.25, 0.5);");
    EXPECT_EQ(simplified(b, b.add(b.k(0.25), b.k(0.5))).rules, (Rules{"fold-constants"}));
}

TEST(Rule, FoldConstantsOfASwizzle) {
    Builder b;
    EXPECT_EQ(text_of(b, b.swizzle(b.k({1, 0.5, 0.25, 0}), {3, 2, 1, 0})), "out = rgb(0, 0.25, 0.5);");
    EXPECT_EQ(text_of(b, b.swizzle(b.k({1, 0.5, 0.25, 0}), {1, 1, 1, 1})), "out = 0.5;");
}

TEST(Rule, FoldConstantsCascadesThroughATree) {
    Builder b;
    // (2 − 1)·A + (0.5 − 0.5) → A, by folding, then x·1 and x + 0.
    Simplified result = simplified(b, b.add(b.mul(b.sub(b.k(2), b.k(1)), b.A), b.sub(b.k(0.5), b.k(0.5))));
    EXPECT_EQ(result.text, "out = A;");
    EXPECT_EQ(result.nodes, 1u);
}

TEST(Rule, FoldNestedConstants) {
    Builder b;
    EXPECT_EQ(text_of(b, b.mul(b.mul(b.A, b.k(2)), b.k(2))), "out = (4 * A);");
    EXPECT_EQ(text_of(b, b.add(b.k(0.25), b.add(b.k(0.5), b.A))), "out = (0.75 + A);");
    EXPECT_EQ(simplified(b, b.mul(b.k(2), b.mul(b.A, b.k(2)))).rules, (Rules{"fold-constants", "fold-nested-constants"}));
    // A subtraction is not reassociated: (A − 0.5) + 0.5 is a different rule.
    EXPECT_EQ(text_of(b, b.add(b.sub(b.A, b.k(0.25)), b.k(0.5))), "out = ((A - 0.25) + 0.5);");
}

TEST(Rule, MultiplyByOne) {
    Builder b;
    EXPECT_EQ(text_of(b, b.mul(b.A, b.k(1))), "out = A;");
    EXPECT_EQ(text_of(b, b.mul(b.k(1), b.B)), "out = B;");
    EXPECT_EQ(simplified(b, b.mul(b.A, b.k(1))).rules, (Rules{"multiply-by-one"}));
    // Only a 1 in every channel is the identity.
    EXPECT_EQ(text_of(b, b.mul(b.A, b.k({1, 1, 1, 0}))), "out = (#ffffff00 * A);");
}

TEST(Rule, MultiplyByZero) {
    Builder b;
    EXPECT_EQ(text_of(b, b.mul(b.add(b.A, b.B), b.k(0))), "out = 0;");
    EXPECT_EQ(simplified(b, b.mul(b.k(0), b.A)).rules, (Rules{"multiply-by-zero"}));
    EXPECT_EQ(simplified(b, b.mul(b.k(0), b.A)).nodes, 1u); // A is gone too
}

TEST(Rule, AddZero) {
    Builder b;
    EXPECT_EQ(text_of(b, b.add(b.A, b.k(0))), "out = A;");
    EXPECT_EQ(text_of(b, b.add(b.k(0), b.mul(b.A, b.B))), "out = (A * B);");
    EXPECT_EQ(simplified(b, b.add(b.k(0), b.A)).rules, (Rules{"add-zero"}));
}

TEST(Rule, SubtractZero) {
    Builder b;
    EXPECT_EQ(text_of(b, b.sub(b.A, b.k(0))), "out = A;");
    EXPECT_EQ(simplified(b, b.sub(b.A, b.k(0))).rules, (Rules{"subtract-zero"}));
    // 0 − x is a negation, not an identity.
    EXPECT_EQ(text_of(b, b.sub(b.k(0), b.A)), "out = (-A);");
}

TEST(Rule, SubtractSelf) {
    Builder b;
    EXPECT_EQ(text_of(b, b.sub(b.mul(b.A, b.B), b.mul(b.B, b.A))), "out = 0;");
    EXPECT_EQ(simplified(b, b.sub(b.A, b.A)).rules, (Rules{"subtract-self"}));
}

TEST(Rule, SubtractSubtractionIsTheDoubleComplement) {
    Builder b;
    EXPECT_EQ(text_of(b, b.complement(b.complement(b.A))), "out = A;");
    EXPECT_EQ(simplified(b, b.complement(b.complement(b.A))).rules, (Rules{"subtract-subtraction"}));
    EXPECT_EQ(text_of(b, b.sub(b.B, b.sub(b.B, b.mul(b.C, b.D)))), "out = (C * D);");
    // −(−A) is 0 − (0 − A).
    EXPECT_EQ(text_of(b, b.sub(b.k(0), b.sub(b.k(0), b.A))), "out = A;");
    EXPECT_EQ(text_of(b, b.sub(b.B, b.sub(b.A, b.A))), "out = B;"); // x − x first, then x − 0
}

TEST(Rule, SubtractAddend) {
    Builder b;
    EXPECT_EQ(text_of(b, b.sub(b.add(b.A, b.B), b.B)), "out = A;");
    EXPECT_EQ(text_of(b, b.sub(b.add(b.A, b.B), b.A)), "out = B;");
    EXPECT_EQ(simplified(b, b.sub(b.add(b.A, b.B), b.A)).rules, (Rules{"subtract-addend"}));
    EXPECT_EQ(text_of(b, b.sub(b.add(b.A, b.B), b.C)), "out = ((A + B) - C);");
}

TEST(Rule, AddSubtrahend) {
    Builder b;
    EXPECT_EQ(text_of(b, b.add(b.sub(b.A, b.B), b.B)), "out = A;");
    EXPECT_EQ(text_of(b, b.add(b.B, b.sub(b.A, b.B))), "out = A;");
    EXPECT_EQ(simplified(b, b.add(b.sub(b.A, b.B), b.B)).rules, (Rules{"add-subtrahend"}));
    EXPECT_EQ(text_of(b, b.add(b.sub(b.A, b.B), b.A)), "out = ((A - B) + A);");
}

TEST(Rule, MinMaxSelf) {
    Builder b;
    EXPECT_EQ(text_of(b, b.min(b.A, b.A)), "out = A;");
    EXPECT_EQ(text_of(b, b.max(b.mul(b.A, b.B), b.mul(b.B, b.A))), "out = (A * B);");
    EXPECT_EQ(simplified(b, b.max(b.A, b.A)).rules, (Rules{"min-max-self"}));
    EXPECT_EQ(text_of(b, b.min(b.A, b.B)), "out = min(A, B);");
}

TEST(Rule, LerpSameEnds) {
    Builder b;
    EXPECT_EQ(text_of(b, b.lerp(b.A, b.A, b.T)), "out = A;");
    EXPECT_EQ(simplified(b, b.lerp(b.A, b.A, b.T)).rules, (Rules{"lerp-same-ends"}));
    EXPECT_EQ(simplified(b, b.lerp(b.A, b.A, b.T)).nodes, 1u); // T is dead
}

TEST(Rule, LerpAtZero) {
    Builder b;
    EXPECT_EQ(text_of(b, b.lerp(b.A, b.B, b.k(0))), "out = A;");
    EXPECT_EQ(simplified(b, b.lerp(b.A, b.B, b.k(0))).rules, (Rules{"lerp-at-zero"}));
}

TEST(Rule, LerpAtOne) {
    Builder b;
    EXPECT_EQ(text_of(b, b.lerp(b.A, b.B, b.k(1))), "out = B;");
    EXPECT_EQ(simplified(b, b.lerp(b.A, b.B, b.k(1))).rules, (Rules{"lerp-at-one"}));
    EXPECT_EQ(text_of(b, b.lerp(b.A, b.B, b.k(0.5))), "out = lerp(A, B, 0.5);");
}

TEST(Rule, LerpFromZero) {
    Builder b;
    EXPECT_EQ(text_of(b, b.lerp(b.k(0), b.B, b.T)), "out = (B * T);");
    EXPECT_EQ(simplified(b, b.lerp(b.k(0), b.B, b.T)).rules, (Rules{"lerp-from-zero"}));
    EXPECT_EQ(text_of(b, b.lerp(b.k(0), b.k(1), b.T)), "out = T;");
}

TEST(Rule, LerpToZero) {
    Builder b;
    EXPECT_EQ(text_of(b, b.lerp(b.A, b.k(0), b.T)), "out = ((1 - T) * A);");
    EXPECT_EQ(simplified(b, b.lerp(b.A, b.k(0), b.T)).rules, (Rules{"lerp-to-zero"}));
    EXPECT_EQ(text_of(b, b.lerp(b.k(1), b.k(0), b.T)), "out = (1 - T);");
}

TEST(Rule, LerpFromBlendInEveryOrder) {
    // a·t + b·(1 − t) → lerp(b, a, t), whichever way round the sum and the products are.
    for (int order = 0; order < 8; ++order) {
        Builder b;
        NodeId weighted = order & 1 ? b.mul(b.A, b.T) : b.mul(b.T, b.A);
        NodeId complemented = order & 2 ? b.mul(b.B, b.complement(b.T)) : b.mul(b.complement(b.T), b.B);
        NodeId sum = order & 4 ? b.add(weighted, complemented) : b.add(complemented, weighted);
        Simplified result = simplified(b, sum);
        EXPECT_EQ(result.text, "out = lerp(B, A, T);") << order;
        EXPECT_EQ(result.rules, (Rules{"lerp-from-blend"})) << order;
        EXPECT_EQ(result.nodes, 4u) << order; // A, B, T and the lerp
    }
    Builder b;
    // a·(1 − t) + b·t → lerp(a, b, t)
    EXPECT_EQ(text_of(b, b.add(b.mul(b.A, b.complement(b.T)), b.mul(b.B, b.T))), "out = lerp(A, B, T);");
}

TEST(Rule, LerpFromBlendWithAnImplicitOne) {
    Builder b;
    // t + b·(1 − t) = lerp(b, 1, t): the "screen" shape A + B(1 − A).
    EXPECT_EQ(text_of(b, b.add(b.A, b.mul(b.B, b.complement(b.A)))), "out = lerp(B, 1, A);");
    // a·t + (1 − t) = lerp(1, a, t).
    EXPECT_EQ(text_of(b, b.add(b.mul(b.C, b.T), b.complement(b.T))), "out = lerp(1, C, T);");
    // t + (1 − t) = 1, as (a − b) + b.
    EXPECT_EQ(simplified(b, b.add(b.T, b.complement(b.T))).rules, (Rules{"add-subtrahend"}));
    EXPECT_EQ(text_of(b, b.add(b.T, b.complement(b.T))), "out = 1;");
}

TEST(Rule, LerpFromBlendWithConstantWeightsSummingToOne) {
    Builder b;
    // The weighted terms one by one: which lerp comes out follows the order of the nodes, and
    // GCC and clang evaluate function arguments in opposite orders.
    const NodeId weighted_b = b.mul(b.B, b.k(0.75));
    const NodeId weighted_a = b.mul(b.A, b.k(0.25));
    EXPECT_EQ(text_of(b, b.add(weighted_a, weighted_b)), "out = lerp(A, B, 0.75);");
    // 0.3 + 0.7 is not exactly 1 in binary, so the sum stays a sum.
    EXPECT_EQ(text_of(b, b.add(b.mul(b.A, b.k(0.3)), b.mul(b.B, b.k(0.7)))), "out = ((0.3 * A) + (0.7 * B));");
    EXPECT_EQ(text_of(b, b.add(b.mul(b.A, b.k(0.25)), b.mul(b.B, b.k(0.5)))), "out = ((0.25 * A) + (0.5 * B));");
}

TEST(Rule, LerpFromOffset) {
    Builder b;
    EXPECT_EQ(text_of(b, b.add(b.A, b.mul(b.sub(b.B, b.A), b.T))), "out = lerp(A, B, T);");
    EXPECT_EQ(text_of(b, b.add(b.mul(b.T, b.sub(b.B, b.A)), b.A)), "out = lerp(A, B, T);");
    EXPECT_EQ(simplified(b, b.add(b.A, b.mul(b.sub(b.B, b.A), b.T))).rules, (Rules{"lerp-from-offset"}));
    EXPECT_EQ(text_of(b, b.add(b.C, b.mul(b.sub(b.B, b.A), b.T))), "out = (((B - A) * T) + C);");
}

TEST(Rule, IdentitySwizzle) {
    Builder b;
    EXPECT_EQ(text_of(b, b.swizzle(b.A, {0, 1, 2, 3})), "out = A;");
    EXPECT_EQ(simplified(b, b.swizzle(b.A, {0, 1, 2, 3})).rules, (Rules{"identity-swizzle"}));
}

TEST(Rule, SwizzleOfSwizzleComposes) {
    Builder b;
    // (A.bgra).a = A.a; (A.a).r = A.a; (A.gbra).gbra = A.brga.
    EXPECT_EQ(text_of(b, b.swizzle(b.swizzle(b.A, {2, 1, 0, 3}), {3, 3, 3, 3})), "out = A.a;");
    EXPECT_EQ(text_of(b, b.swizzle(b.swizzle(b.A, {3, 3, 3, 3}), {0, 0, 0, 0})), "out = A.a;");
    EXPECT_EQ(text_of(b, b.swizzle(b.swizzle(b.A, {1, 2, 0, 3}), {1, 2, 0, 3})), "out = A.brg;");
    EXPECT_EQ(simplified(b, b.swizzle(b.swizzle(b.A, {3, 3, 3, 3}), {1, 1, 1, 1})).rules,
              (Rules{"swizzle-of-swizzle"}));
    // Composing to the identity removes both.
    EXPECT_EQ(text_of(b, b.swizzle(b.swizzle(b.A, {2, 1, 0, 3}), {2, 1, 0, 3})), "out = A;");
}

// Every rule in the table has a test above: the table and this list must agree.
TEST(Rule, EveryRuleIsTested) {
    std::set<std::string_view> tested{"fold-constants", "fold-nested-constants", "multiply-by-one",
                                      "multiply-by-zero", "add-zero", "subtract-zero", "subtract-self",
                                      "subtract-subtraction", "subtract-addend", "add-subtrahend", "min-max-self",
                                      "lerp-same-ends", "lerp-at-zero", "lerp-at-one", "lerp-from-zero",
                                      "lerp-to-zero", "lerp-from-blend", "lerp-from-offset", "identity-swizzle",
                                      "swizzle-of-swizzle"};
    std::set<std::string_view> table;
    for (const auto& rule : rewrite_rules()) table.insert(rule.name);
    EXPECT_EQ(table, tested);
}

// --- the pass as a whole -----------------------------------------------------------------

TEST(Simplify, LeavesAnAlreadySimpleGraphAlone) {
    Builder b;
    Simplified result = simplified(b, b.add(b.mul(b.A, b.B), b.mul(b.C, b.D)));
    EXPECT_EQ(result.text, "out = ((A * B) + (C * D));");
    EXPECT_TRUE(result.rules.empty());
    EXPECT_EQ(result.nodes, 7u); // T is not reached
}

TEST(Simplify, ReachesAFixedPointThroughChainsOfRules) {
    Builder b;
    // lerp(A·1 + 0, B, 1 − (1 − 0)) → lerp(A, B, 0) → A
    NodeId t = b.complement(b.complement(b.k(0)));
    Simplified result = simplified(b, b.lerp(b.add(b.mul(b.A, b.k(1)), b.k(0)), b.B, t));
    EXPECT_EQ(result.text, "out = A;");
    EXPECT_EQ(result.nodes, 1u);
}

TEST(Simplify, RunsUntilARoundChangesNothing) {
    Builder b;
    b.graph.output = {b.mul(b.A, b.k(1)), b.mul(b.A, b.k(1))};
    SimplifyLog log;
    simplify(b.graph, &log);
    EXPECT_EQ(log.rounds, 2); // one round rewrites, the next finds nothing
    SimplifyLog unchanged;
    b.graph.output = {b.A, b.A};
    simplify(b.graph, &unchanged);
    EXPECT_EQ(unchanged.rounds, 1);
}

TEST(Simplify, ColourAndAlphaAreSimplifiedApart) {
    Builder b;
    b.graph.output = {b.mul(b.A, b.k(1)), b.lerp(b.B, b.C, b.k(0))};
    Graph result = simplify(b.graph);
    EXPECT_EQ(ir::print_output(result), "out.rgb = A; out.a = B;");
    EXPECT_EQ(result.size(), 2u);
}

TEST(Simplify, OutputsThatBecomeOneNodeShareIt) {
    Builder b;
    b.graph.output = {b.mul(b.A, b.k(1)), b.add(b.A, b.k(0))};
    Graph result = simplify(b.graph);
    EXPECT_EQ(result.output.rgb, result.output.alpha);
    EXPECT_EQ(ir::print_output(result), "out = A;");
}

TEST(Simplify, KeepsSourceLocationsAndTheSource) {
    Builder b;
    b.graph.source_name = "<expr>";
    b.graph.source_text = "(A*1)*B + 0";
    // Rebuild with locations: A at 1, B at 6, the product at 0 (length 7), the sum at 0.
    Graph graph;
    graph.source_name = b.graph.source_name;
    graph.source_text = b.graph.source_text;
    NodeId a = graph.texture("A", locate(graph.source_text, 1));
    NodeId one = graph.constant(1.0, locate(graph.source_text, 3));
    NodeId a1 = graph.binary(Op::Multiply, a, one, locate(graph.source_text, 0, 5));
    NodeId bb = graph.texture("B", locate(graph.source_text, 6));
    NodeId product = graph.binary(Op::Multiply, a1, bb, locate(graph.source_text, 0, 7));
    NodeId sum = graph.binary(Op::Add, product, graph.constant(0.0, locate(graph.source_text, 10)),
                              locate(graph.source_text, 0, 11));
    graph.output = {sum, sum};
    Graph result = simplify(graph);
    ASSERT_EQ(ir::print_output(result), "out = (A * B);");
    EXPECT_EQ(result.source_name, "<expr>");
    EXPECT_EQ(result.source_text, "(A*1)*B + 0");
    ASSERT_EQ(result.size(), 3u);
    EXPECT_EQ(result.location(0), locate(graph.source_text, 1)); // A
    EXPECT_EQ(result.location(1), locate(graph.source_text, 6)); // B
    EXPECT_EQ(result.location(2), locate(graph.source_text, 0, 7)); // the product A·B, rebuilt from (A·1)·B
}

TEST(Simplify, AnEmptyGraphStaysEmpty) {
    Graph empty;
    EXPECT_EQ(simplify(empty).size(), 0u);
}

TEST(WithoutDeadNodes, KeepsOnlyWhatTheOutputReachesInOrder) {
    Builder b;
    NodeId cd = b.mul(b.C, b.D);
    b.graph.output = {cd, b.A};
    Graph result = without_dead_nodes(b.graph);
    EXPECT_EQ(result.size(), 4u); // A, C, D, C·D
    EXPECT_EQ(ir::print_output(result), "out.rgb = (C * D); out.a = A;");
    EXPECT_EQ(result.output.alpha, 0u);
}

} // namespace
} // namespace passplan::compiler
