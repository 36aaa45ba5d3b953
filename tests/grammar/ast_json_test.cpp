#include "grammar/ast_json.hpp"

#include "grammar/parse.hpp"

#include <gtest/gtest.h>

namespace passplan::grammar {
namespace {

TEST(AstJson, EveryFieldOfASmallProgram) {
    std::string json =
        program_to_json(parse_program("let x = -A.a;\nout = lerp(x, #ff0000, 0.5) color;"));
    EXPECT_EQ(json, R"({
  "format": "passplan-ast",
  "statements": [
    {
      "kind": "let",
      "length": 13,
      "name": "x",
      "offset": 0,
      "value": {
        "kind": "negate",
        "length": 4,
        "offset": 8,
        "operand": {
          "channels": [
            "a",
            "a",
            "a",
            "a"
          ],
          "kind": "swizzle",
          "length": 3,
          "offset": 9,
          "operand": {
            "kind": "name",
            "length": 1,
            "name": "A",
            "offset": 9,
            "refers_to": "texture"
          },
          "pattern": "a"
        }
      }
    },
    {
      "bare": false,
      "channels": "rgba",
      "kind": "output",
      "length": 34,
      "offset": 14,
      "value": {
        "kind": "binary",
        "left": {
          "arguments": [
            {
              "kind": "name",
              "length": 1,
              "name": "x",
              "offset": 25,
              "refers_to": "let"
            },
            {
              "kind": "color",
              "length": 7,
              "notation": "hex6",
              "offset": 28,
              "rgba": [
                1.0,
                0.0,
                0.0,
                1.0
              ]
            },
            {
              "kind": "number",
              "length": 3,
              "offset": 37,
              "value": 0.5
            }
          ],
          "function": "lerp",
          "kind": "call",
          "length": 21,
          "offset": 20
        },
        "length": 27,
        "offset": 20,
        "operator": "*",
        "right": {
          "kind": "vertex_color",
          "length": 5,
          "offset": 42
        }
      }
    }
  ],
  "version": 1
}
)");
}

TEST(AstJson, TextureDeclarationsAndSplitOutputs) {
    std::string json = program_to_json(parse_program("texture d;out.rgb = d;out.a = 1;"));
    EXPECT_NE(json.find(R"("kind": "texture",
      "length": 10,
      "names": [
        {
          "kind": "name",
          "length": 1,
          "name": "d",
          "offset": 8,
          "refers_to": "texture"
        }
      ],)"),
              std::string::npos)
        << json;
    EXPECT_NE(json.find(R"("channels": "rgb",)"), std::string::npos);
    EXPECT_NE(json.find(R"("channels": "a",)"), std::string::npos);
}

} // namespace
} // namespace passplan::grammar
