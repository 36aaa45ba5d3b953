// Every construct of the language: what it parses to, shown through the canonical print
// and, where the shape matters to the compiler, through the tree itself.

#include "grammar/parse.hpp"
#include "grammar/printer.hpp"

#include <gtest/gtest.h>

namespace passplan::grammar {
namespace {

std::string canonical(std::string_view source) { return print_program(parse_program(source)); }

const ast::Expression& output_expression(const ast::Program& program) {
    return std::get<ast::Output>(program.statements.back()).value;
}

TEST(Parse, JuxtapositionIsMultiplication) {
    EXPECT_EQ(canonical("AB + CD"), "((A * B) + (C * D))\n");
    EXPECT_EQ(canonical("2A"), "(2 * A)\n");
    EXPECT_EQ(canonical("A(B + C)"), "(A * (B + C))\n");
    EXPECT_EQ(canonical("(A + B)(C + D)"), "((A + B) * (C + D))\n");
    EXPECT_EQ(canonical("ABC"), "((A * B) * C)\n");
    EXPECT_EQ(canonical("A B"), "(A * B)\n");
}

TEST(Parse, CapitalLettersWithDigitsAreTextureNames) {
    EXPECT_EQ(canonical("T0T1"), "(T0 * T1)\n");
    EXPECT_EQ(canonical("T12 A3"), "(T12 * A3)\n");
    ast::Program program = parse_program("T0");
    const auto& name = std::get<ast::Name>(output_expression(program));
    EXPECT_EQ(name.text, "T0");
    EXPECT_EQ(name.kind, ast::NameKind::texture);
}

TEST(Parse, DeclaredTextureNames) {
    EXPECT_EQ(canonical("texture diffuse, lightmap;\ndiffuse lightmap"),
              "texture diffuse, lightmap;\n(diffuse * lightmap)\n");
    EXPECT_EQ(canonical("texture base_2;\nbase_2 * 2"), "texture base_2;\n(base_2 * 2)\n");
}

TEST(Parse, DeclaredNameBeforeBracketIsAProduct) {
    EXPECT_EQ(canonical("texture d;\nd(A + B)"), "texture d;\n(d * (A + B))\n");
    EXPECT_EQ(canonical("let x = A;\nx (B)"), "let x = A;\n(x * B)\n");
}

TEST(Parse, Operators) {
    EXPECT_EQ(canonical("A + B"), "(A + B)\n");
    EXPECT_EQ(canonical("A - B"), "(A - B)\n");
    EXPECT_EQ(canonical("A * B"), "(A * B)\n");
    EXPECT_EQ(canonical("A - B + C"), "((A - B) + C)\n");
    EXPECT_EQ(canonical("A * B * C"), "((A * B) * C)\n");
}

TEST(Parse, PrecedenceFromTightestToLoosest) {
    // swizzle, unary minus, juxtaposition, '*', then '+' and '-'
    EXPECT_EQ(canonical("-A.a"), "(-A.a)\n");
    EXPECT_EQ(canonical("-AB"), "((-A) * B)\n");
    EXPECT_EQ(canonical("A * BC"), "(A * (B * C))\n");
    EXPECT_EQ(canonical("AB * C + D"), "(((A * B) * C) + D)\n");
    EXPECT_EQ(canonical("A + B * C"), "(A + (B * C))\n");
    EXPECT_EQ(canonical("(A + B).rgb"), "(A + B).rgb\n");
    EXPECT_EQ(canonical("AB.a"), "(A * B.a)\n");
}

TEST(Parse, UnaryMinus) {
    EXPECT_EQ(canonical("-A"), "(-A)\n");
    EXPECT_EQ(canonical("--A"), "(-(-A))\n");
    EXPECT_EQ(canonical("A * -B"), "(A * (-B))\n");
    EXPECT_EQ(canonical("B - -A"), "(B - (-A))\n");
    // Only the first factor of a juxtaposition takes a sign: `A -B` subtracts.
    EXPECT_EQ(canonical("A -B"), "(A - B)\n");
    EXPECT_EQ(canonical("A(-B)"), "(A * (-B))\n");
}

TEST(Parse, NumericConstants) {
    EXPECT_EQ(canonical("0.5"), "0.5\n");
    EXPECT_EQ(canonical("2"), "2\n");
    EXPECT_EQ(canonical(".25A"), "(0.25 * A)\n");
    EXPECT_EQ(canonical("002.500"), "2.5\n");
    ast::Program program = parse_program("0.1");
    EXPECT_EQ(std::get<ast::Number>(output_expression(program)).value, 0.1);
}

TEST(Parse, ComplementsAndScales) {
    EXPECT_EQ(canonical("1 - A"), "(1 - A)\n");
    EXPECT_EQ(canonical("2A"), "(2 * A)\n");
    EXPECT_EQ(canonical("4*A"), "(4 * A)\n");
    EXPECT_EQ(canonical("0.5A"), "(0.5 * A)\n");
}

TEST(Parse, ColourConstants) {
    EXPECT_EQ(canonical("rgb(1, 0.5, 0)"), "rgb(1, 0.5, 0)\n");
    EXPECT_EQ(canonical("rgba(1,0.5,0,0.25)"), "rgba(1, 0.5, 0, 0.25)\n");
    EXPECT_EQ(canonical("#ff8000"), "#ff8000\n");
    EXPECT_EQ(canonical("#FF800080"), "#ff800080\n");
    EXPECT_EQ(canonical("#ff8000 A"), "(#ff8000 * A)\n");

    ast::Program program = parse_program("#ff800080");
    const auto& color = std::get<ast::Color>(output_expression(program));
    EXPECT_EQ(color.notation, ast::ColorNotation::hex8);
    EXPECT_EQ(color.rgba, (std::array<double, 4>{1.0, 128 / 255.0, 0.0, 128 / 255.0}));

    program = parse_program("rgb(1, 0.5, 0)");
    const auto& rgb = std::get<ast::Color>(output_expression(program));
    EXPECT_EQ(rgb.notation, ast::ColorNotation::rgb);
    EXPECT_EQ(rgb.rgba, (std::array<double, 4>{1.0, 0.5, 0.0, 1.0}));

    program = parse_program("#ff8000");
    EXPECT_EQ(std::get<ast::Color>(output_expression(program)).rgba[3], 1.0);
}

TEST(Parse, VertexColour) {
    EXPECT_EQ(canonical("color A"), "(color * A)\n");
    ast::Program program = parse_program("color");
    EXPECT_TRUE(std::holds_alternative<ast::VertexColor>(output_expression(program)));
}

TEST(Parse, Functions) {
    EXPECT_EQ(canonical("lerp(A, B, 0.5)"), "lerp(A, B, 0.5)\n");
    EXPECT_EQ(canonical("dot3(A, B)"), "dot3(A, B)\n");
    EXPECT_EQ(canonical("min(A, B) + max(A,B)"), "(min(A, B) + max(A, B))\n");
    EXPECT_EQ(canonical("lerp(A, B, C.a)D"), "(lerp(A, B, C.a) * D)\n");

    ast::Program program = parse_program("lerp(A, B, T0)");
    const auto& call = *std::get<ast::Box<ast::Call>>(output_expression(program));
    EXPECT_EQ(call.function, ast::Function::lerp);
    ASSERT_EQ(call.arguments.size(), 3u);
    EXPECT_EQ(std::get<ast::Name>(call.arguments[2]).text, "T0");
}

TEST(Parse, Swizzles) {
    EXPECT_EQ(canonical("A.rgb"), "A.rgb\n");
    EXPECT_EQ(canonical("A.a"), "A.a\n");
    EXPECT_EQ(canonical("A.aaa"), "A.aaa\n");
    EXPECT_EQ(canonical("A.r"), "A.r\n");
    EXPECT_EQ(canonical("A.rgba"), "A.rgba\n");
    EXPECT_EQ(canonical("A.bgra.a"), "A.bgra.a\n");
    EXPECT_EQ(canonical("2.a"), "2.a\n");

    ast::Program program = parse_program("A.a");
    const auto& alpha = *std::get<ast::Box<ast::Swizzle>>(output_expression(program));
    EXPECT_EQ(alpha.pattern, "a");
    EXPECT_EQ(alpha.channels(), (std::array<int, 4>{3, 3, 3, 3}));
}

TEST(Parse, SwizzleChannelRules) {
    auto channels_of = [](std::string pattern) {
        ast::Swizzle swizzle{ast::Name{"A", ast::NameKind::texture, {}}, pattern, {}};
        return swizzle.channels();
    };
    EXPECT_EQ(channels_of("g"), (std::array<int, 4>{1, 1, 1, 1}));   // replicated
    EXPECT_EQ(channels_of("bgr"), (std::array<int, 4>{2, 1, 0, 3})); // alpha kept
    EXPECT_EQ(channels_of("aaa"), (std::array<int, 4>{3, 3, 3, 3}));
    EXPECT_EQ(channels_of("abgr"), (std::array<int, 4>{3, 2, 1, 0})); // exact
}

TEST(Parse, LetBindings) {
    ast::Program program = parse_program("let shade = AB;\nshade + C");
    EXPECT_EQ(print_program(program), "let shade = (A * B);\n(shade + C)\n");
    const auto& sum = *std::get<ast::Box<ast::Binary>>(output_expression(program));
    const auto& use = std::get<ast::Name>(sum.left);
    EXPECT_EQ(use.kind, ast::NameKind::binding);
    const ast::Let* let = ast::find_binding(program, "shade");
    ASSERT_NE(let, nullptr);
    EXPECT_EQ(print_expression(let->value), "(A * B)");
    EXPECT_EQ(ast::find_binding(program, "other"), nullptr);
}

TEST(Parse, OutputStatements) {
    EXPECT_EQ(canonical("out = A;"), "out = A;\n");
    EXPECT_EQ(canonical("out.rgb = A; out.a = B.a;"), "out.rgb = A;\nout.a = B.a;\n");
    EXPECT_EQ(canonical("out.rgba = A;"), "out = A;\n");
    EXPECT_EQ(canonical("A;"), "A\n");
    EXPECT_EQ(canonical("A; let x = B;"), "A;\nlet x = B;\n");
}

TEST(Parse, MissingOutputHalfIsAConstant) {
    ast::ProgramOutput only_rgb = ast::output_of(parse_program("out.rgb = A;"));
    EXPECT_EQ(print_expression(only_rgb.rgb), "A");
    EXPECT_EQ(print_expression(only_rgb.alpha), "1");

    ast::ProgramOutput only_alpha = ast::output_of(parse_program("out.a = B.a;"));
    EXPECT_EQ(print_expression(only_alpha.rgb), "rgb(0, 0, 0)");
    EXPECT_EQ(print_expression(only_alpha.alpha), "B.a");

    ast::ProgramOutput both = ast::output_of(parse_program("AB"));
    EXPECT_EQ(print_expression(both.rgb), "(A * B)");
    EXPECT_EQ(print_expression(both.alpha), "(A * B)");
}

TEST(Parse, CommentsAndWhiteSpace) {
    EXPECT_EQ(canonical("// the whole shader\nA // base\n  + B // light\n"), "(A + B)\n");
    EXPECT_EQ(canonical("\tA\r\n+\r\nB"), "(A + B)\n");
    EXPECT_EQ(canonical("A // é in a comment is fine"), "A\n");
}

TEST(Parse, SpansPointIntoTheSource) {
    ast::Program program = parse_program("let x = A + B.rgb;\nx");
    const ast::Let& let = std::get<ast::Let>(program.statements[0]);
    EXPECT_EQ(let.span.offset, 0u);
    EXPECT_EQ(let.span.length, 18u);
    EXPECT_EQ(let.name.span.offset, 4u);
    const auto& sum = *std::get<ast::Box<ast::Binary>>(let.value);
    EXPECT_EQ(sum.span.offset, 8u);
    EXPECT_EQ(sum.span.length, 9u);
    EXPECT_EQ(ast::span_of(sum.left).offset, 8u);
    const auto& swizzle = *std::get<ast::Box<ast::Swizzle>>(sum.right);
    EXPECT_EQ(swizzle.span.offset, 12u);
    EXPECT_EQ(swizzle.span.length, 5u);
    const ast::Output& output = std::get<ast::Output>(program.statements[1]);
    EXPECT_TRUE(output.bare);
    EXPECT_EQ(ast::span_of(output.value).offset, 19u);
}

} // namespace
} // namespace passplan::grammar
