#pragma once
// The Spirit X3 rule declarations of the grammar, as Spirit's own examples split them:
// declared here, defined in parser_def.hpp, instantiated once in parser.cpp. Other code
// calls parse_syntax (grammar/parse_syntax.hpp) and never includes Spirit.

#include "grammar/syntax.hpp"

#include <boost/spirit/home/x3.hpp>

#include <vector>

namespace passplan::grammar::parser {

namespace x3 = boost::spirit::x3;

// The whole program: statements up to the end of the input.
struct statement_list_class;
using statement_list_type = x3::rule<statement_list_class, std::vector<syntax::Statement>>;

// One precedence level each, loosest first.
struct expression_class;     // a + b, a - b
struct multiplicative_class; // a * b
struct juxtaposition_class;  // a b
struct unary_class;          // -a
struct postfix_class;        // a.rgb
struct primary_class;        // numbers, colours, calls, names, ( expression )
using expression_type = x3::rule<expression_class, syntax::Chain>;
using multiplicative_type = x3::rule<multiplicative_class, syntax::Chain>;
using juxtaposition_type = x3::rule<juxtaposition_class, syntax::Chain>;
using unary_type = x3::rule<unary_class, syntax::Operand>;
using postfix_type = x3::rule<postfix_class, syntax::Postfix>;
using primary_type = x3::rule<primary_class, syntax::Operand>;

} // namespace passplan::grammar::parser
