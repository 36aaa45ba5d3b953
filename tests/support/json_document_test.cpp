#include "support/json_document.hpp"

#include <gtest/gtest.h>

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

TEST(JsonDocument, DeepNestingIsAnErrorNotACrash) {
    std::string deep(100000, '[');
    EXPECT_NE(error_text(deep).find("error: JSON nested deeper than 256 levels"), std::string::npos);
}

} // namespace
} // namespace passplan
