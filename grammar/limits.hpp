#pragma once
// Limits on what the parser accepts. They keep every recursive walk of a program (parser,
// printer, JSON writer, compiler) far from the end of the stack, and say so with a clear
// diagnostic instead of crashing on hostile or generated input.

#include <cstddef>

namespace passplan::grammar {

// The most bytes a program may have (1 MiB).
inline constexpr std::size_t max_source_bytes = std::size_t(1) << 20;

// How deep an expression tree may be: every operator, negation, call and swizzle is one
// level, a name or constant is level 1.
inline constexpr int max_nesting_depth = 256;

// How many brackets, unary minuses and call argument lists may be open at once while
// parsing. Twice the tree depth, so that the fully parenthesised print of every accepted
// tree, which spends a bracket and a minus on each negation, reads back.
inline constexpr int max_bracket_depth = 2 * max_nesting_depth;

} // namespace passplan::grammar
