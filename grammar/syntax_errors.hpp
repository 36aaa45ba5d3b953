#pragma once
// The messages of syntax errors. The grammar only knows which rule failed and where; these
// functions look at the text around that place to say what is wrong in the user's terms
// ("expected an operand after '+'", "unbalanced parenthesis: ...") and throw InputError.

#include <cstddef>
#include <string_view>

namespace passplan::grammar {

// The source being parsed and the name diagnostics give it.
struct SourceText {
    std::string_view text;
    std::string_view where;
};

// Throws for an expectation that failed: the grammar expected `expected` (the name of a
// rule, e.g. "operand", "')'", "';'") at `failure`, inside a rule that began at `rule_start`.
[[noreturn]] void throw_expectation_error(const SourceText& source, std::size_t rule_start,
                                          std::size_t failure, std::string_view expected);

// Throws for an expression tree deeper than max_nesting_depth at `offset`.
[[noreturn]] void throw_nesting_error(const SourceText& source, std::size_t offset);

// Throws for more than max_bracket_depth brackets, minuses and calls open at `offset`.
[[noreturn]] void throw_bracket_error(const SourceText& source, std::size_t offset);

// Throws for a program longer than max_source_bytes.
[[noreturn]] void throw_size_error(const SourceText& source);

// Throws if `source` holds a byte outside ASCII other than in a comment: the grammar reads
// ASCII only (names, numbers, operators), so such a byte is an unexpected character.
void check_characters(const SourceText& source);

// The offset of the next token at or after `offset`, skipping white space and comments.
std::size_t next_token(std::string_view text, std::size_t offset);

// The offset just after the last non-space character before `offset`: where a caret goes
// for "the input ended here".
std::size_t end_of_last_token(std::string_view text, std::size_t offset);

} // namespace passplan::grammar
