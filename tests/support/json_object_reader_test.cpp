#include "support/json_object_reader.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace passplan {
namespace {

constexpr std::pair<int, std::string_view> sizes[] = {{1, "small"}, {2, "large"}};

// The first line of the diagnostic that `read` throws for `text`, or "" when none.
std::string error_of(const std::string& text, const std::function<void(const JsonObjectReader&)>& read,
                     const JsonWording& wording = {}) {
    try {
        JsonDocument document(text, "t.json");
        read(JsonObjectReader(document, wording, document.root(), "", "the thing", {"name", "count", "size", "ratio", "on"}));
    } catch (const InputError& error) {
        const std::string rendered = error.diagnostic().render();
        return rendered.substr(0, rendered.find('\n'));
    }
    return "";
}

void nothing(const JsonObjectReader&) {}

TEST(JsonObjectReader, AnUnknownFieldSuggestsTheClosestNameAndListsTheAccepted) {
    EXPECT_EQ(error_of(R"({"nmae": "x"})", nothing),
              "t.json:1:2: error: unknown field 'nmae' in the thing; did you mean 'name'? (accepted: name, count, size, "
              "ratio or on)");
    EXPECT_EQ(error_of(R"({"name": "x", "colour": 1})", nothing),
              "t.json:1:15: error: unknown field 'colour' in the thing (accepted: name, count, size, ratio or on)");
    EXPECT_EQ(unknown_field_message("sclae", "the rgb combiner", {"function", "arguments", "scale"}),
              "unknown field 'sclae' in the rgb combiner; did you mean 'scale'? (accepted: function, arguments or scale)");
}

TEST(JsonObjectReader, TypedFieldsTakeTheirFallbackWhenOmitted) {
    JsonDocument document(R"({"count": 3})", "t.json");
    const JsonObjectReader object(document, JsonWording{}, document.root(), "", "the thing", {"name", "count", "size", "ratio", "on"});
    EXPECT_EQ(object.string("name", "none"), "none");
    EXPECT_EQ(object.integer("count", 0, 0, 10), 3);
    EXPECT_EQ(object.number("ratio", 0.5, 0, 1), 0.5);
    EXPECT_TRUE(object.boolean("on", true));
    EXPECT_EQ(object.name("size", 2, JsonNames<int>(sizes), "size"), 2);
}

TEST(JsonObjectReader, ErrorsAreLocatedAtTheValue) {
    EXPECT_EQ(error_of(R"({"count": 11})", [](const auto& object) { object.integer("count", 0, 10); }),
              "t.json:1:11: error: 'count' must be between 0 and 10, not 11");
    EXPECT_EQ(error_of(R"({"count": 1.5})", [](const auto& object) { object.integer("count", 0, 10); }),
              "t.json:1:11: error: 'count' must be an integer, not a fractional number");
    EXPECT_EQ(error_of(R"({"on": "yes"})", [](const auto& object) { object.boolean("on"); }),
              "t.json:1:8: error: 'on' must be true or false, not a string");
    EXPECT_EQ(error_of(R"({})", [](const auto& object) { object.string("name"); }),
              "t.json:1:1: error: missing field 'name' in the thing");
    EXPECT_EQ(error_of(R"({"size": "huge"})", [](const auto& object) { object.name("size", JsonNames<int>(sizes), "size"); }),
              "t.json:1:10: error: unknown size 'huge'; expected small or large");
}

TEST(JsonObjectReader, TheWordingFollowsTheFileKind) {
    const JsonWording wording{true, true, true, "missing required field"};
    auto read_size = [](const auto& object) { object.name("size", JsonNames<int>(sizes), "size"); };
    EXPECT_EQ(error_of(R"({"size": "huge"})", read_size, wording),
              "t.json:1:10: error: /size: unknown size 'huge' (accepted: small or large)");
    EXPECT_EQ(error_of(R"({"size": 1})", read_size, wording), "t.json:1:10: error: /size: 'size' must be a string, not an integer");
    EXPECT_EQ(error_of(R"({})", [](const auto& object) { object.string("name"); }, wording),
              "t.json:1:1: error: missing required field 'name' in the thing");
}

} // namespace
} // namespace passplan
