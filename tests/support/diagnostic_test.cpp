#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

namespace passplan {
namespace {

TEST(Locate, CountsLinesAndColumnsFromOne) {
    std::string_view source = "let x = A;\nout = x +\n";
    EXPECT_EQ(locate(source, 0).line, 1);
    EXPECT_EQ(locate(source, 0).column, 1);
    SourceLocation plus = locate(source, 19);
    EXPECT_EQ(plus.line, 2);
    EXPECT_EQ(plus.column, 9);
}

TEST(Diagnostic, RendersHeaderLineAndCaret) {
    std::string_view source = "A +";
    Diagnostic diagnostic = make_diagnostic("<expr>", source, locate(source, 3), "expected an operand after '+'");
    EXPECT_EQ(diagnostic.render(), "<expr>:1:4: error: expected an operand after '+'\n"
                                   "A +\n"
                                   "   ^\n");
}

TEST(Diagnostic, ShowsTheLineTheLocationIsOn) {
    std::string_view source = "let x = A;\nout = x $ B;\n";
    Diagnostic diagnostic = make_diagnostic("shader.pp", source, locate(source, 19), "unexpected character '$'");
    EXPECT_EQ(diagnostic.render(), "shader.pp:2:9: error: unexpected character '$'\n"
                                   "out = x $ B;\n"
                                   "        ^\n");
}

TEST(Diagnostic, KeepsTabsSoTheCaretLinesUp) {
    std::string_view source = "\tA $";
    Diagnostic diagnostic = make_diagnostic("f.pp", source, locate(source, 3), "unexpected character '$'");
    EXPECT_EQ(diagnostic.render(), "f.pp:1:4: error: unexpected character '$'\n\tA $\n\t  ^\n");
}

TEST(InputError, WithoutLocationPrintsOnlyTheMessage) {
    InputError error("unknown target 'gles3'");
    EXPECT_EQ(error.diagnostic().render(), "passplan: error: unknown target 'gles3'\n");
}

} // namespace
} // namespace passplan
