// Every error the language reports, with its exact text: header, source line and caret.
// Longer programs live in tests/golden/diagnostics/ (NAME.pp and the expected NAME.txt).

#include "grammar/parse.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace passplan::grammar {
namespace {

// The rendered diagnostic of parsing `source`, or "accepted" if it parses.
std::string diagnostic_of(std::string_view source, std::string_view where = "<expr>") {
    try {
        parse_program(source, where);
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "accepted";
}

TEST(Diagnostics, UnexpectedCharacter) {
    EXPECT_EQ(diagnostic_of("A $ B"), "<expr>:1:3: error: unexpected character '$'\n"
                                      "A $ B\n"
                                      "  ^\n");
    EXPECT_EQ(diagnostic_of("A / B"), "<expr>:1:3: error: unexpected character '/'\n"
                                      "A / B\n"
                                      "  ^\n");
    EXPECT_EQ(diagnostic_of("A + é"), "<expr>:1:5: error: unexpected character 'é'\n"
                                      "A + é\n"
                                      "    ^\n");
    EXPECT_EQ(diagnostic_of("A\x01"), "<expr>:1:2: error: unexpected byte 0x01\n"
                                      "A?\n"
                                      " ^\n");
}

TEST(Diagnostics, MissingOperand) {
    EXPECT_EQ(diagnostic_of("A +"), "<expr>:1:4: error: expected an operand after '+'\n"
                                    "A +\n"
                                    "   ^\n");
    EXPECT_EQ(diagnostic_of("A * (B - )"), "<expr>:1:10: error: expected an operand after '-'\n"
                                           "A * (B - )\n"
                                           "         ^\n");
    EXPECT_EQ(diagnostic_of("A ++ B"), "<expr>:1:4: error: expected an operand after '+'\n"
                                       "A ++ B\n"
                                       "   ^\n");
    EXPECT_EQ(diagnostic_of("-"), "<expr>:1:2: error: expected an operand after '-'\n"
                                  "-\n"
                                  " ^\n");
    EXPECT_EQ(diagnostic_of("+ A"), "<expr>:1:1: error: expected an operand before '+'\n"
                                    "+ A\n"
                                    "^\n");
    EXPECT_EQ(diagnostic_of("lerp(A,)"), "<expr>:1:8: error: expected an operand after ','\n"
                                         "lerp(A,)\n"
                                         "       ^\n");
    EXPECT_EQ(diagnostic_of("let x = ;"), "<expr>:1:9: error: expected an expression after '='\n"
                                          "let x = ;\n"
                                          "        ^\n");
}

TEST(Diagnostics, MissingOperandAtTheEndPointsAfterTheLastToken) {
    EXPECT_EQ(diagnostic_of("A +\n\n// nothing follows\n"),
              "<expr>:1:4: error: expected an operand after '+'\n"
              "A +\n"
              "   ^\n");
}

TEST(Diagnostics, UnbalancedOpeningParenthesis) {
    EXPECT_EQ(diagnostic_of("(A + B"),
              "<expr>:1:1: error: unbalanced parenthesis: this '(' is never closed\n"
              "(A + B\n"
              "^\n");
    EXPECT_EQ(diagnostic_of("A((B + C)"),
              "<expr>:1:2: error: unbalanced parenthesis: this '(' is never closed\n"
              "A((B + C)\n"
              " ^\n");
    EXPECT_EQ(diagnostic_of("lerp(A, B, C"),
              "<expr>:1:5: error: unbalanced parenthesis: this '(' is never closed\n"
              "lerp(A, B, C\n"
              "    ^\n");
    EXPECT_EQ(diagnostic_of("out = (A; B"),
              "<expr>:1:7: error: unbalanced parenthesis: this '(' is never closed\n"
              "out = (A; B\n"
              "      ^\n");
}

TEST(Diagnostics, UnbalancedClosingParenthesis) {
    EXPECT_EQ(diagnostic_of("A + B)"),
              "<expr>:1:6: error: unbalanced parenthesis: this ')' has no matching '('\n"
              "A + B)\n"
              "     ^\n");
    EXPECT_EQ(diagnostic_of(")"),
              "<expr>:1:1: error: unbalanced parenthesis: this ')' has no matching '('\n"
              ")\n"
              "^\n");
    EXPECT_EQ(diagnostic_of("let x = (A));"),
              "<expr>:1:12: error: unbalanced parenthesis: this ')' has no matching '('\n"
              "let x = (A));\n"
              "           ^\n");
}

TEST(Diagnostics, SomethingElseWhereABracketShouldClose) {
    EXPECT_EQ(diagnostic_of("(A = B)"), "<expr>:1:4: error: expected ')' before '='\n"
                                        "(A = B)\n"
                                        "   ^\n");
    EXPECT_EQ(diagnostic_of("min(A = B)"), "<expr>:1:7: error: expected ',' or ')' before '='\n"
                                           "min(A = B)\n"
                                           "      ^\n");
}

TEST(Diagnostics, UnknownFunction) {
    EXPECT_EQ(
        diagnostic_of("A + blend(A, B)"),
        "<expr>:1:5: error: unknown function 'blend' (the functions are lerp, dot3, min, max, "
        "rgb, rgba)\n"
        "A + blend(A, B)\n"
        "    ^\n");
}

TEST(Diagnostics, DeclaredNameIsNotAFunction) {
    EXPECT_EQ(diagnostic_of("texture d; d(A, B)"),
              "<expr>:1:12: error: 'd' is not a function; write 'd * (...)' to multiply\n"
              "texture d; d(A, B)\n"
              "           ^\n");
}

TEST(Diagnostics, WrongArgumentCount) {
    EXPECT_EQ(diagnostic_of("lerp(A, B)"), "<expr>:1:1: error: 'lerp' takes 3 arguments, not 2\n"
                                           "lerp(A, B)\n"
                                           "^\n");
    EXPECT_EQ(diagnostic_of("A dot3(A)"), "<expr>:1:3: error: 'dot3' takes 2 arguments, not 1\n"
                                          "A dot3(A)\n"
                                          "  ^\n");
    EXPECT_EQ(diagnostic_of("max(A, B, C)"), "<expr>:1:1: error: 'max' takes 2 arguments, not 3\n"
                                             "max(A, B, C)\n"
                                             "^\n");
    EXPECT_EQ(diagnostic_of("min()"), "<expr>:1:1: error: 'min' takes 2 arguments, not 0\n"
                                      "min()\n"
                                      "^\n");
    EXPECT_EQ(diagnostic_of("rgb(1, 0.5)"), "<expr>:1:1: error: 'rgb' takes 3 arguments, not 2\n"
                                            "rgb(1, 0.5)\n"
                                            "^\n");
    EXPECT_EQ(diagnostic_of("rgba(0, 0, 0)"), "<expr>:1:1: error: 'rgba' takes 4 arguments, not 3\n"
                                              "rgba(0, 0, 0)\n"
                                              "^\n");
}

TEST(Diagnostics, FunctionWithoutArguments) {
    EXPECT_EQ(diagnostic_of("lerp + A"),
              "<expr>:1:1: error: 'lerp' is a function and needs its arguments, as in 'lerp(...)'\n"
              "lerp + A\n"
              "^\n");
}

TEST(Diagnostics, UndeclaredLongName) {
    EXPECT_EQ(
        diagnostic_of("A + diffuse"),
        "<expr>:1:5: error: undeclared name 'diffuse': declare a texture with 'texture diffuse;' "
        "or bind it with 'let diffuse = ...;'\n"
        "A + diffuse\n"
        "    ^\n");
    // `Diffuse` is the texture D times the long name `iffuse`.
    EXPECT_EQ(
        diagnostic_of("Diffuse"),
        "<expr>:1:2: error: undeclared name 'iffuse': declare a texture with 'texture iffuse;' "
        "or bind it with 'let iffuse = ...;'\n"
        "Diffuse\n"
        " ^\n");
}

TEST(Diagnostics, SwizzleThatDoesNotExist) {
    EXPECT_EQ(
        diagnostic_of("A.xy"),
        "<expr>:1:2: error: swizzle '.xy' does not exist: write 1, 3 or 4 of the letters r, g, "
        "b, a (as in .a, .rgb, .bgra)\n"
        "A.xy\n"
        " ^\n");
    EXPECT_EQ(
        diagnostic_of("B + A.rg"),
        "<expr>:1:6: error: swizzle '.rg' does not exist: write 1, 3 or 4 of the letters r, g, "
        "b, a (as in .a, .rgb, .bgra)\n"
        "B + A.rg\n"
        "     ^\n");
    EXPECT_EQ(
        diagnostic_of("A.rgbar"),
        "<expr>:1:2: error: swizzle '.rgbar' does not exist: write 1, 3 or 4 of the letters r, "
        "g, b, a (as in .a, .rgb, .bgra)\n"
        "A.rgbar\n"
        " ^\n");
    EXPECT_EQ(diagnostic_of("A."),
              "<expr>:1:2: error: expected swizzle letters after '.', as in '.rgb' or '.a'\n"
              "A.\n"
              " ^\n");
    EXPECT_EQ(diagnostic_of("out.xy = A;"),
              "<expr>:1:1: error: 'out.xy' does not exist: write 'out', 'out.rgb' or 'out.a'\n"
              "out.xy = A;\n"
              "^\n");
}

TEST(Diagnostics, OutputGivenTwice) {
    EXPECT_EQ(diagnostic_of("out = A; out = B;"),
              "<expr>:1:10: error: output given twice (first at 1:1)\n"
              "out = A; out = B;\n"
              "         ^\n");
    EXPECT_EQ(diagnostic_of("A; B"), "<expr>:1:4: error: output given twice (first at 1:1)\n"
                                     "A; B\n"
                                     "   ^\n");
    EXPECT_EQ(diagnostic_of("out.rgb = A; out = B;"),
              "<expr>:1:14: error: output given twice (first at 1:1)\n"
              "out.rgb = A; out = B;\n"
              "             ^\n");
    EXPECT_EQ(diagnostic_of("out.a = A; out.rgb = B; out.a = C;"),
              "<expr>:1:25: error: output given twice (first at 1:1)\n"
              "out.a = A; out.rgb = B; out.a = C;\n"
              "                        ^\n");
    EXPECT_EQ(diagnostic_of("out.rgb = A; out.a = B;"), "accepted");
}

TEST(Diagnostics, NoOutput) {
    EXPECT_EQ(
        diagnostic_of("let x = A;"),
        "<expr>:1:11: error: the program has no output: write an expression, or 'out = ...;'\n"
        "let x = A;\n"
        "          ^\n");
    EXPECT_EQ(diagnostic_of(""),
              "<expr>:1:1: error: the program has no output: write an expression, or 'out = ...;'\n"
              "\n"
              "^\n");
}

TEST(Diagnostics, UseBeforeLet) {
    EXPECT_EQ(diagnostic_of("out = x; let x = A;"),
              "<expr>:1:7: error: 'x' is used before its 'let' (at 1:14)\n"
              "out = x; let x = A;\n"
              "      ^\n");
    EXPECT_EQ(diagnostic_of("let x = x + A; x"),
              "<expr>:1:9: error: 'x' is used before its 'let' (at 1:5)\n"
              "let x = x + A; x\n"
              "        ^\n");
    EXPECT_EQ(diagnostic_of("d; texture d;"),
              "<expr>:1:1: error: 'd' is used before its texture declaration (at 1:12)\n"
              "d; texture d;\n"
              "^\n");
}

TEST(Diagnostics, NamesDefinedTwiceOrReserved) {
    EXPECT_EQ(diagnostic_of("let x = A; let x = B; x"),
              "<expr>:1:16: error: 'x' is already defined (at 1:5)\n"
              "let x = A; let x = B; x\n"
              "               ^\n");
    EXPECT_EQ(diagnostic_of("texture d, d; d"),
              "<expr>:1:12: error: 'd' is already defined (at 1:9)\n"
              "texture d, d; d\n"
              "           ^\n");
    EXPECT_EQ(diagnostic_of("let min = A; A"),
              "<expr>:1:5: error: 'min' is the name of a function\n"
              "let min = A; A\n"
              "    ^\n");
    const std::string reserved = "error: 'fog_coordinate' is reserved for the fog's eye distance (bound with "
                                 "--bind fog_coordinate=...); choose another name\n";
    EXPECT_EQ(diagnostic_of("texture fog_coordinate; A*fog_coordinate"),
              "<expr>:1:9: " + reserved + "texture fog_coordinate; A*fog_coordinate\n        ^\n");
    EXPECT_EQ(diagnostic_of("let fog_coordinate = A; A"),
              "<expr>:1:5: " + reserved + "let fog_coordinate = A; A\n    ^\n");
    EXPECT_EQ(diagnostic_of("A*fog_coordinate"), "<expr>:1:3: " + reserved + "A*fog_coordinate\n  ^\n");
    EXPECT_EQ(diagnostic_of("let out = A; A"),
              "<expr>:1:5: error: expected a name after 'let': 'out' is a reserved word\n"
              "let out = A; A\n"
              "    ^\n");
    EXPECT_EQ(
        diagnostic_of("texture A;"),
        "<expr>:1:9: error: expected a name after 'texture': a capital letter with digits ('A') "
        "is already a texture; declared names start with a lower-case letter\n"
        "texture A;\n"
        "        ^\n");
}

TEST(Diagnostics, StatementStructure) {
    EXPECT_EQ(diagnostic_of("let x = A"),
              "<expr>:1:10: error: expected ';' at the end of the statement\n"
              "let x = A\n"
              "         ^\n");
    EXPECT_EQ(diagnostic_of("let x A;"), "<expr>:1:7: error: expected '=' after 'x'\n"
                                         "let x A;\n"
                                         "      ^\n");
    EXPECT_EQ(diagnostic_of("A = B"), "<expr>:1:3: error: expected ';' before '='\n"
                                      "A = B\n"
                                      "  ^\n");
    EXPECT_EQ(diagnostic_of("texture a, ;"), "<expr>:1:12: error: expected a name after ','\n"
                                             "texture a, ;\n"
                                             "           ^\n");
    EXPECT_EQ(diagnostic_of("let x = A\nout = x;"), "<expr>:2:1: error: expected ';' before 'out'\n"
                                                    "out = x;\n"
                                                    "^\n");
}

TEST(Diagnostics, ColourConstants) {
    EXPECT_EQ(diagnostic_of("#ff80"),
              "<expr>:1:1: error: a colour constant has 6 or 8 hexadecimal digits after '#'\n"
              "#ff80\n"
              "^\n");
    // Seven digits: a texture after a colour needs a space (#ff8000 A).
    EXPECT_EQ(diagnostic_of("#ff8000A"),
              "<expr>:1:1: error: a colour constant has 6 or 8 hexadecimal digits after '#'\n"
              "#ff8000A\n"
              "^\n");
    EXPECT_EQ(diagnostic_of("rgb(1, 2, 0)"),
              "<expr>:1:8: error: a colour component is a number from 0 to 1\n"
              "rgb(1, 2, 0)\n"
              "       ^\n");
    EXPECT_EQ(diagnostic_of("rgb(A, 0, 0)"),
              "<expr>:1:5: error: a colour component is a number from 0 to 1\n"
              "rgb(A, 0, 0)\n"
              "    ^\n");
}

TEST(Diagnostics, WhereNamesTheFile) {
    EXPECT_EQ(diagnostic_of("let x = A;\nout = x $ B;\n", "shader.pp"),
              "shader.pp:2:9: error: unexpected character '$'\n"
              "out = x $ B;\n"
              "        ^\n");
}

// tests/golden/diagnostics/NAME.pp parsed as "NAME.pp" gives exactly NAME.txt.
TEST(Diagnostics, GoldenFiles) {
    namespace fs = std::filesystem;
    fs::path folder = fs::path(PASSPLAN_SOURCE_DIR) / "tests/golden/diagnostics";
    std::vector<fs::path> programs;
    for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.path().extension() == ".pp") programs.push_back(entry.path());
    }
    std::sort(programs.begin(), programs.end());
    ASSERT_GE(programs.size(), 6u);
    for (const fs::path& program : programs) {
        fs::path expected = fs::path(program).replace_extension(".txt");
        SCOPED_TRACE(program.filename().string());
        EXPECT_EQ(diagnostic_of(read_file(program.string()), program.filename().string()),
                  read_file(expected.string()));
    }
}

} // namespace
} // namespace passplan::grammar
