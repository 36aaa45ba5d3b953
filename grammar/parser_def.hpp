#pragma once
// The grammar of passplan programs in Spirit X3, one rule per precedence level, loosest
// first (docs/language.md has it in EBNF):
//
//   additive        a + b, a - b
//   multiplicative  a * b
//   juxtaposition   a b  (multiplication written as the book writes it: AB, 2A, A(B + C))
//   unary           -a
//   postfix         a.rgb
//   primary         number, #hex, call, name, color, ( expression )
//
// Every rule ID carries the error handler (expectation failures become located
// diagnostics) and the annotation handler (nodes learn their source span). Brackets, unary
// minus and call argument lists go through `nested[...]`, which counts how deep the parser is
// and stops at max_bracket_depth before the stack can run out.
//
// Include this only from parser.cpp: it is the one translation unit that compiles Spirit.

#include "grammar/limits.hpp"
#include "grammar/parse_syntax.hpp"
#include "grammar/parser.hpp"
#include "grammar/syntax_adapted.hpp"
#include "grammar/syntax_errors.hpp"

#include <boost/spirit/home/x3.hpp>

#include <string>
#include <type_traits>

namespace passplan::grammar::parser {

namespace x3 = boost::spirit::x3;
namespace ascii = boost::spirit::x3::ascii;

// ---- Context: the source text and the nesting counter ride along with the parse. ----

struct source_tag;
struct nesting_tag;

struct NestingState {
    int depth = 0;
};

// Thrown by nested[...] past the limit; parse_syntax turns it into a diagnostic.
struct NestingTooDeep {
    const char* where;
};

// ---- Handlers shared by every rule ID. ----

struct rule_handlers {
    // An expectation point (`a > b`) failed: report it in the user's terms and stop.
    template <typename Iterator, typename Exception, typename Context>
    x3::error_handler_result on_error(Iterator& first, Iterator const&, Exception const& failure,
                                      Context const& context) {
        const SourceText& source = x3::get<source_tag>(context);
        throw_expectation_error(source, std::size_t(first - source.text.begin()),
                                std::size_t(failure.where() - source.text.begin()),
                                failure.which());
    }

    // A rule matched: record where, for nodes that have a span.
    template <typename Iterator, typename Attribute, typename Context>
    void on_success(Iterator const& first, Iterator const& last, Attribute& node,
                    Context const& context) {
        if constexpr (std::is_base_of_v<syntax::Span, Attribute>) {
            const SourceText& source = x3::get<source_tag>(context);
            node.offset = std::size_t(first - source.text.begin());
            node.length = std::size_t(last - first);
        }
    }
};

// ---- nested[p]: parses p one level deeper, refusing to go past max_bracket_depth. ----
// It stands right after the token that opens a level ('(' or '-'), so the diagnostic can
// point at that token: the byte just before where nested[p] starts.

template <typename Subject>
struct nested_directive : x3::unary_parser<Subject, nested_directive<Subject>> {
    using base_type = x3::unary_parser<Subject, nested_directive<Subject>>;
    static bool const is_pass_through_unary = true;

    constexpr nested_directive(Subject const& subject) : base_type(subject) {}

    template <typename Iterator, typename Context, typename RContext, typename Attribute>
    bool parse(Iterator& first, Iterator const& last, Context const& context, RContext& rcontext,
               Attribute& attribute) const {
        NestingState& nesting = x3::get<nesting_tag>(context);
        if (nesting.depth >= max_bracket_depth) throw NestingTooDeep{first - 1};
        struct Level {
            int& depth;
            explicit Level(int& d) : depth(d) { ++depth; }
            ~Level() { --depth; }
        } level(nesting.depth);
        return this->subject.parse(first, last, context, rcontext, attribute);
    }
};

struct nested_gen {
    template <typename Subject>
    constexpr nested_directive<typename x3::extension::as_parser<Subject>::value_type>
    operator[](Subject const& subject) const {
        return {x3::as_parser(subject)};
    }
};
constexpr nested_gen nested{};

} // namespace passplan::grammar::parser

// An expectation failure on nested[p] names p, as if nested[] were not there.
template <typename Subject>
struct boost::spirit::x3::get_info<passplan::grammar::parser::nested_directive<Subject>> {
    using result_type = std::string;
    std::string
    operator()(passplan::grammar::parser::nested_directive<Subject> const& parser) const {
        return what(parser.subject);
    }
};

namespace passplan::grammar::parser {

// ---- Operator tables. ----

struct additive_operators : x3::symbols<char> {
    additive_operators() { add("+", '+')("-", '-'); }
} const additive_operator;

struct multiplicative_operators : x3::symbols<char> {
    multiplicative_operators() { add("*", '*'); }
} const multiplicative_operator;

// ---- Semantic actions for leaf nodes. ----
// A rule whose definition has an action gets no attribute in on_success, so these leaves
// take their text and their span from the x3::raw range they matched.

template <typename Context, typename Node>
void set_span(Context const& context, Node& node) {
    const SourceText& source = x3::get<source_tag>(context);
    auto const& matched = x3::_attr(context);
    node.offset = std::size_t(matched.begin() - source.text.begin());
    node.length = std::size_t(matched.end() - matched.begin());
}

constexpr auto set_text = [](auto& context) {
    auto const& range = x3::_attr(context);
    x3::_val(context).text.assign(range.begin(), range.end());
    set_span(context, x3::_val(context));
};
constexpr auto set_hex_digits = [](auto& context) {
    auto const& range = x3::_attr(context);
    x3::_val(context).digits.assign(range.begin() + 1, range.end()); // after the '#'
    set_span(context, x3::_val(context));
};
constexpr auto set_letters = [](auto& context) {
    auto const& range = x3::_attr(context);
    x3::_val(context).letters.assign(range.begin() + 1, range.end()); // after the '.'
    set_span(context, x3::_val(context));
};

// ---- Rule IDs and rules. The string is the rule's name in expectation failures. ----

#define PASSPLAN_RULE(name, attribute, what)                                                       \
    struct name##_class : rule_handlers {};                                                        \
    x3::rule<name##_class, attribute> const name = what;
// The rules parser.hpp declares.
#define PASSPLAN_DECLARED_RULE(name, what)                                                         \
    struct name##_class : rule_handlers {};                                                        \
    name##_type const name = what;

PASSPLAN_DECLARED_RULE(statement_list, "statement")
PASSPLAN_RULE(statement, syntax::Statement, "statement")
PASSPLAN_RULE(end_of_program, x3::unused_type, "statement")
PASSPLAN_RULE(texture_declaration, syntax::TextureDeclaration, "texture declaration")
PASSPLAN_RULE(let_statement, syntax::Let, "let")
PASSPLAN_RULE(output_statement, syntax::Output, "output")
PASSPLAN_RULE(bare_statement, syntax::Output, "expression")
PASSPLAN_RULE(statement_end, x3::unused_type, "';'")
PASSPLAN_RULE(bare_statement_end, x3::unused_type, "';' or end")
PASSPLAN_RULE(equals, x3::unused_type, "'='")
PASSPLAN_RULE(declared_name, syntax::Identifier, "name")
PASSPLAN_RULE(declared_names, std::vector<syntax::Identifier>, "name")
PASSPLAN_RULE(output_target, std::string, "out")

PASSPLAN_DECLARED_RULE(expression, "operand")
PASSPLAN_RULE(additive_link, syntax::Link, "operand")
PASSPLAN_DECLARED_RULE(multiplicative, "operand")
PASSPLAN_RULE(multiplicative_link, syntax::Link, "operand")
PASSPLAN_DECLARED_RULE(juxtaposition, "operand")
PASSPLAN_RULE(juxtaposed_link, syntax::Link, "operand")
PASSPLAN_DECLARED_RULE(unary, "operand")
PASSPLAN_RULE(negation, syntax::Negation, "operand")
PASSPLAN_RULE(negated_operand, syntax::Operand, "operand")
PASSPLAN_DECLARED_RULE(postfix, "operand")
PASSPLAN_RULE(swizzle, syntax::Swizzle, "swizzle")
PASSPLAN_DECLARED_RULE(primary, "operand")
PASSPLAN_RULE(parenthesized, syntax::Operand, "operand")
PASSPLAN_RULE(nested_expression, syntax::Operand, "operand")
PASSPLAN_RULE(closing_parenthesis, x3::unused_type, "')'")
PASSPLAN_RULE(call, syntax::Call, "call")
PASSPLAN_RULE(argument_list, std::vector<syntax::Operand>, "arguments")
// No handlers: its failures belong to argument_list, which starts at the '('.
struct arguments_class {};
x3::rule<arguments_class, std::vector<syntax::Operand>> const arguments = "arguments";
PASSPLAN_RULE(argument, syntax::Operand, "operand")
PASSPLAN_RULE(closing_argument_list, x3::unused_type, "',' or ')'")
PASSPLAN_RULE(name, syntax::Identifier, "name")
PASSPLAN_RULE(function_name, syntax::Identifier, "function")
PASSPLAN_RULE(number, syntax::Number, "number")
PASSPLAN_RULE(hex_color, syntax::HexColor, "colour")
PASSPLAN_RULE(hex_digits, x3::unused_type, "hex digits")

#undef PASSPLAN_RULE
#undef PASSPLAN_DECLARED_RULE

// ---- Words. Keywords are whole words; single capitals with digits are texture names. ----

auto const word_end = !(ascii::alnum | '_');
auto const keyword = x3::lexeme[(x3::lit("let") | "texture" | "out" | "color") >> word_end];
auto const texture_letters = x3::lexeme[ascii::upper >> *ascii::digit];
auto const long_word = x3::lexeme[(ascii::lower | '_') >> *(ascii::alnum | '_')];
auto const keyword_let = x3::lexeme[x3::lit("let") >> word_end];
auto const keyword_texture = x3::lexeme[x3::lit("texture") >> word_end];

// ---- Statements. ----

auto const statement_list_def = *statement > end_of_program;
auto const end_of_program_def = x3::eoi;
auto const statement_def = texture_declaration | let_statement | output_statement | bare_statement;
auto const texture_declaration_def = x3::raw[keyword_texture] > declared_names > statement_end;
auto const declared_names_def = declared_name % ',';
auto const let_statement_def = keyword_let > declared_name > equals > expression > statement_end;
auto const output_statement_def = output_target > equals > expression > statement_end;
auto const output_target_def =
    x3::raw[x3::lexeme[x3::lit("out") >> word_end >> -('.' >> *(ascii::alnum | '_'))]];
auto const bare_statement_def = x3::attr(std::string()) >> expression > bare_statement_end;
auto const statement_end_def = x3::lit(';');
auto const bare_statement_end_def = x3::lit(';') | x3::eoi;
auto const equals_def = x3::lit('=');
auto const declared_name_def = x3::raw[!keyword >> long_word][set_text];

// ---- Expressions, loosest first. ----

auto const expression_def = multiplicative >> *additive_link;
auto const additive_link_def = additive_operator > multiplicative;
auto const multiplicative_def = juxtaposition >> *multiplicative_link;
auto const multiplicative_link_def = multiplicative_operator > juxtaposition;
// Only the first factor may carry a unary minus: `A -B` is a subtraction, not A·(−B).
auto const juxtaposition_def = unary >> *juxtaposed_link;
auto const juxtaposed_link_def = x3::attr(' ') >> postfix;
auto const unary_def = negation | postfix;
auto const negation_def = x3::char_('-') > nested[negated_operand];
auto const negated_operand_def = unary;
auto const postfix_def = primary >> *swizzle;
auto const swizzle_def = x3::raw[x3::lexeme['.' >> +ascii::alpha]][set_letters];
auto const primary_def = number | hex_color | call | name | parenthesized;
auto const parenthesized_def = '(' > nested[nested_expression] > closing_parenthesis;
auto const nested_expression_def = expression;
auto const closing_parenthesis_def = x3::lit(')');
auto const call_def = function_name >> argument_list;
auto const function_name_def = x3::raw[!keyword >> long_word][set_text];
auto const argument_list_def = '(' >> nested[arguments];
auto const arguments_def = -(argument % ',') > closing_argument_list;
auto const argument_def = expression;
auto const closing_argument_list_def = x3::lit(')');
auto const name_def = x3::raw[texture_letters | (!keyword >> long_word) |
                              x3::lexeme[x3::lit("color") >> word_end]][set_text];
auto const number_def =
    x3::raw[x3::lexeme[+ascii::digit >> -('.' >> +ascii::digit) | '.' >> +ascii::digit]][set_text];
auto const hex_color_def = x3::raw[x3::lexeme['#' > hex_digits]][set_hex_digits];
auto const hex_digits_def = x3::lexeme[(x3::repeat(8)[ascii::xdigit] >> word_end) |
                                       (x3::repeat(6)[ascii::xdigit] >> word_end)];

BOOST_SPIRIT_DEFINE(statement_list, statement, end_of_program, texture_declaration, let_statement,
                    output_statement, output_target, bare_statement, statement_end,
                    bare_statement_end, equals, declared_name, declared_names)
BOOST_SPIRIT_DEFINE(expression, additive_link, multiplicative, multiplicative_link, juxtaposition,
                    juxtaposed_link, unary, negation, negated_operand, postfix, swizzle, primary,
                    parenthesized, nested_expression, closing_parenthesis, call, function_name,
                    argument_list, arguments, argument, closing_argument_list, name, number,
                    hex_color, hex_digits)

// White space and `//` comments separate tokens.
auto const skipper = ascii::space | (x3::lit("//") >> *(x3::standard::char_ - x3::eol));

} // namespace passplan::grammar::parser
