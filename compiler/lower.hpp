#pragma once
// lower: turns a checked program (grammar/ast.hpp) into the IR graph.
//
// Why: the AST is how the user wrote it; the IR is what it means. Lowering resolves `let`
// bindings (a binding is one shared node, however often it is used), maps every construct
// to its exact real operation, and tracks colour and alpha apart, because a target may
// combine them differently:
//
//   out = X;                  → Output{X, X}
//   out.rgb = X; out.a = Y;   → Output{X, Y}
//   out.rgb = X;              → Output{X, 1}          (alpha defaults to 1)
//   out.a = Y;                → Output{rgb(0, 0, 0), Y} (colour defaults to black)
//
// Numbers become constants with the value in all four channels; rgb()/rgba()/#hex become
// their exact vectors (#ff8000 is (1, 128/255, 0, 1)); `color` is PrimaryColor; a texture
// name is Texture; unary minus is Subtract(0, x); lerp, dot3, min and max are their ops;
// `x.sw` is a Swizzle with the channels the language defines (one letter fills all four,
// three set r, g, b and keep alpha, four are exact). Operands are lowered left to right and
// every node records where it was written, so a later diagnostic can put a caret under the
// subexpression.

#include "compiler/ir.hpp"
#include "grammar/ast.hpp"

#include <string_view>

namespace passplan::compiler {

ir::Graph lower(const ast::Program& program, std::string_view source_name, std::string_view source_text);

} // namespace passplan::compiler
