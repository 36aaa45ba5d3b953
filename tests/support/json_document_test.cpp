#include "support/json_document.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace passplan {
namespace {

std::string error_text(const std::string& text) {
    try {
        JsonDocument document(text, "t.json");
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

TEST(JsonDocument, BuildsTheSameValueAsNlohmann) {
    std::string text = R"({"a": [1, 2.5, -3e2, true, false, null], "b": {"c": "x\u00e9\n"}, "d": []})";
    JsonDocument document(text, "t.json");
    EXPECT_EQ(document.root(), nlohmann::json::parse(text));
}

TEST(JsonDocument, LocatesValuesByPointer) {
    std::string text = "{\n  \"blend\": {\n    \"factors\": [\"ONE\", \"BAD\"]\n  }\n}\n";
    JsonDocument document(text, "t.json");
    SourceLocation location = document.location_of("/blend/factors/1");
    EXPECT_EQ(location.line, 3);
    EXPECT_EQ(location.column, 24);
    try {
        document.fail("/blend/factors/1", "unknown blend factor 'BAD'");
        FAIL();
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(), "t.json:3:24: error: unknown blend factor 'BAD'\n"
                                               "    \"factors\": [\"ONE\", \"BAD\"]\n"
                                               "                       ^\n");
    }
}

TEST(JsonDocument, MissingMemberPointsAtItsParent) {
    JsonDocument document("{\"a\": {\"b\": 1}}", "t.json");
    EXPECT_EQ(document.location_of("/a/missing").column, 7);
}

TEST(JsonDocument, SyntaxErrorsAreLocated) {
    EXPECT_EQ(error_text("{\"a\": 1,}"), "t.json:1:9: error: expected a member name in double quotes\n{\"a\": 1,}\n        ^\n");
    EXPECT_EQ(error_text("[1 2]"), "t.json:1:4: error: expected ',' or ']'\n[1 2]\n   ^\n");
    EXPECT_EQ(error_text("{\"a\": 1, \"a\": 2}"), "t.json:1:10: error: duplicate member 'a'\n{\"a\": 1, \"a\": 2}\n         ^\n");
    EXPECT_EQ(error_text("\"abc"), "t.json:1:5: error: unterminated string\n\"abc\n    ^\n");
    EXPECT_EQ(error_text(""), "t.json:1:1: error: unexpected end of file, expected a value\n\n^\n");
    EXPECT_EQ(error_text("1 2"), "t.json:1:3: error: unexpected text after the JSON value\n1 2\n  ^\n");
}

// Strings are UTF-8 as RFC 8259 requires: every malformed sequence is refused where it
// starts, and the line is shown with '?' for its bytes.
TEST(JsonDocument, StringsMustBeValidUtf8) {
    EXPECT_EQ(error_text("[\"a\xff\"]"), "t.json:1:4: error: invalid UTF-8 in a string (byte 0xff)\n[\"a?\"]\n   ^\n");
    const char* invalid[] = {
        "\x80",             // a continuation byte alone
        "\xc0\xaf",         // an overlong '/'
        "\xc1\xbf",         // overlong
        "\xe0\x80\xaf",     // overlong, three bytes
        "\xed\xa0\x80",     // the surrogate U+D800 encoded
        "\xf0\x82\x82\xac", // overlong, four bytes
        "\xf4\x90\x80\x80", // past U+10FFFF
        "\xf5\x80\x80\x80", // no such lead byte
        "\xc3",             // cut short by the closing quote
        "\xe2\x82",         // cut short
        "\xe2\x28\xa1",     // a missing continuation byte
    };
    for (const char* bytes : invalid) {
        std::string text = std::string("{\"k\": \"x") + bytes + "\"}";
        EXPECT_NE(error_text(text).find("t.json:1:9: error: invalid UTF-8 in a string (byte 0x"), std::string::npos)
            << error_text(text);
    }
    // Names are strings too.
    EXPECT_NE(error_text("{\"\xfe\": 1}").find("t.json:1:3: error: invalid UTF-8"), std::string::npos);
    // The valid extremes of each length are kept byte for byte.
    const std::string valid = "\x7f\xc2\x80\xdf\xbf\xe0\xa0\x80\xed\x9f\xbf\xee\x80\x80\xf0\x90\x80\x80\xf4\x8f\xbf\xbf";
    JsonDocument document("[\"" + valid + "\"]", "t.json");
    EXPECT_EQ(document.root()[0].get<std::string>(), valid);
}

TEST(JsonDocument, EscapesMustBeWholeCharacters) {
    EXPECT_EQ(error_text(R"(["\ud800"])"),
              "t.json:1:3: error: a UTF-16 high surrogate (\\ud800) not followed by a low one in a string\n"
              "[\"\\ud800\"]\n  ^\n");
    EXPECT_NE(error_text(R"(["\ud800\u0041"])").find("1:3: error: a UTF-16 high surrogate"), std::string::npos);
    EXPECT_NE(error_text(R"(["x\udc00"])").find("1:4: error: a lone UTF-16 low surrogate (\\udc00)"), std::string::npos);
    EXPECT_NE(error_text(R"(["\u0000"])").find("1:3: error: a NUL character (\\u0000) in a string"), std::string::npos);
    JsonDocument pair(R"(["\ud83d\ude00\u00e9"])", "t.json");
    EXPECT_EQ(pair.root()[0].get<std::string>(), "\xf0\x9f\x98\x80\xc3\xa9");
}

// Integers keep 64 bits, signed or unsigned; beyond, they are out of range, not fractions.
TEST(JsonDocument, IntegersKeepSixtyFourBits) {
    JsonDocument document("[9223372036854775807, -9223372036854775808, 18446744073709551615, 1e3]", "t.json");
    EXPECT_EQ(document.root()[0].get<std::int64_t>(), INT64_MAX);
    EXPECT_EQ(document.root()[1].get<std::int64_t>(), INT64_MIN);
    EXPECT_TRUE(document.root()[2].is_number_unsigned());
    EXPECT_EQ(document.root()[2].get<std::uint64_t>(), UINT64_MAX);
    EXPECT_TRUE(document.root()[3].is_number_float());
    EXPECT_EQ(error_text("[18446744073709551616]"),
              "t.json:1:2: error: integer 18446744073709551616 out of range (integers have at most 64 bits)\n"
              "[18446744073709551616]\n ^\n");
    EXPECT_NE(error_text("[-9223372036854775809]").find("1:2: error: integer -9223372036854775809 out of range"),
              std::string::npos);
}

TEST(JsonDocument, DeepNestingIsAnErrorNotACrash) {
    std::string deep(100000, '[');
    EXPECT_NE(error_text(deep).find("error: JSON nested deeper than 256 levels"), std::string::npos);
}

} // namespace
} // namespace passplan
