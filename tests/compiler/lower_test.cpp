#include "compiler/lower.hpp"

#include "compiler/print_ir.hpp"
#include "grammar/parse.hpp"

#include <gtest/gtest.h>

namespace passplan::compiler {
namespace {

ir::Graph lowered(const std::string& source) {
    return lower(grammar::parse_program(source, "<expr>"), "<expr>", source);
}

// The graph node by node (print_graph's format).
std::string graph_of(const std::string& source) { return ir::print_graph(lowered(source)); }

TEST(Lower, JuxtapositionAndSumsAreProductsAndAdds) {
    EXPECT_EQ(graph_of("AB + CD"), "%0 = texture A\n"
                                   "%1 = texture B\n"
                                   "%2 = multiply %0 %1\n"
                                   "%3 = texture C\n"
                                   "%4 = texture D\n"
                                   "%5 = multiply %3 %4\n"
                                   "%6 = add %2 %5\n"
                                   "output %6 %6\n");
}

TEST(Lower, SubtractionKeepsItsOperandOrder) {
    EXPECT_EQ(graph_of("B - A"), "%0 = texture B\n"
                                 "%1 = texture A\n"
                                 "%2 = subtract %0 %1\n"
                                 "output %2 %2\n");
}

TEST(Lower, NumbersAreConstantsInEveryChannel) {
    ir::Graph graph = lowered("2A + 0.5");
    EXPECT_EQ(ir::print_graph(graph), "%0 = constant 2\n"
                                      "%1 = texture A\n"
                                      "%2 = multiply %0 %1\n"
                                      "%3 = constant 0.5\n"
                                      "%4 = add %2 %3\n"
                                      "output %4 %4\n");
    EXPECT_EQ(graph[0].value, (ir::Vec4{2, 2, 2, 2}));
    EXPECT_EQ(graph[3].value, (ir::Vec4{0.5, 0.5, 0.5, 0.5}));
}

TEST(Lower, ColourConstantsAreTheirExactVectors) {
    EXPECT_EQ(lowered("#ff8000")[0].value, (ir::Vec4{1, 128 / 255.0, 0, 1}));
    EXPECT_EQ(lowered("#ff800080")[0].value, (ir::Vec4{1, 128 / 255.0, 0, 128 / 255.0}));
    EXPECT_EQ(lowered("rgb(1, 0.5, 0)")[0].value, (ir::Vec4{1, 0.5, 0, 1}));
    EXPECT_EQ(lowered("rgba(0.25, 0.5, 0.75, 0)")[0].value, (ir::Vec4{0.25, 0.5, 0.75, 0}));
    EXPECT_EQ(graph_of("#ff8000"), "%0 = constant #ff8000\noutput %0 %0\n");
}

TEST(Lower, ColorIsThePrimaryColour) {
    EXPECT_EQ(graph_of("A color"), "%0 = texture A\n"
                                   "%1 = color\n"
                                   "%2 = multiply %0 %1\n"
                                   "output %2 %2\n");
}

TEST(Lower, UnaryMinusIsSubtractionFromZero) {
    EXPECT_EQ(graph_of("B - -A"), "%0 = texture B\n"
                                  "%1 = texture A\n"
                                  "%2 = constant 0\n"
                                  "%3 = subtract %2 %1\n"
                                  "%4 = subtract %0 %3\n"
                                  "output %4 %4\n");
}

TEST(Lower, FunctionsAreTheirOps) {
    EXPECT_EQ(graph_of("lerp(A, B, T0)"), "%0 = texture A\n"
                                          "%1 = texture B\n"
                                          "%2 = texture T0\n"
                                          "%3 = lerp %0 %1 %2\n"
                                          "output %3 %3\n");
    EXPECT_EQ(graph_of("dot3(A, B)"), "%0 = texture A\n%1 = texture B\n%2 = dot3 %0 %1\noutput %2 %2\n");
    EXPECT_EQ(graph_of("min(A, B)"), "%0 = texture A\n%1 = texture B\n%2 = min %0 %1\noutput %2 %2\n");
    EXPECT_EQ(graph_of("max(B, A)"), "%0 = texture B\n%1 = texture A\n%2 = max %0 %1\noutput %2 %2\n");
}

TEST(Lower, SwizzlesFollowTheLanguage) {
    // One letter fills all four channels, three keep alpha, four are exact.
    EXPECT_EQ(graph_of("A.a"), "%0 = texture A\n%1 = swizzle %0 .a\noutput %1 %1\n");
    EXPECT_EQ(lowered("A.a")[1].pattern, (std::array<std::uint8_t, 4>{3, 3, 3, 3}));
    EXPECT_EQ(lowered("A.g")[1].pattern, (std::array<std::uint8_t, 4>{1, 1, 1, 1}));
    EXPECT_EQ(lowered("A.bgr")[1].pattern, (std::array<std::uint8_t, 4>{2, 1, 0, 3}));
    EXPECT_EQ(lowered("A.aaa")[1].pattern, (std::array<std::uint8_t, 4>{3, 3, 3, 3}));
    EXPECT_EQ(lowered("A.abgr")[1].pattern, (std::array<std::uint8_t, 4>{3, 2, 1, 0}));
    EXPECT_EQ(lowered("A.rgb")[1].pattern, (std::array<std::uint8_t, 4>{0, 1, 2, 3})); // simplify removes it
    EXPECT_EQ(graph_of("(A + B).a"), "%0 = texture A\n"
                                     "%1 = texture B\n"
                                     "%2 = add %0 %1\n"
                                     "%3 = swizzle %2 .a\n"
                                     "output %3 %3\n");
}

TEST(Lower, ALetIsOneSharedNode) {
    EXPECT_EQ(graph_of("let x = A + B;\nout = x * x;"), "%0 = texture A\n"
                                                        "%1 = texture B\n"
                                                        "%2 = add %0 %1\n"
                                                        "%3 = multiply %2 %2\n"
                                                        "output %3 %3\n");
    EXPECT_EQ(graph_of("let shade = AB;\nlet lit = shade + C;\nlit * shade"), "%0 = texture A\n"
                                                                              "%1 = texture B\n"
                                                                              "%2 = multiply %0 %1\n"
                                                                              "%3 = texture C\n"
                                                                              "%4 = add %2 %3\n"
                                                                              "%5 = multiply %2 %4\n" // operands in id order
                                                                              "output %5 %5\n");
}

TEST(Lower, IdenticalSubexpressionsAreOneNode) {
    EXPECT_EQ(graph_of("AB + AB"), "%0 = texture A\n"
                                   "%1 = texture B\n"
                                   "%2 = multiply %0 %1\n"
                                   "%3 = add %2 %2\n"
                                   "output %3 %3\n");
}

TEST(Lower, DeclaredTexturesAreTextures) {
    EXPECT_EQ(graph_of("texture diffuse, lightmap;\nout = diffuse * lightmap;"), "%0 = texture diffuse\n"
                                                                                "%1 = texture lightmap\n"
                                                                                "%2 = multiply %0 %1\n"
                                                                                "output %2 %2\n");
}

TEST(Lower, ColourAndAlphaAreTrackedApart) {
    EXPECT_EQ(graph_of("out.rgb = AB;\nout.a = C.a;"), "%0 = texture A\n"
                                                       "%1 = texture B\n"
                                                       "%2 = multiply %0 %1\n"
                                                       "%3 = texture C\n"
                                                       "%4 = swizzle %3 .a\n"
                                                       "output %2 %4\n");
    EXPECT_EQ(graph_of("out.a = C;\nout.rgb = A;"), "%0 = texture C\n%1 = texture A\noutput %1 %0\n");
}

TEST(Lower, AMissingHalfIsBlackOrOpaque) {
    EXPECT_EQ(graph_of("out.rgb = A;"), "%0 = texture A\n%1 = constant 1\noutput %0 %1\n");
    EXPECT_EQ(graph_of("out.a = B.a;"), "%0 = texture B\n"
                                        "%1 = swizzle %0 .a\n"
                                        "%2 = constant #000000\n"
                                        "output %2 %1\n");
}

TEST(Lower, KeepsTheSourceForDiagnostics) {
    ir::Graph graph = lower(grammar::parse_program("A + B", "shader.pp"), "shader.pp", "A + B");
    EXPECT_EQ(graph.source_name, "shader.pp");
    EXPECT_EQ(graph.source_text, "A + B");
}

TEST(Lower, EveryNodeRecordsWhereItWasWritten) {
    std::string source = "let s = A * B;\nout = s + lerp(C, 0.5, -color).a;";
    ir::Graph graph = lowered(source);
    ASSERT_EQ(ir::print_graph(graph), "%0 = texture A\n"
                                      "%1 = texture B\n"
                                      "%2 = multiply %0 %1\n"
                                      "%3 = texture C\n"
                                      "%4 = constant 0.5\n"
                                      "%5 = color\n"
                                      "%6 = constant 0\n"
                                      "%7 = subtract %6 %5\n"
                                      "%8 = lerp %3 %4 %7\n"
                                      "%9 = swizzle %8 .a\n"
                                      "%10 = add %2 %9\n"
                                      "output %10 %10\n");
    auto where = [&](ir::NodeId id) {
        auto location = graph.location(id);
        return location ? std::to_string(location->line) + ":" + std::to_string(location->column) + "+" +
                              std::to_string(location->length)
                        : std::string("none");
    };
    EXPECT_EQ(where(0), "1:9+1");   // A
    EXPECT_EQ(where(1), "1:13+1");  // B
    EXPECT_EQ(where(2), "1:9+5");   // A * B
    EXPECT_EQ(where(3), "2:16+1");  // C
    EXPECT_EQ(where(4), "2:19+3");  // 0.5
    EXPECT_EQ(where(5), "2:25+5");  // color
    EXPECT_EQ(where(6), "none");    // the 0 of a negation is not written
    EXPECT_EQ(where(7), "2:24+6");  // -color
    EXPECT_EQ(where(8), "2:11+20"); // lerp(...)
    EXPECT_EQ(where(10), "2:7+26"); // s + lerp(...).a
    // A diagnostic at a node puts its caret there.
    try {
        ir::fail_at(graph, 8, "no INTERPOLATE here");
        FAIL();
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(), "<expr>:2:11: error: no INTERPOLATE here\n"
                                               "out = s + lerp(C, 0.5, -color).a;\n"
                                               "          ^\n");
    }
}

TEST(Lower, ALongChainOfLetsDoesNotRecurse) {
    std::string source = "let x0 = A;\n";
    for (int i = 1; i <= 20000; ++i)
        source += "let x" + std::to_string(i) + " = x" + std::to_string(i - 1) + " + B;\n";
    source += "x20000";
    ir::Graph graph = lowered(source);
    EXPECT_EQ(graph.size(), 20002u); // A, B and one sum per let
    EXPECT_EQ(graph.output.rgb, 20001u);
    EXPECT_EQ(graph.location(20001)->line, 20001);
}

} // namespace
} // namespace passplan::compiler

namespace passplan::compiler {
namespace {

// The inputs whose alpha no output reads: through swizzles, DOT3 (red, green, blue only) and
// the separate outputs.
TEST(InputsWithoutAlphaReads, FollowEachOutputsChannels) {
    auto inputs = [](const std::string& source) { return ir::inputs_without_alpha_reads(lowered(source)); };
    using Names = std::set<std::string>;
    EXPECT_EQ(inputs("A*B"), Names{});
    EXPECT_EQ(inputs("out.rgb = A*B + C*D;"), (Names{"A", "B", "C", "D"}));
    EXPECT_EQ(inputs("out.rgb = A*B.a;"), Names{"A"});
    EXPECT_EQ(inputs("out.rgb = A*B.aaa;"), Names{"A"});
    EXPECT_EQ(inputs("out.rgb = lerp(A, B, C.a);"), (Names{"A", "B"}));
    EXPECT_EQ(inputs("out.rgb = A.bgr;"), Names{"A"});
    EXPECT_EQ(inputs("out.rgb = A.abgr;"), Names{}); // red is A's alpha
    EXPECT_EQ(inputs("out.rgb = A.rgba.gbar;"), Names{}); // blue is A's alpha
    EXPECT_EQ(inputs("out = dot3(A, B);"), (Names{"A", "B"})); // DOT3 reads red, green and blue
    EXPECT_EQ(inputs("out.a = A.r;"), Names{"A"});
    EXPECT_EQ(inputs("out.rgb = A; out.a = B.a;"), Names{"A"});
    EXPECT_EQ(inputs("let t = A*B; out.rgb = t; out.a = t.g;"), (Names{"A", "B"}));
    EXPECT_EQ(inputs("let t = A*B; out.rgb = t; out.a = t.a;"), Names{});
}

} // namespace
} // namespace passplan::compiler
