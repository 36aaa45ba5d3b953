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

// The caret counts characters, not bytes; what a terminal cannot show is '?'.
TEST(Diagnostic, ShowsTheLineAsATerminalWould) {
    std::string source = "\"\xc3\xa9t\xc3\xa9\": $";
    Diagnostic accented = make_diagnostic("s.json", source, locate(source, 10), "unexpected character '$'");
    EXPECT_EQ(accented.render(), "s.json:1:11: error: unexpected character '$'\n\"\xc3\xa9t\xc3\xa9\": $\n        ^\n");
    std::string raw = std::string("A\x00\x1b[31m\xff B", 10);
    Diagnostic controls = make_diagnostic("s.pp", raw, locate(raw, 9), "unexpected character 'B'");
    EXPECT_EQ(controls.render(), "s.pp:1:10: error: unexpected character 'B'\nA??[31m? B\n         ^\n");
}

// A long line (minified JSON) is shown as 160 bytes around the caret.
TEST(Diagnostic, CutsALongLineAroundTheCaret) {
    std::string source = std::string(1000, 'a') + "$" + std::string(1000, 'b');
    Diagnostic diagnostic = make_diagnostic("m.json", source, locate(source, 1000), "unexpected character '$'");
    EXPECT_EQ(diagnostic.render(), "m.json:1:1001: error: unexpected character '$'\n…" + std::string(80, 'a') + "$" +
                                       std::string(79, 'b') + "…\n" + std::string(81, ' ') + "^\n");
}

TEST(InputError, WithoutLocationPrintsOnlyTheMessage) {
    InputError error("unknown target 'gles3'");
    EXPECT_EQ(error.diagnostic().render(), "passplan: error: unknown target 'gles3'\n");
}

} // namespace
} // namespace passplan
