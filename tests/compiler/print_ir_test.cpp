#include "compiler/print_ir.hpp"

#include "compiler/lower.hpp"
#include "compiler/simplify.hpp"
#include "grammar/parse.hpp"

#include <gtest/gtest.h>

namespace passplan::ir {
namespace {

TEST(PrintIr, BinaryOperationsAreFullyParenthesised) {
    Graph graph;
    NodeId a = graph.texture("A"), b = graph.texture("B"), c = graph.texture("C"), d = graph.texture("D");
    NodeId sum = graph.binary(Op::Add, graph.binary(Op::Multiply, a, b), graph.binary(Op::Multiply, c, d));
    EXPECT_EQ(print_node(graph, sum), "((A * B) + (C * D))");
    EXPECT_EQ(print_node(graph, graph.binary(Op::Subtract, b, a)), "(B - A)");
}

TEST(PrintIr, SubtractionFromZeroIsANegation) {
    Graph graph;
    NodeId a = graph.texture("A");
    EXPECT_EQ(print_node(graph, graph.binary(Op::Subtract, graph.constant(0.0), a)), "(-A)");
    EXPECT_EQ(print_node(graph, graph.binary(Op::Subtract, graph.constant(1.0), a)), "(1 - A)");
}

TEST(PrintIr, CallsAndInputs) {
    Graph graph;
    NodeId a = graph.texture("diffuse"), b = graph.texture("T1"), color = graph.primary_color();
    EXPECT_EQ(print_node(graph, graph.lerp(a, b, color)), "lerp(diffuse, T1, color)");
    // Commutative operands print in byte order of their text: upper case first.
    EXPECT_EQ(print_node(graph, graph.binary(Op::Dot3, a, b)), "dot3(T1, diffuse)");
    EXPECT_EQ(print_node(graph, graph.binary(Op::Min, a, b)), "min(T1, diffuse)");
    EXPECT_EQ(print_node(graph, graph.binary(Op::Max, b, a)), "max(T1, diffuse)");
    EXPECT_EQ(print_node(graph, graph.binary(Op::Subtract, a, b)), "(diffuse - T1)");
}

TEST(PrintIr, ConstantsPickTheShortestExactNotation) {
    EXPECT_EQ(print_constant({0.5, 0.5, 0.5, 0.5}), "0.5");
    EXPECT_EQ(print_constant({2, 2, 2, 2}), "2");
    EXPECT_EQ(print_constant({0, 0, 0, 0}), "0");
    EXPECT_EQ(print_constant({-0.25, -0.25, -0.25, -0.25}), "(-0.25)");
    EXPECT_EQ(print_constant({1, 128 / 255.0, 0, 1}), "#ff8000");
    EXPECT_EQ(print_constant({1, 128 / 255.0, 0, 128 / 255.0}), "#ff800080");
    EXPECT_EQ(print_constant({1, 0.5, 0, 1}), "rgb(1, 0.5, 0)");
    EXPECT_EQ(print_constant({1, 0.5, 0, 0.25}), "rgba(1, 0.5, 0, 0.25)");
    EXPECT_EQ(print_constant({2, -1, 0, 1}), "rgb(2, -1, 0)");
    // The shortest decimal that reads back as the same double.
    EXPECT_EQ(print_constant({0.1, 0.1, 0.1, 0.1}), "0.1");
    EXPECT_EQ(print_constant({1 / 3.0, 1 / 3.0, 1 / 3.0, 1 / 3.0}), "0.3333333333333333");
}

TEST(PrintIr, SwizzlesUseOneThreeOrFourLetters) {
    Graph graph;
    NodeId a = graph.texture("A"), b = graph.texture("B");
    EXPECT_EQ(print_node(graph, graph.swizzle(a, {3, 3, 3, 3})), "A.a");
    EXPECT_EQ(print_node(graph, graph.swizzle(a, {0, 0, 0, 0})), "A.r");
    EXPECT_EQ(print_node(graph, graph.swizzle(a, {2, 1, 0, 3})), "A.bgr");
    EXPECT_EQ(print_node(graph, graph.swizzle(a, {3, 3, 3, 0})), "A.aaar");
    EXPECT_EQ(print_node(graph, graph.swizzle(graph.binary(Op::Multiply, a, b), {3, 3, 3, 3})), "(A * B).a");
    EXPECT_EQ(print_node(graph, graph.swizzle(graph.constant(0.5), {3, 3, 3, 3})), "(0.5).a");
    EXPECT_EQ(print_node(graph, graph.swizzle(graph.constant({1, 0, 0, 1}), {0, 0, 0, 0})), "(#ff0000).r");
    EXPECT_EQ(print_node(graph, graph.swizzle(graph.lerp(a, b, a), {1, 1, 1, 1})), "lerp(A, B, A).g");
    EXPECT_EQ(print_node(graph, graph.swizzle(graph.primary_color(), {3, 3, 3, 3})), "color.a");
}

TEST(PrintIr, TheTextDoesNotDependOnTheOrderNodesWereMade) {
    Graph first, second;
    NodeId ab = first.binary(Op::Multiply, first.texture("A"), first.texture("B"));
    NodeId cd = first.binary(Op::Multiply, first.texture("C"), first.texture("D"));
    NodeId dc = second.binary(Op::Multiply, second.texture("D"), second.texture("C"));
    NodeId ba = second.binary(Op::Multiply, second.texture("B"), second.texture("A"));
    EXPECT_EQ(print_node(first, first.binary(Op::Add, ab, cd)), "((A * B) + (C * D))");
    EXPECT_EQ(print_node(second, second.binary(Op::Add, dc, ba)), "((A * B) + (C * D))");
}

TEST(PrintIr, SharedSubexpressionsPrintAtEveryUse) {
    Graph graph;
    NodeId ab = graph.binary(Op::Add, graph.texture("A"), graph.texture("B"));
    EXPECT_EQ(print_node(graph, graph.binary(Op::Multiply, ab, ab)), "((A + B) * (A + B))");
}

TEST(PrintIr, OutputIsOneStatementOrTwo) {
    Graph graph;
    NodeId a = graph.texture("A"), b = graph.texture("B");
    graph.output = {a, a};
    EXPECT_EQ(print_output(graph), "out = A;");
    graph.output = {a, b};
    EXPECT_EQ(print_output(graph), "out.rgb = A; out.a = B;");
}

TEST(PrintGraph, ListsEveryNodeInIdOrder) {
    Graph graph;
    NodeId a = graph.texture("A");
    NodeId half = graph.constant(0.5);
    NodeId product = graph.binary(Op::Multiply, a, half);
    NodeId alpha = graph.swizzle(a, {3, 3, 3, 3});
    NodeId mixed = graph.lerp(product, graph.primary_color(), alpha);
    graph.output = {mixed, alpha};
    EXPECT_EQ(print_graph(graph), "%0 = texture A\n"
                                  "%1 = constant 0.5\n"
                                  "%2 = multiply %0 %1\n"
                                  "%3 = swizzle %0 .a\n"
                                  "%4 = color\n"
                                  "%5 = lerp %2 %4 %3\n"
                                  "output %5 %3\n");
    EXPECT_EQ(print_graph(Graph{}), "");
}

// The text is a program: parsing and lowering it gives the same graph back (the same nodes,
// perhaps numbered differently, so the same text).
TEST(PrintIr, TheTextParsesBackToTheSameGraph) {
    auto lowered = [](const std::string& source) {
        return compiler::simplify(compiler::lower(grammar::parse_program(source, "<expr>"), "<expr>", source));
    };
    for (std::string source : {"AB + CD", "B - -A", "lerp(A, B, color).a", "dot3(A, rgb(0.5, 0.5, 1))",
                               "min(A, 0.25) + max(B.bgr, #ff8000)", "(A + B).abgr * 0.1", "1 - AB",
                               "out.rgb = A + B;\nout.a = C.a;", "out.rgb = A;", "#ff800080 * A.g",
                               "let x = A - B;\nx * x + (x).r", "rgba(0.25, 0.5, 0.75, 0) + color"}) {
        Graph first = lowered(source);
        std::string text = print_output(first);
        Graph second = lowered(text);
        EXPECT_EQ(print_output(second), text) << source;
        EXPECT_EQ(second.size(), first.size()) << source;
    }
}

// Twenty squarings would print 2^20 copies of (A + B): the program names every shared
// operation once instead, and still reads back as the same graph.
TEST(PrintIr, DeeplySharedGraphsPrintAsLets) {
    std::string source = "let a0 = A + B;";
    for (int i = 1; i <= 20; ++i) source += " let a" + std::to_string(i) + " = a" + std::to_string(i - 1) + " * a" + std::to_string(i - 1) + ";";
    source += " out = a20 + C;";
    Graph first = compiler::lower(grammar::parse_program(source, "<expr>"), "<expr>", source);
    std::string text = print_output(first);
    EXPECT_EQ(text.rfind("let v0 = (A + B); let v1 = (v0 * v0); let v2 = (v1 * v1); ", 0), 0u) << text;
    EXPECT_NE(text.find("let v19 = (v18 * v18); out = ((v19 * v19) + C);"), std::string::npos) << text;
    Graph second = compiler::lower(grammar::parse_program(text, "<expr>"), "<expr>", text);
    EXPECT_EQ(print_output(second), text);
    EXPECT_EQ(second.size(), first.size());
    // A node's own text is cut instead.
    std::string node = print_node(first, first.output.rgb);
    EXPECT_EQ(node.size(), 2000 + std::string("…").size());
    EXPECT_EQ(node.substr(node.size() - 3), "…");
}

// Temporaries ("$id") print under the names a plan gives them; operands keep the order of
// the graph's own names, so only the names change.
TEST(PrintIr, ANamerRenamesTexturesAndKeepsTheOrder) {
    Graph graph;
    NodeId a = graph.texture("A");
    NodeId spilled = graph.texture("$7");
    NodeId product = graph.binary(Op::Multiply, a, spilled);
    const TextureNamer namer = [](const std::string& name) { return name == "$7" ? std::string("t0") : name; };
    EXPECT_EQ(print_node(graph, product), "($7 * A)");
    EXPECT_EQ(print_node(graph, product, namer), "(t0 * A)");
    EXPECT_EQ(print_node(graph, graph.swizzle(product, {3, 3, 3, 3}), namer), "(t0 * A).a");
    EXPECT_EQ(print_node(graph, a, namer), "A");
}

} // namespace
} // namespace passplan::ir
