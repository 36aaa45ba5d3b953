#pragma once
// parse_syntax: runs the Spirit X3 grammar (compiled in parser.cpp only) over a text.

#include "grammar/syntax.hpp"

#include <string_view>

namespace passplan::grammar {

// Parses `source` into its parse tree. Throws InputError, located in `where` (a file name or
// "<expr>"), on any syntax error, when the source exceeds max_source_bytes, or when it
// nests deeper than max_bracket_depth (grammar/limits.hpp).
syntax::Program parse_syntax(std::string_view source, std::string_view where);

} // namespace passplan::grammar
