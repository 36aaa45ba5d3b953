// Property: printing a tree and parsing the text gives the same tree, for thousands of
// random valid programs (seeded, so every run checks the same ones), and printing is a
// fixed point: print(parse(print(x))) == print(x).

#include "grammar/limits.hpp"
#include "grammar/parse.hpp"
#include "grammar/printer.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <random>

namespace passplan::grammar {
namespace {

class RandomProgram {
public:
    explicit RandomProgram(std::uint32_t seed) : random_(seed) {}

    ast::Program program() {
        ast::Program result;
        textures_.clear();
        bindings_.clear();
        if (chance(0.5)) {
            ast::TextureDeclaration declaration;
            int count = pick(1, 3);
            for (int i = 0; i < count; ++i) {
                std::string name = "map" + std::to_string(i);
                textures_.push_back(name);
                declaration.names.push_back({name, ast::NameKind::texture, {}});
            }
            result.statements.push_back(declaration);
        }
        int lets = pick(0, 3);
        for (int i = 0; i < lets; ++i) {
            std::string name = i % 2 ? "value_" + std::to_string(i) : "v" + std::to_string(i);
            result.statements.push_back(
                ast::Let{{name, ast::NameKind::binding, {}}, expression(pick(1, 6)), {}});
            bindings_.push_back(name);
        }
        switch (pick(0, 4)) {
        case 0: result.statements.push_back(output(ast::OutputChannels::rgba, true)); break;
        case 1: result.statements.push_back(output(ast::OutputChannels::rgba, false)); break;
        case 2:
            result.statements.push_back(output(ast::OutputChannels::rgb, false));
            result.statements.push_back(output(ast::OutputChannels::alpha, false));
            break;
        case 3: result.statements.push_back(output(ast::OutputChannels::alpha, false)); break;
        default:
            // A bare output followed by more statements takes a ';'.
            result.statements.push_back(output(ast::OutputChannels::rgba, true));
            result.statements.push_back(
                ast::Let{{"after", ast::NameKind::binding, {}}, expression(2), {}});
        }
        return result;
    }

    ast::Expression expression(int depth) {
        if (depth <= 1 || chance(0.2)) return leaf();
        switch (pick(0, 5)) {
        case 0: return ast::Box<ast::Negate>(ast::Negate{expression(depth - 1), {}});
        case 1:
        case 2: {
            auto op = static_cast<ast::BinaryOperator>(pick(0, 2));
            return ast::Box<ast::Binary>(
                ast::Binary{op, expression(depth - 1), expression(depth - 1), {}});
        }
        case 3: {
            auto function = static_cast<ast::Function>(pick(0, 3));
            ast::Call call{function, {}, {}};
            for (int i = 0; i < ast::argument_count(function); ++i) {
                call.arguments.push_back(expression(depth - 1));
            }
            return ast::Box<ast::Call>(std::move(call));
        }
        default: return ast::Box<ast::Swizzle>(ast::Swizzle{expression(depth - 1), swizzle(), {}});
        }
    }

    // A chain exactly `depth` levels deep, each level a random kind of node.
    ast::Expression deep(int depth) {
        ast::Expression result = leaf();
        for (int level = 2; level <= depth; ++level) {
            switch (pick(0, 3)) {
            case 0: result = ast::Box<ast::Negate>(ast::Negate{std::move(result), {}}); break;
            case 1:
                result = ast::Box<ast::Binary>(ast::Binary{
                    static_cast<ast::BinaryOperator>(pick(0, 2)), leaf(), std::move(result), {}});
                break;
            case 2:
                result = ast::Box<ast::Call>(
                    ast::Call{ast::Function::min, {std::move(result), leaf()}, {}});
                break;
            default:
                result = ast::Box<ast::Swizzle>(ast::Swizzle{std::move(result), swizzle(), {}});
            }
        }
        return result;
    }

private:
    ast::Output output(ast::OutputChannels channels, bool bare) {
        return ast::Output{channels, expression(pick(1, 7)), bare, {}};
    }

    ast::Expression leaf() {
        switch (pick(0, 5)) {
        case 0: return ast::Number{number(), {}};
        case 1: return color();
        case 2: return ast::VertexColor{};
        case 3:
            if (!bindings_.empty()) {
                return ast::Name{bindings_[std::size_t(pick(0, int(bindings_.size()) - 1))],
                                 ast::NameKind::binding,
                                 {}};
            }
            [[fallthrough]];
        case 4:
            if (!textures_.empty()) {
                return ast::Name{textures_[std::size_t(pick(0, int(textures_.size()) - 1))],
                                 ast::NameKind::texture,
                                 {}};
            }
            [[fallthrough]];
        default: {
            std::string name(1, char('A' + pick(0, 25)));
            if (chance(0.3)) name += std::to_string(pick(0, 15));
            return ast::Name{name, ast::NameKind::texture, {}};
        }
        }
    }

    double number() {
        switch (pick(0, 3)) {
        case 0: return std::array<double, 5>{0.5, 2, 4, 1, 0}[std::size_t(pick(0, 4))];
        case 1: return pick(0, 255) / 255.0;
        case 2: return pick(0, 100000) / 1000.0;
        default: return std::uniform_real_distribution<double>(0, 1000)(random_);
        }
    }

    ast::Color color() {
        ast::Color color;
        color.notation = static_cast<ast::ColorNotation>(pick(0, 3));
        bool hex = color.notation == ast::ColorNotation::hex6 ||
                   color.notation == ast::ColorNotation::hex8;
        bool alpha = color.notation == ast::ColorNotation::rgba ||
                     color.notation == ast::ColorNotation::hex8;
        for (int i = 0; i < 4; ++i) {
            if (i == 3 && !alpha) break;
            color.rgba[std::size_t(i)] =
                hex ? pick(0, 255) / 255.0 : std::uniform_real_distribution<double>(0, 1)(random_);
        }
        return color;
    }

    std::string swizzle() {
        static const int sizes[] = {1, 3, 4};
        int size = sizes[pick(0, 2)];
        std::string pattern;
        for (int i = 0; i < size; ++i) pattern += "rgba"[pick(0, 3)];
        return pattern;
    }

    int pick(int low, int high) { return std::uniform_int_distribution<int>(low, high)(random_); }
    bool chance(double p) { return std::bernoulli_distribution(p)(random_); }

    std::mt19937 random_;
    std::vector<std::string> textures_;
    std::vector<std::string> bindings_;
};

TEST(RoundTrip, ParsingThePrintGivesTheSameTree) {
    RandomProgram random(20240601);
    for (int i = 0; i < 5000; ++i) {
        ast::Program original = random.program();
        std::string text = print_program(original);
        SCOPED_TRACE(text);
        ast::Program parsed = parse_program(text);
        ASSERT_TRUE(ast::structurally_equal(parsed, original));
        ASSERT_EQ(print_program(parsed), text);
    }
}

TEST(RoundTrip, TreesAtTheDepthLimitRoundTrip) {
    RandomProgram random(7);
    for (int i = 0; i < 50; ++i) {
        ast::Program original;
        original.statements.push_back(
            ast::Output{ast::OutputChannels::rgba, random.deep(max_nesting_depth), true, {}});
        std::string text = print_program(original);
        ast::Program parsed = parse_program(text);
        ASSERT_TRUE(ast::structurally_equal(parsed, original)) << text;
        ASSERT_EQ(print_program(parsed), text);
    }
}

TEST(RoundTrip, OneLevelPastTheLimitIsRejected) {
    RandomProgram random(8);
    ast::Program too_deep;
    too_deep.statements.push_back(
        ast::Output{ast::OutputChannels::rgba, random.deep(max_nesting_depth + 1), true, {}});
    EXPECT_THROW(parse_program(print_program(too_deep)), InputError);
}

TEST(RoundTrip, StructuralEqualityNoticesEveryDifference) {
    RandomProgram random(99);
    int different = 0;
    for (int i = 0; i < 500; ++i) {
        ast::Program a = random.program();
        ast::Program b = random.program();
        // Trees are equal exactly when their canonical texts are.
        EXPECT_EQ(ast::structurally_equal(a, b), print_program(a) == print_program(b));
        different += !ast::structurally_equal(a, b);
        EXPECT_TRUE(ast::structurally_equal(a, a));
    }
    EXPECT_GT(different, 450);
}

} // namespace
} // namespace passplan::grammar
