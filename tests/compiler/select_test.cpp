// Selection against hand-derived chains: which stages, in which order, reading what, for
// small expressions on the built-in targets.
#include "compiler/select.hpp"

#include "compiler/compile.hpp"
#include "compiler/print_ir.hpp"

#include <gtest/gtest.h>

namespace passplan::compiler {
namespace {

// One argument as "A", "1-A", "A.a", "1-A.a", "color", "PREVIOUS" or a constant.
std::string input_text(const ir::Graph& graph, const StageInput& input) {
    std::string text;
    switch (input.kind) {
    case StageInput::Kind::Texture: text = graph[input.node].name; break;
    case StageInput::Kind::Constant: text = ir::print_constant(graph[input.node].value); break;
    case StageInput::Kind::PrimaryColor: text = "color"; break;
    case StageInput::Kind::Previous: text = "PREVIOUS"; break;
    }
    switch (input.operand) {
    case CombineOperand::SrcColor: return text;
    case CombineOperand::OneMinusSrcColor: return "1-" + text;
    case CombineOperand::SrcAlpha: return text + ".a";
    case CombineOperand::OneMinusSrcAlpha: return "1-" + text + ".a";
    }
    return text;
}

// A chain as "REPLACE(A) | MODULATE(PREVIOUS, B)", unit 0 first; "x2" marks a scale.
std::string chain_text(const ir::Graph& graph, const Chain& chain) {
    std::string text;
    for (const Stage& stage : chain.stages) {
        if (!text.empty()) text += " | ";
        text += stage.classic ? std::string(name_of(*stage.classic)) : std::string(name_of(stage.function));
        text += "(";
        for (int i = 0; i < stage.input_count; ++i)
            text += (i ? ", " : "") + input_text(graph, stage.inputs[std::size_t(i)]);
        text += ")";
        if (stage.scale != 1) text += "x" + std::to_string(stage.scale);
    }
    return text;
}

// The chain for the RGB (or alpha) of `expression` on `target`.
std::optional<std::string> select(const Target& target, const std::string& expression,
                                  ChannelGroup group = ChannelGroup::Rgb) {
    ir::Graph graph = lower_source(expression, "<expr>");
    Selector selector(graph, target);
    const ir::NodeId node = group == ChannelGroup::Rgb ? graph.output.rgb : graph.output.alpha;
    std::optional<Chain> chain = selector.chain(node, group);
    if (!chain) return std::nullopt;
    EXPECT_EQ(chain->group, group);
    EXPECT_EQ(chain->value, node);
    return chain_text(graph, *chain);
}

std::optional<std::string> select(const char* target_name, const std::string& expression,
                                  ChannelGroup group = ChannelGroup::Rgb) {
    return select(builtin_target(target_name), expression, group);
}

// gl11 with `units` texture units: classic modes on every unit.
Target classic_target(int units) {
    Target target = builtin_target("gl11");
    target.texture_units = units;
    return target;
}

TEST(Select, ATextureIsOneReplaceStage) {
    EXPECT_EQ(select("gles11", "A"), "REPLACE(A)");
    EXPECT_EQ(select("gl13", "A"), "REPLACE(A)");
}

TEST(Select, AProductTakesOneUnitPerTexture) {
    // Without a crossbar each unit reads only its own texture: A on unit 0, B on unit 1,
    // which combines the previous unit's value with its own.
    EXPECT_EQ(select("gles11", "AB"), "REPLACE(A) | MODULATE(PREVIOUS, B)");
    EXPECT_EQ(select("gl13", "AB"), "REPLACE(A) | MODULATE(PREVIOUS, B)");
}

TEST(Select, ASumIsAnAddStage) {
    EXPECT_EQ(select("gles11", "A + B"), "REPLACE(A) | ADD(PREVIOUS, B)");
}

TEST(Select, MoreTexturesThanUnitsHaveNoChain) {
    EXPECT_EQ(select("gles11", "ABC"), std::nullopt);
    EXPECT_EQ(select("gl13", "ABC"), "REPLACE(A) | MODULATE(PREVIOUS, B) | MODULATE(PREVIOUS, C)");
    EXPECT_EQ(select("gles11", "AB + CD"), std::nullopt);
}

TEST(Select, ColourAndConstantsNeedNoStage) {
    EXPECT_EQ(select("gles11", "color"), "");
    EXPECT_EQ(select("gles11", "0.5"), "");
}

TEST(Select, AProductWithTheColourReadsItAsAnArgument) {
    EXPECT_EQ(select("gles11", "A color"), "MODULATE(A, color)");
}

TEST(Select, OneMinusAProductIsOneInterpolate) {
    // 1 − A·C = INTERPOLATE(1 − A, 1, C): A on unit 0, the interpolation on unit 1.
    EXPECT_EQ(select("gles11", "1 - AC"), "REPLACE(A) | INTERPOLATE(1-PREVIOUS, 1, C)");
}

TEST(Select, ScalesAreStageScales) {
    EXPECT_EQ(select("gles11", "2AB"), "REPLACE(A) | MODULATE(PREVIOUS, B)x2");
    EXPECT_EQ(select("gles11", "4A"), "REPLACE(A)x4");
}

TEST(Select, AlphaIsSelectedApart) {
    EXPECT_EQ(select("gles11", "AB", ChannelGroup::Alpha), "REPLACE(A.a) | MODULATE(PREVIOUS.a, B.a)");
}

TEST(Select, ClassicModesOnGl11) {
    // GL 1.1: one unit and classic modes only, so A·color is MODULATE and A·B has no chain.
    EXPECT_EQ(select("gl11", "A color"), "MODULATE(color, A)");
    EXPECT_EQ(select("gl11", "A"), "REPLACE(A)");
    EXPECT_EQ(select("gl11", "AB"), std::nullopt);
}

TEST(Select, ClassicModesChainOverSeveralUnits) {
    // A unit's fragment colour Cf is the previous unit's output, so a texture read on unit 0
    // by REPLACE reaches unit 1 as Cf: A·B is one pass on two classic units.
    const Target two = classic_target(2);
    EXPECT_EQ(select(two, "AB"), "REPLACE(B) | MODULATE(PREVIOUS, A)");
    EXPECT_EQ(select(two, "A + B"), "REPLACE(B) | ADD(PREVIOUS, A)");
    EXPECT_EQ(select(two, "A color"), "MODULATE(color, A)");
    EXPECT_EQ(select(two, "ABC"), std::nullopt);
    EXPECT_EQ(select(classic_target(3), "ABC"), "REPLACE(B) | MODULATE(PREVIOUS, A) | MODULATE(PREVIOUS, C)");
    // DECAL: lerp(Cf, Ct, At), with Cf the product of the units below.
    EXPECT_EQ(select(classic_target(3), "lerp(B color, A, A.a)"), "MODULATE(color, B) | DECAL(PREVIOUS, A)");
}

} // namespace
} // namespace passplan::compiler
