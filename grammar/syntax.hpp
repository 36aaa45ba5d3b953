#pragma once
// The parse tree: what the Spirit X3 grammar (parser_def.hpp) produces, shaped exactly as
// the grammar is. Operator chains stay flat lists (`first` then `(operator, operand)`
// links), so parsing a long sum builds no deep recursion; resolve.cpp turns this tree into
// the checked ast::Program. Every node records its source span (set by the parser's
// on_success handler).

#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace passplan::grammar::syntax {

namespace x3 = boost::spirit::x3;

struct Span {
    std::size_t offset = 0;
    std::size_t length = 0;
};

struct Number : Span {
    std::string text; // digits as written, e.g. "0.5"
};

struct HexColor : Span {
    std::string digits; // the 6 or 8 hex digits after '#'
};

// A texture letter name (`T0`), a long name (`diffuse`), or the keyword `color`.
struct Identifier : Span {
    std::string text;
};

struct Call;
struct Negation;
struct Postfix;
struct Chain;

struct Operand
    : x3::variant<Number, HexColor, Identifier, x3::forward_ast<Call>, x3::forward_ast<Negation>,
                  x3::forward_ast<Postfix>, x3::forward_ast<Chain>> {
    using base_type::base_type;
    using base_type::operator=;
};

// `name(arguments)`; also `diffuse(B + C)`, which resolve.cpp reads as a product.
struct Call : Span {
    Identifier function;
    std::vector<Operand> arguments;
};

struct Negation : Span {
    char sign = '-';
    Operand operand;
};

struct Swizzle : Span {
    std::string letters; // after the '.'
};

// An operand followed by zero or more swizzles.
struct Postfix : Span {
    Operand operand;
    std::vector<Swizzle> swizzles;
};

// One `operator operand` step of a chain. `op` is '+', '-', '*', or ' ' for juxtaposition.
struct Link : Span {
    char op = ' ';
    Operand operand;
};

// A left-associative chain of one precedence level: first op operand op operand ...
struct Chain : Span {
    Operand first;
    std::vector<Link> rest;
};

struct TextureDeclaration : Span {
    std::string keyword; // "texture"
    std::vector<Identifier> names;
};

struct Let : Span {
    Identifier name;
    Operand value;
};

// `out = e;`, `out.rgb = e;` (target "out", "out.rgb") or a bare expression (target "").
struct Output : Span {
    std::string target;
    Operand value;
};

struct Statement : x3::variant<TextureDeclaration, Let, Output> {
    using base_type::base_type;
    using base_type::operator=;
};

struct Program {
    std::vector<Statement> statements;
};

} // namespace passplan::grammar::syntax
