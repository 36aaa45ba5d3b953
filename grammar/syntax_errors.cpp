#include "grammar/syntax_errors.hpp"

#include "grammar/limits.hpp"
#include "support/diagnostic.hpp"
#include "support/identifier.hpp"

#include <cstdio>
#include <string>

namespace passplan::grammar {

namespace {

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Whether a token (or white space, or a comment) can begin at `offset`.
bool can_start_token(std::string_view text, std::size_t offset) {
    char c = text[offset];
    if (is_identifier_character(c) || is_space(c)) return true;
    if (c == '/') return offset + 1 < text.size() && text[offset + 1] == '/';
    return std::string_view(".#(),;+-*=").find(c) != std::string_view::npos;
}

// The token at `offset` as the user would name it: a word or number, else one character.
std::string token_at(std::string_view text, std::size_t offset) {
    if (offset >= text.size()) return "";
    std::size_t end = offset;
    if (is_identifier_character(text[offset]) ||
        (text[offset] == '.' && offset + 1 < text.size() && is_digit(text[offset + 1]))) {
        bool number = is_digit(text[offset]) || text[offset] == '.';
        while (end < text.size() &&
               (is_identifier_character(text[end]) || (number && text[end] == '.'))) {
            ++end;
        }
    } else {
        end = offset + 1;
    }
    return std::string(text.substr(offset, end - offset));
}

// The token that ends just before `offset` (white space between is skipped).
std::string token_before(std::string_view text, std::size_t offset) {
    std::size_t end = std::min(offset, text.size());
    while (end > 0 && is_space(text[end - 1])) --end;
    if (end == 0) return "";
    std::size_t begin = end - 1;
    if (is_identifier_character(text[begin])) {
        while (begin > 0 && is_identifier_character(text[begin - 1])) --begin;
    }
    return std::string(text.substr(begin, end - begin));
}

// How a character that is not part of the language is shown: itself when printable
// (a whole UTF-8 sequence for non-ASCII), else its byte value.
std::string describe_character(std::string_view text, std::size_t offset, std::size_t* length) {
    auto byte = static_cast<unsigned char>(text[offset]);
    std::size_t size = byte >= 0xF0 ? 4 : byte >= 0xE0 ? 3 : byte >= 0xC0 ? 2 : 1;
    bool valid = byte >= 0x80 ? byte >= 0xC0 && byte < 0xF8 && offset + size <= text.size()
                              : byte > 0x20 && byte < 0x7F;
    for (std::size_t i = 1; valid && i < size; ++i) {
        valid = (static_cast<unsigned char>(text[offset + i]) & 0xC0) == 0x80;
    }
    if (valid) {
        *length = size;
        return "unexpected character '" + std::string(text.substr(offset, size)) + "'";
    }
    *length = 1;
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", unsigned(byte));
    return std::string("unexpected byte ") + hex;
}

[[noreturn]] void fail_at(const SourceText& source, std::size_t offset, std::string message,
                          std::size_t length = 1) {
    throw InputError(make_diagnostic(std::string(source.where), source.text,
                                     locate(source.text, offset, length), std::move(message)));
}

[[noreturn]] void fail_unexpected_character(const SourceText& source, std::size_t offset) {
    std::size_t length = 1;
    std::string message = describe_character(source.text, offset, &length);
    fail_at(source, offset, std::move(message), length);
}

bool is_keyword(std::string_view word) {
    return word == "let" || word == "texture" || word == "out" || word == "color";
}

} // namespace

std::size_t end_of_last_token(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    while (offset > 0 && is_space(text[offset - 1])) --offset;
    return offset;
}

std::size_t next_token(std::string_view text, std::size_t offset) {
    while (offset < text.size()) {
        if (is_space(text[offset])) {
            ++offset;
        } else if (text.substr(offset, 2) == "//") {
            while (offset < text.size() && text[offset] != '\n') ++offset;
        } else {
            break;
        }
    }
    return offset;
}

void throw_expectation_error(const SourceText& source, std::size_t rule_start, std::size_t failure,
                             std::string_view expected) {
    std::string_view text = source.text;
    std::size_t here = next_token(text, failure);
    bool at_end = here >= text.size();
    // At the end of the input, point just after the last token, not at trailing lines.
    if (at_end) here = end_of_last_token(text, failure);
    if (!at_end && !can_start_token(text, here)) fail_unexpected_character(source, here);
    std::string found = token_at(text, here);
    std::string before = token_before(text, failure);

    if (expected == "operand") {
        if (before == "=") fail_at(source, here, "expected an expression after '='");
        fail_at(source, here, "expected an operand after '" + before + "'");
    }
    if (expected == "',' or ')'" && found == ",") {
        // A list stops before a ',' that no argument follows.
        fail_at(source, next_token(text, here + 1), "expected an operand after ','");
    }
    if (expected == "')'" || expected == "',' or ')'") {
        if (at_end || found == ";") {
            fail_at(source, next_token(text, rule_start),
                    "unbalanced parenthesis: this '(' is never closed");
        }
        fail_at(source, here, "expected " + std::string(expected) + " before '" + found + "'");
    }
    if (found == ")") {
        fail_at(source, here, "unbalanced parenthesis: this ')' has no matching '('");
    }
    if (found == ".") {
        fail_at(source, here, "expected swizzle letters after '.', as in '.rgb' or '.a'");
    }
    if (expected == "';'" && found == "," &&
        token_at(text, next_token(text, rule_start)) == "texture") {
        // The name list stops before a ',' that no name follows.
        fail_at(source, next_token(text, here + 1), "expected a name after ','");
    }
    if (expected == "';'" || expected == "';' or end") {
        if (at_end) fail_at(source, here, "expected ';' at the end of the statement");
        fail_at(source, here, "expected ';' before '" + found + "'");
    }
    if (expected == "statement") {
        if (found == "+" || found == "-" || found == "*" || found == "=" || found == ",") {
            fail_at(source, here, "expected an operand before '" + found + "'");
        }
        fail_at(source, here, "unexpected '" + found + "'");
    }
    if (expected == "name") {
        std::string message = "expected a name after '" + before + "'";
        if (is_keyword(found)) {
            message += ": '" + found + "' is a reserved word";
        } else if (!found.empty() && found[0] >= 'A' && found[0] <= 'Z') {
            message += ": a capital letter with digits ('" + found +
                       "') is already a texture; declared names start with a lower-case letter";
        }
        fail_at(source, here, message);
    }
    if (expected == "'='") fail_at(source, here, "expected '=' after '" + before + "'");
    if (expected == "hex digits") {
        fail_at(source, failure - 1, "a colour constant has 6 or 8 hexadecimal digits after '#'");
    }
    fail_at(source, here,
            "expected " + std::string(expected) +
                (at_end ? " at the end" : " before '" + found + "'"));
}

void throw_nesting_error(const SourceText& source, std::size_t offset) {
    fail_at(source, next_token(source.text, offset),
            "expression nests more than " + std::to_string(max_nesting_depth) + " levels deep");
}

void throw_bracket_error(const SourceText& source, std::size_t offset) {
    fail_at(source, next_token(source.text, offset),
            "expression nests more than " + std::to_string(max_bracket_depth) +
                " brackets deep (counting unary minuses and calls)");
}

void throw_size_error(const SourceText& source) {
    throw InputError(Diagnostic{std::string(source.where), std::nullopt,
                                "input is " + std::to_string(source.text.size()) +
                                    " bytes, more than the limit of " +
                                    std::to_string(max_source_bytes) + " bytes (1 MiB)",
                                ""});
}

void check_characters(const SourceText& source) {
    std::string_view text = source.text;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text.substr(i, 2) == "//") {
            while (i < text.size() && text[i] != '\n') ++i;
        } else if (static_cast<unsigned char>(text[i]) >= 0x80) {
            fail_unexpected_character(source, i);
        }
    }
}

} // namespace passplan::grammar
