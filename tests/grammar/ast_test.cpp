#include "grammar/ast.hpp"

#include "grammar/parse.hpp"
#include "grammar/printer.hpp"

#include <gtest/gtest.h>

namespace passplan::ast {
namespace {

TEST(StructurallyEqual, IgnoresPositions) {
    Program spaced = grammar::parse_program("  A  +   B.a  ");
    Program tight = grammar::parse_program("A+B.a");
    EXPECT_TRUE(structurally_equal(spaced, tight));
    EXPECT_NE(span_of(std::get<Output>(spaced.statements[0]).value).offset,
              span_of(std::get<Output>(tight.statements[0]).value).offset);
}

TEST(StructurallyEqual, SeesOperatorsNamesValuesAndNotation) {
    auto same = [](std::string_view a, std::string_view b) {
        return structurally_equal(grammar::parse_program(a), grammar::parse_program(b));
    };
    EXPECT_TRUE(same("AB", "A * B"));
    EXPECT_FALSE(same("A + B", "A - B"));
    EXPECT_FALSE(same("A + B", "B + A"));
    EXPECT_FALSE(same("0.5", "0.25"));
    EXPECT_FALSE(same("#ffffff", "rgb(1, 1, 1)"));
    EXPECT_FALSE(same("A.rgb", "A.rgba"));
    EXPECT_FALSE(same("min(A, B)", "max(A, B)"));
    EXPECT_FALSE(same("out = A;", "A"));
    EXPECT_FALSE(same("out.rgb = A;", "out.a = A;"));
    EXPECT_FALSE(same("color", "C"));
    EXPECT_FALSE(same("texture a; a", "let a = B; a"));
}

TEST(Box, CopiesAreDeep) {
    Expression original = Box<Negate>(Negate{Name{"A", NameKind::texture, {}}, {}});
    Expression copy = original;
    std::get<Name>(std::get<Box<Negate>>(copy)->operand).text = "B";
    EXPECT_EQ(grammar::print_expression(original), "(-A)");
    EXPECT_EQ(grammar::print_expression(copy), "(-B)");
}

TEST(Spellings, OperatorsAndFunctions) {
    EXPECT_EQ(operator_symbol(BinaryOperator::add), "+");
    EXPECT_EQ(operator_symbol(BinaryOperator::subtract), "-");
    EXPECT_EQ(operator_symbol(BinaryOperator::multiply), "*");
    EXPECT_EQ(function_name(Function::lerp), "lerp");
    EXPECT_EQ(function_name(Function::dot3), "dot3");
    EXPECT_EQ(function_name(Function::min), "min");
    EXPECT_EQ(function_name(Function::max), "max");
    EXPECT_EQ(argument_count(Function::lerp), 3);
    EXPECT_EQ(argument_count(Function::dot3), 2);
    EXPECT_EQ(argument_count(Function::min), 2);
    EXPECT_EQ(argument_count(Function::max), 2);
}

} // namespace
} // namespace passplan::ast
