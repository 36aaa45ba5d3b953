#include "compiler/ir.hpp"

#include <gtest/gtest.h>

namespace passplan::ir {
namespace {

TEST(Graph, IdenticalSubexpressionsAreOneNode) {
    Graph graph;
    NodeId a = graph.texture("A"), b = graph.texture("B");
    NodeId ab = graph.binary(Op::Multiply, a, b);
    EXPECT_EQ(graph.texture("A"), a);
    EXPECT_EQ(graph.binary(Op::Multiply, a, b), ab);
    EXPECT_EQ(graph.size(), 3u);
}

TEST(Graph, CommutativeOperandsAreCanonicalised) {
    Graph graph;
    NodeId a = graph.texture("A"), b = graph.texture("B");
    EXPECT_EQ(graph.binary(Op::Multiply, b, a), graph.binary(Op::Multiply, a, b));
    EXPECT_EQ(graph.binary(Op::Add, b, a), graph.binary(Op::Add, a, b));
    EXPECT_NE(graph.binary(Op::Subtract, b, a), graph.binary(Op::Subtract, a, b));
}

TEST(Graph, ConstantsCompareByValueAndNegativeZeroIsZero) {
    Graph graph;
    EXPECT_EQ(graph.constant(0.5), graph.constant(Vec4{0.5, 0.5, 0.5, 0.5}));
    EXPECT_EQ(graph.constant(-0.0), graph.constant(0.0));
    EXPECT_NE(graph.constant(Vec4{1, 0, 0, 1}), graph.constant(Vec4{1, 0, 0, 0}));
}

TEST(Graph, LiveNodesAreTheOnesTheOutputReaches) {
    Graph graph;
    NodeId a = graph.texture("A"), b = graph.texture("B"), c = graph.texture("C");
    NodeId ab = graph.binary(Op::Multiply, a, b);
    graph.output = {ab, ab};
    EXPECT_EQ(live_nodes(graph), (std::vector<NodeId>{a, b, ab}));
    (void)c;
}

TEST(Graph, FailAtPointsACaretAtTheNodesSource) {
    Graph graph;
    graph.source_name = "<expr>";
    graph.source_text = "dot3(A, B)";
    NodeId a = graph.texture("A", locate(graph.source_text, 5));
    try {
        fail_at(graph, a, "gl11 has no DOT3 combiner");
        FAIL();
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(), "<expr>:1:6: error: gl11 has no DOT3 combiner\ndot3(A, B)\n     ^\n");
    }
}

} // namespace
} // namespace passplan::ir
