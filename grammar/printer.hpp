#pragma once
// The canonical text of a program: fully parenthesised, one statement per line.
//
//   AB + CD        prints  ((A * B) + (C * D))
//   -A.a           prints  (-A.a)
//   lerp(A,B,0.5)  prints  lerp(A, B, 0.5)
//
// Every binary operation and negation is wrapped in parentheses, juxtaposition prints as
// `*`, numbers print as the shortest decimal that reads back as the same value, colour
// constants keep their notation. Parsing the printed text gives the same tree
// (structurally_equal), which the round-trip tests check.

#include "grammar/ast.hpp"

#include <string>

namespace passplan::grammar {

std::string print_expression(const ast::Expression& expression);

// One statement per line, each line ending in '\n'. A bare output expression prints bare;
// it takes a ';' only when statements follow it.
std::string print_program(const ast::Program& program);

// The shortest plain decimal (no exponent) that reads back as exactly `value`: 0.5, 2, 0.1.
std::string format_number(double value);

} // namespace passplan::grammar
