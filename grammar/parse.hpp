#pragma once
// The entry point of the grammar library: source text in, checked ast::Program out.
//
//   ast::Program program = grammar::parse_program("AB + CD", "<expr>");
//
// Syntax errors, semantic errors (names, calls, swizzles, outputs) and the limits of
// grammar/limits.hpp all throw passplan::InputError whose diagnostic reads
// `<where>:<line>:<col>: error: <what>`, then the source line and a caret.

#include "grammar/ast.hpp"

#include <string_view>

namespace passplan::grammar {

// `where` names the source in diagnostics: a file name, or "<expr>" for a command-line
// expression.
ast::Program parse_program(std::string_view source, std::string_view where = "<expr>");

} // namespace passplan::grammar
