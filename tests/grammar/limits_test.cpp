// The limits of grammar/limits.hpp: hostile input gets a clear diagnostic, never a stack
// overflow, and everything up to the limit is accepted.

#include "grammar/limits.hpp"
#include "grammar/parse.hpp"
#include "grammar/printer.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

namespace passplan::grammar {
namespace {

std::string diagnostic_of(std::string_view source) {
    try {
        parse_program(source);
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "accepted";
}

std::string repeat(std::string_view text, int count) {
    std::string result;
    for (int i = 0; i < count; ++i) result += text;
    return result;
}

// The caret line for a 1-based column on a line without tabs.
std::string caret_at(int column) { return std::string(std::size_t(column - 1), ' ') + "^\n"; }

// An ASCII line and its caret as a diagnostic shows them: a line past 160 bytes is cut to
// the 160 from 80 before the caret, with "…" where it was cut.
std::string excerpt(const std::string& line, int column) {
    const std::size_t caret = std::size_t(column - 1);
    if (line.size() <= 160) return line + "\n" + caret_at(column);
    const std::size_t begin = caret > 80 ? caret - 80 : 0, end = std::min(line.size(), begin + 160);
    return (begin > 0 ? "…" : "") + line.substr(begin, end - begin) + (end < line.size() ? "…" : "") + "\n" +
           std::string((begin > 0 ? 1 : 0) + caret - begin, ' ') + "^\n";
}

const std::string too_many_brackets =
    "expression nests more than 512 brackets deep (counting unary minuses and calls)";
const std::string too_deep = "expression nests more than 256 levels deep";

TEST(Limits, AreTheDocumentedValues) {
    EXPECT_EQ(max_source_bytes, 1048576u);
    EXPECT_EQ(max_nesting_depth, 256);
    EXPECT_EQ(max_bracket_depth, 512);
}

TEST(Limits, HundredThousandNestedParenthesesStopAtTheFirstBracketTooMany) {
    std::string source = repeat("(", 100000) + "A" + repeat(")", 100000);
    EXPECT_EQ(diagnostic_of(source),
              "<expr>:1:513: error: " + too_many_brackets + "\n" + excerpt(source, 513));
}

TEST(Limits, HundredThousandUnaryMinusesStopAtTheFirstMinusTooMany) {
    std::string source = repeat("-", 100000) + "A";
    EXPECT_EQ(diagnostic_of(source),
              "<expr>:1:513: error: " + too_many_brackets + "\n" + excerpt(source, 513));
}

TEST(Limits, HundredThousandNestedCallsStop) {
    std::string source = repeat("min(A, ", 100000) + "A" + repeat(")", 100000);
    // The 513th "min(" starts at column 7 * 512 + 1; its '(' is 3 bytes later.
    EXPECT_EQ(diagnostic_of(source),
              "<expr>:1:3588: error: " + too_many_brackets + "\n" + excerpt(source, 3588));
}

TEST(Limits, BracketsUpToTheLimitAreAccepted) {
    EXPECT_EQ(print_program(parse_program(repeat("(", 512) + "A" + repeat(")", 512))), "A\n");
    EXPECT_EQ(diagnostic_of(repeat("(", 513) + "A" + repeat(")", 513)).substr(0, 28),
              "<expr>:1:513: error: express");
}

TEST(Limits, TreeDepthOfNegations) {
    // A name is level 1, each negation one more: 255 minuses make 256 levels.
    EXPECT_EQ(diagnostic_of(repeat("-", 255) + "A"), "accepted");
    std::string source = repeat("-", 256) + "A";
    EXPECT_EQ(diagnostic_of(source),
              "<expr>:1:1: error: " + too_deep + "\n" + excerpt(source, 1));
}

TEST(Limits, LongSumsAndProductsCountAsDepth) {
    // A left-nested chain of 256 terms is 256 levels; the 257th term is one too many.
    EXPECT_EQ(diagnostic_of(repeat("A+", 255) + "A"), "accepted");
    std::string sum = repeat("A+", 256) + "A";
    EXPECT_EQ(diagnostic_of(sum),
              "<expr>:1:512: error: " + too_deep + "\n" + excerpt(sum, 512));

    std::string product = repeat("A", 257);
    EXPECT_EQ(diagnostic_of(product),
              "<expr>:1:257: error: " + too_deep + "\n" + excerpt(product, 257));
}

TEST(Limits, AHugeFlatChainIsRejectedWithoutDeepRecursion) {
    // The parse tree keeps the chain flat; the 256th '+' (column 4 * 255 + 3) is too deep.
    std::string sum = repeat("A + ", 100000) + "A";
    std::string header = "<expr>:1:1023: error: " + too_deep + "\n";
    EXPECT_EQ(diagnostic_of(sum).substr(0, header.size()), header);
}

TEST(Limits, InputSize) {
    std::string largest = std::string(max_source_bytes - 1, ' ') + "A";
    EXPECT_EQ(diagnostic_of(largest), "accepted");
    std::string too_large = std::string(max_source_bytes, ' ') + "A";
    EXPECT_EQ(
        diagnostic_of(too_large),
        "<expr>: error: input is 1048577 bytes, more than the limit of 1048576 bytes (1 MiB)\n");
}

TEST(Limits, ManyStatementsWithinTheSizeLimitParse) {
    std::string program;
    int count = 0;
    while (program.size() < max_source_bytes - 64) {
        program += "let v" + std::to_string(count) + " = A.a;\n";
        ++count;
    }
    program += "v0 + v" + std::to_string(count - 1);
    ast::Program parsed = parse_program(program);
    EXPECT_EQ(parsed.statements.size(), std::size_t(count) + 1);
}

} // namespace
} // namespace passplan::grammar
