#pragma once
// The AST as JSON, for `passplan parse --format json` and for tools that read programs.
// The fields are documented in docs/language.md ("JSON format"); every node has "kind",
// "offset" and "length" (bytes into the source).

#include "grammar/ast.hpp"

#include <string>

namespace passplan::grammar {

// {"format": "passplan-ast", "version": 1, "statements": [...]}, indented by two spaces.
std::string program_to_json(const ast::Program& program);

} // namespace passplan::grammar
