#include "grammar/printer.hpp"

#include "grammar/parse.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace passplan::grammar {
namespace {

TEST(FormatNumber, ShortestPlainDecimalThatReadsBack) {
    EXPECT_EQ(format_number(0), "0");
    EXPECT_EQ(format_number(2), "2");
    EXPECT_EQ(format_number(0.5), "0.5");
    EXPECT_EQ(format_number(0.1), "0.1");
    EXPECT_EQ(format_number(128 / 255.0), "0.5019607843137255");
    EXPECT_EQ(format_number(1e-7), "0.0000001"); // never an exponent: the grammar has none
    EXPECT_EQ(format_number(1e21), "1000000000000000000000");
}

TEST(FormatNumber, RejectsWhatNoProgramHolds) {
    EXPECT_THROW(format_number(-1), std::invalid_argument);
    EXPECT_THROW(format_number(1.0 / 0.0), std::invalid_argument);
}

TEST(Printer, FullyParenthesisesEveryOperation) {
    EXPECT_EQ(print_program(parse_program("AB + CD")), "((A * B) + (C * D))\n");
    EXPECT_EQ(print_program(parse_program("-A - -B")), "((-A) - (-B))\n");
    EXPECT_EQ(print_program(parse_program("lerp(A+B, C, 0.5).a")), "lerp((A + B), C, 0.5).a\n");
}

TEST(Printer, ColoursKeepTheirNotation) {
    EXPECT_EQ(print_program(parse_program("#FF8000 + #00000080 + rgb(1,0.5,0) + rgba(0,0,0,.5)")),
              "(((#ff8000 + #00000080) + rgb(1, 0.5, 0)) + rgba(0, 0, 0, 0.5))\n");
}

TEST(Printer, StatementsOnePerLine) {
    EXPECT_EQ(print_program(parse_program("texture diffuse,lightmap; let lit=diffuse lightmap;"
                                          "out.rgb=lit.rgb; out.a=1;")),
              "texture diffuse, lightmap;\n"
              "let lit = (diffuse * lightmap);\n"
              "out.rgb = lit.rgb;\n"
              "out.a = 1;\n");
}

TEST(Printer, ExpressionAlone) {
    ast::Program program = parse_program("A(B + color)");
    EXPECT_EQ(print_expression(std::get<ast::Output>(program.statements[0]).value),
              "(A * (B + color))");
}

} // namespace
} // namespace passplan::grammar
