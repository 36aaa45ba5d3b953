#pragma once
// resolve: turns the parse tree into the checked ast::Program.
//
// It folds operator chains into binary nodes (juxtaposition becomes multiplication),
// resolves every name to a texture or a `let` binding in program order, and reports the
// semantic errors: unknown function, wrong argument count, undeclared name, use before
// `let`, a name defined twice, a swizzle that does not exist, output given twice, no
// output, and a tree deeper than max_nesting_depth. Errors throw InputError located in the
// source.

#include "grammar/ast.hpp"
#include "grammar/syntax.hpp"
#include "grammar/syntax_errors.hpp"

namespace passplan::grammar {

ast::Program resolve(const syntax::Program& tree, const SourceText& source);

} // namespace passplan::grammar
