#include "runtime/reference.hpp"

#include "compiler/compile.hpp"
#include "runtime/procedural.hpp"

#include <gtest/gtest.h>

namespace passplan::runtime {
namespace {

Bindings bind(std::initializer_list<std::pair<const char*, Texture>> textures) {
    Bindings bindings;
    for (const auto& [name, texture] : textures) bindings.textures[name] = texture;
    return bindings;
}

TEST(ReferenceExact, IsTheRealValueOfEveryPair) {
    ir::Graph graph = compiler::lower_source("AB", "<expr>");
    Bindings bindings = bind({{"A", gradient_texture(GradientAxis::X, 256, 256)}, {"B", gradient_texture(GradientAxis::Y, 256, 256)}});
    ImageF exact = reference_exact(graph, bindings, 256, 256);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x)
            for (int c = 0; c < 4; ++c) ASSERT_DOUBLE_EQ(exact.at(x, y, c), (x / 255.0) * (y / 255.0));
}

TEST(ReferenceExact, ClampsOnceAtTheOutput) {
    // (2A)·B − A·B = A·B exactly; an intermediate 2A above 1 does not clamp.
    ir::Graph graph = compiler::lower_source("2A*B - A*B", "<expr>");
    Bindings bindings = bind({{"A", solid_color_texture({204, 204, 204, 204}, 1, 1)}, {"B", solid_color_texture({255, 255, 255, 255}, 1, 1)}});
    EXPECT_DOUBLE_EQ(reference_exact(graph, bindings, 1, 1).at(0, 0, 0), 0.8);
    ir::Graph over = compiler::lower_source("A + B", "<expr>");
    EXPECT_DOUBLE_EQ(reference_exact(over, bindings, 1, 1).at(0, 0, 0), 1.0);
}

TEST(ReferenceExact, DotThreeAndSwizzles) {
    ir::Graph graph = compiler::lower_source("out.rgb = dot3(A, B); out.a = A.r;", "<expr>");
    Bindings bindings = bind({{"A", solid_color_texture({255, 0, 255, 7}, 1, 1)}, {"B", solid_color_texture({255, 255, 0, 9}, 1, 1)}});
    ImageF exact = reference_exact(graph, bindings, 1, 1);
    // 4·((½)(½) + (−½)(½) + (½)(−½)) = −1, clamped to 0.
    EXPECT_DOUBLE_EQ(exact.at(0, 0, 0), 0.0);
    EXPECT_DOUBLE_EQ(exact.at(0, 0, 3), 1.0);
}

TEST(ReferenceExact, MissingBindingIsAnInputError) {
    ir::Graph graph = compiler::lower_source("AB", "<expr>");
    Bindings bindings = bind({{"A", solid_color_texture({1, 2, 3, 4}, 1, 1)}});
    EXPECT_THROW(reference_exact(graph, bindings, 1, 1), InputError);
}

TEST(ReferenceClamped, ClampsWhereThePlanClampsAndNeverRounds) {
    // A + B − C on gles11: pass 1 holds A − C, clamped to 0; pass 2 adds B.
    auto compiled = compiler::compile("A + B - C", "<expr>", compiler::builtin_target("gles11"));
    ASSERT_EQ(compiled.plan.expression, "out = ((A + B) - C);");
    Bindings bindings = bind({{"A", solid_color_texture({51, 51, 51, 255}, 1, 1)},
                              {"B", solid_color_texture({204, 204, 204, 255}, 1, 1)},
                              {"C", solid_color_texture({128, 128, 128, 255}, 1, 1)}});
    ImageF clamped = reference_clamped(compiled.plan, bindings, 1, 1);
    ImageF exact = reference_exact(compiled.graph, bindings, 1, 1);
    EXPECT_DOUBLE_EQ(clamped.at(0, 0, 0), 204.0 / 255.0);                 // max(0, 51 − 128) + 204
    EXPECT_DOUBLE_EQ(exact.at(0, 0, 0), (51.0 + 204.0 - 128.0) / 255.0);  // 127/255
}

TEST(ReferenceClamped, KeepsTheRealValueThatRoundingWouldLose) {
    auto compiled = compiler::compile("AB", "<expr>", compiler::builtin_target("gles11"));
    Bindings bindings = bind({{"A", solid_color_texture({3, 3, 3, 3}, 1, 1)}, {"B", solid_color_texture({5, 5, 5, 5}, 1, 1)}});
    EXPECT_DOUBLE_EQ(reference_clamped(compiled.plan, bindings, 1, 1).at(0, 0, 0), (3.0 / 255.0) * (5.0 / 255.0));
}

} // namespace
} // namespace passplan::runtime

namespace passplan::runtime {
namespace {

// A band of rows is those rows of the whole image, for both references, through a copy to a
// temporary and a scissor-free multi-pass plan.
TEST(ReferenceRows, AreTheRowsOfTheWholeImage) {
    const int width = 9, height = 13;
    auto noise = [&](std::uint64_t seed) {
        return generate_procedural(Noise{seed}, width, height);
    };
    const Bindings bindings = bind({{"A", noise(1)}, {"B", noise(2)}, {"C", noise(3)}, {"D", noise(4)}});
    const compiler::Compiled compiled = compiler::compile("A - BC", "<expr>", compiler::builtin_target("gles11"));
    ASSERT_GT(plan::summarize(compiled.plan).copies, 0);
    const ImageF exact = reference_exact(compiled.graph, bindings, width, height);
    const ImageF clamped = reference_clamped(compiled.plan, bindings, width, height);
    for (auto [begin, end] : {std::pair{0, 13}, std::pair{0, 1}, std::pair{4, 9}, std::pair{12, 13}}) {
        // Init-captures: clang 14 cannot capture structured bindings (C++20 P1091).
        const auto rows = [&, begin = begin, end = end](const ImageF& image) {
            return std::vector<double>(image.rgba.begin() + std::ptrdiff_t(begin) * width * 4,
                                       image.rgba.begin() + std::ptrdiff_t(end) * width * 4);
        };
        const ImageF exact_rows = reference_exact_rows(compiled.graph, bindings, width, height, begin, end);
        const ImageF clamped_rows = reference_clamped_rows(compiled.plan, bindings, width, height, begin, end);
        EXPECT_EQ(exact_rows.height, end - begin);
        EXPECT_EQ(exact_rows.rgba, rows(exact)) << begin;
        EXPECT_EQ(clamped_rows.rgba, rows(clamped)) << begin;
    }
}

} // namespace
} // namespace passplan::runtime
