#include "compiler/ranges.hpp"

#include "compiler/lower.hpp"
#include "grammar/parse.hpp"

#include <gtest/gtest.h>

#include <random>

namespace passplan::compiler {
namespace {

using ir::Graph;
using ir::NodeId;
using ir::Op;

constexpr Interval unit{0, 1};

ChannelRanges same(Interval interval) { return {interval, interval, interval, interval}; }

Graph lowered(const std::string& source) {
    return lower(grammar::parse_program(source, "<expr>"), "<expr>", source);
}

// The bounds of the output's colour node.
ChannelRanges output_ranges(const std::string& source, const RangeFacts& facts = {}) {
    Graph graph = lowered(source);
    return ranges(graph, facts)[graph.output.rgb];
}

TEST(Interval, Arithmetic) {
    EXPECT_EQ((Interval{0.25, 0.5} + Interval{0, 1}), (Interval{0.25, 1.5}));
    EXPECT_EQ((Interval{0.25, 0.5} - Interval{0, 1}), (Interval{-0.75, 0.5}));
    EXPECT_EQ((Interval{-0.5, 0.5} * Interval{-2, 1}), (Interval{-1, 1}));
    EXPECT_EQ((Interval{0.5, 1} * Interval{0.5, 1}), (Interval{0.25, 1}));
    EXPECT_EQ(hull(Interval{0, 0.25}, Interval{0.5, 0.75}), (Interval{0, 0.75}));
    EXPECT_EQ(square(Interval{-0.5, 0.25}), (Interval{0, 0.25}));
    EXPECT_EQ(square(Interval{-1, -0.5}), (Interval{0.25, 1}));
    // With t in [0,1] a lerp stays within the hull of its ends.
    EXPECT_EQ(lerp(Interval{0.25, 0.5}, Interval{0.75, 1}, unit), (Interval{0.25, 1}));
    EXPECT_EQ(lerp(Interval{0.25, 0.5}, Interval{0.75, 1}, Interval{0.5, 0.5}), (Interval{0.5, 0.75}));
    // Outside [0,1] it extrapolates: at t = −1 it is 2a − b, at t = 2 it is 2b − a.
    EXPECT_EQ(lerp(Interval{0, 1}, Interval{0, 1}, Interval{-1, 2}), (Interval{-1, 2}));
    EXPECT_EQ(lerp(Interval{0, 0}, Interval{1, 1}, Interval{-1, 2}), (Interval{-1, 2}));
}

TEST(Interval, MaySaturateWhenItLeavesTheUnitInterval) {
    EXPECT_FALSE(may_saturate(Interval{0, 1}));
    EXPECT_FALSE(may_saturate(Interval{0.25, 0.25}));
    EXPECT_TRUE(may_saturate(Interval{-0.25, 0.5}));
    EXPECT_TRUE(may_saturate(Interval{0.5, 1.25}));
    ChannelRanges rgb_fine_alpha_not{unit, unit, unit, Interval{0, 2}};
    EXPECT_TRUE(may_saturate(rgb_fine_alpha_not));
    EXPECT_FALSE(may_saturate(rgb_fine_alpha_not, {true, true, true, false}));
}

TEST(Ranges, InputsAreInTheUnitInterval) {
    EXPECT_EQ(output_ranges("A"), same(unit));
    EXPECT_EQ(output_ranges("color"), same(unit));
}

TEST(Ranges, EachOp) {
    EXPECT_EQ(output_ranges("A + B"), same({0, 2}));
    EXPECT_EQ(output_ranges("A - B"), same({-1, 1}));
    EXPECT_EQ(output_ranges("AB"), same({0, 1}));
    EXPECT_EQ(output_ranges("1 - A"), same({0, 1}));
    EXPECT_EQ(output_ranges("-A"), same({-1, 0}));
    EXPECT_EQ(output_ranges("2A + 0.25"), same({0.25, 2.25}));
    EXPECT_EQ(output_ranges("lerp(A, B, color)"), same({0, 1}));
    EXPECT_EQ(output_ranges("min(A, 0.5)"), same({0, 0.5}));
    EXPECT_EQ(output_ranges("max(A, 0.5)"), same({0.5, 1}));
    EXPECT_EQ(output_ranges("min(A - B, B)"), same({-1, 1}));
    EXPECT_EQ(output_ranges("rgba(1, 0.5, 0, 0.25)"), (ChannelRanges{{{1, 1}, {0.5, 0.5}, {0, 0}, {0.25, 0.25}}}));
}

TEST(Ranges, Dot3IsFourTimesTheSumOverRgb) {
    // Each (a − ½)(b − ½) lies in [−¼, ¼]; three of them, times 4: [−3, 3], in all channels.
    EXPECT_EQ(output_ranges("dot3(A, B)"), same({-3, 3}));
    // The same operand twice is a sum of squares: never negative.
    EXPECT_EQ(output_ranges("dot3(A, A)"), same({0, 3}));
    // A constant normal (½, ½, 1) against a texture: 4·(b − ½)/2 ∈ [−1, 1].
    EXPECT_EQ(output_ranges("dot3(rgb(0.5, 0.5, 1), B)"), same({-1, 1}));
}

TEST(Ranges, ProductsOfANodeWithItselfAreSquares) {
    EXPECT_EQ(output_ranges("(A - 0.5)(A - 0.5)"), same({0, 0.25}));
    EXPECT_EQ(output_ranges("(A - 0.5)(B - 0.5)"), same({-0.25, 0.25}));
}

TEST(Ranges, SwizzlesMoveChannelBounds) {
    RangeFacts facts;
    facts.set_channels("A", ChannelRanges{{{0, 0.25}, {0.25, 0.5}, {0.5, 0.75}, {0.75, 1}}});
    EXPECT_EQ(output_ranges("A.a", facts), same({0.75, 1}));
    EXPECT_EQ(output_ranges("A.bgr", facts), (ChannelRanges{{{0.5, 0.75}, {0.25, 0.5}, {0, 0.25}, {0.75, 1}}}));
    EXPECT_EQ(output_ranges("A.abgr", facts), (ChannelRanges{{{0.75, 1}, {0.5, 0.75}, {0.25, 0.5}, {0, 0.25}}}));
}

TEST(Ranges, FactsNarrowInputs) {
    RangeFacts facts;
    facts.set("A", Interval{0.5, 1}).set_constant("color", {1, 0.5, 0, 1});
    EXPECT_EQ(output_ranges("A color", facts), (ChannelRanges{{{0.5, 1}, {0.25, 0.5}, {0, 0}, {0.5, 1}}}));
    EXPECT_EQ(output_ranges("A + B", facts), same({0.5, 2}));
}

TEST(Ranges, EveryNodeIsBounded) {
    Graph graph = lowered("(A + B) - C");
    auto bounds = ranges(graph);
    ASSERT_EQ(bounds.size(), graph.size());
    EXPECT_EQ(bounds[0], same(unit));       // A
    EXPECT_EQ(bounds[2], same({0, 2}));     // A + B
    EXPECT_EQ(bounds[4], same({-1, 2}));    // (A + B) − C
}

TEST(Ranges, ExtendBoundsOnlyTheNewNodes) {
    Graph graph;
    NodeId a = graph.texture("A");
    RangeFacts facts;
    facts.set("A", Interval{0.5, 1});
    std::vector<ChannelRanges> computed = ranges(graph, facts);
    ASSERT_EQ(computed.size(), 1u);
    computed[0] = same({0.5, 0.75}); // left alone by extend_ranges: only new ids are bounded
    NodeId twice = graph.binary(Op::Add, a, a);
    extend_ranges(graph, computed, facts);
    ASSERT_EQ(computed.size(), 2u);
    EXPECT_EQ(computed[0], same({0.5, 0.75}));
    EXPECT_EQ(computed[twice], same({1, 1.5}));
}

// The bounds hold: random inputs within the facts give values within the bounds.
TEST(Ranges, AreSoundOnRandomInputs) {
    Graph graph = lowered("lerp(A - B, 2C, dot3(A, C)) + min(A, B.a) * max(color, 0.25) - (A - 0.5)(A - 0.5)");
    auto bounds = ranges(graph);
    std::mt19937 random(1234);
    std::uniform_real_distribution<double> unit_value(0, 1);
    for (int sample = 0; sample < 2000; ++sample) {
        std::map<std::string, ir::Vec4> inputs;
        for (const char* name : {"A", "B", "C", "color"})
            inputs[name] = {unit_value(random), unit_value(random), unit_value(random), unit_value(random)};
        std::vector<ir::Vec4> value(graph.size());
        for (NodeId id = 0; id < graph.size(); ++id) {
            const ir::Node& node = graph[id];
            const ir::Vec4 &a = value[node.operands[0]], &b = value[node.operands[1]], &t = value[node.operands[2]];
            ir::Vec4& out = value[id];
            double dot = 4 * ((a[0] - 0.5) * (b[0] - 0.5) + (a[1] - 0.5) * (b[1] - 0.5) + (a[2] - 0.5) * (b[2] - 0.5));
            for (std::size_t i = 0; i < 4; ++i) {
                switch (node.op) {
                case Op::Texture: out[i] = inputs[node.name][i]; break;
                case Op::PrimaryColor: out[i] = inputs["color"][i]; break;
                case Op::Constant: out[i] = node.value[i]; break;
                case Op::Add: out[i] = a[i] + b[i]; break;
                case Op::Subtract: out[i] = a[i] - b[i]; break;
                case Op::Multiply: out[i] = a[i] * b[i]; break;
                case Op::Lerp: out[i] = a[i] * (1 - t[i]) + b[i] * t[i]; break;
                case Op::Dot3: out[i] = dot; break;
                case Op::Min: out[i] = std::min(a[i], b[i]); break;
                case Op::Max: out[i] = std::max(a[i], b[i]); break;
                case Op::Swizzle: out[i] = a[node.pattern[i]]; break;
                }
                ASSERT_TRUE(bounds[id][i].lo - 1e-12 <= out[i] && out[i] <= bounds[id][i].hi + 1e-12)
                    << "node " << id << " channel " << i;
            }
        }
    }
}

// --- sums --------------------------------------------------------------------------------

TEST(SumTerms, FlattenAddsAndSubtractsWithSigns) {
    Graph graph = lowered("(A + B) - (C - D)");
    auto terms = sum_terms(graph, graph.output.rgb);
    NodeId a = 0, b = 1, c = 3, d = 4;
    EXPECT_EQ(terms, (std::vector<SignedTerm>{{a, false}, {b, false}, {c, true}, {d, false}}));
    Graph single = lowered("AB");
    EXPECT_EQ(sum_terms(single, single.output.rgb), (std::vector<SignedTerm>{{2, false}}));
}

TEST(SumTerms, ALongChainDoesNotRecurse) {
    // The grammar limits nesting, so the chain is built from lets: s1 = s0 − B, s2 = s1 + A, …
    std::string source = "let s0 = A;\n";
    for (int i = 1; i <= 5000; ++i)
        source += "let s" + std::to_string(i) + " = s" + std::to_string(i - 1) + (i % 2 ? " - B;\n" : " + A;\n");
    source += "s5000";
    Graph graph = lowered(source);
    auto terms = sum_terms(graph, graph.output.rgb);
    ASSERT_EQ(terms.size(), 5001u);
    // Sums put their operands in id order, so count rather than compare positions.
    EXPECT_EQ(std::count(terms.begin(), terms.end(), SignedTerm{0, false}), 2501); // + A
    EXPECT_EQ(std::count(terms.begin(), terms.end(), SignedTerm{1, true}), 2500);  // − B
}

// A + B − C with A ∈ [¾, 1], B ∈ [0, ¼], C ∈ [½, ¾]: A + B may reach 1¼, but A − C stays in
// [0, ½] and (A − C) + B in [0, ¾]. Every other order leaves [0,1] on the way.
TEST(OrderSum, FindsTheOrderThatNeverSaturates) {
    Graph graph = lowered("A + B - C");
    RangeFacts facts;
    facts.set("A", Interval{0.75, 1}).set("B", Interval{0, 0.25}).set("C", Interval{0.5, 0.75});
    auto bounds = ranges(graph, facts);
    auto terms = sum_terms(graph, graph.output.rgb);
    NodeId a = 0, b = 1, c = 3;
    ASSERT_EQ(terms, (std::vector<SignedTerm>{{a, false}, {b, false}, {c, true}}));

    // As written, the first partial sum A + B may exceed 1.
    EXPECT_TRUE(may_saturate(bounds[a][0] + bounds[b][0]));

    SumOrder order = order_sum(terms, bounds);
    EXPECT_EQ(order.terms, (std::vector<SignedTerm>{{a, false}, {c, true}, {b, false}}));
    EXPECT_TRUE(order.saturation_free);
    EXPECT_EQ(order.safe_partial_sums, 2u);
    EXPECT_FALSE(order.result_may_saturate);
    ASSERT_EQ(order.partial_sums.size(), 3u);
    EXPECT_EQ(order.partial_sums[0], same({0.75, 1}));
    EXPECT_EQ(order.partial_sums[1], same({0, 0.5}));
    EXPECT_EQ(order.partial_sums[2], same({0, 0.75}));
}

TEST(OrderSum, FlagsUnavoidableSaturation) {
    // With every input in [0,1], A + B − C can leave [0,1] after its first term in any order.
    Graph graph = lowered("A + B - C");
    auto bounds = ranges(graph);
    SumOrder order = order_sum(sum_terms(graph, graph.output.rgb), bounds);
    EXPECT_FALSE(order.saturation_free);
    EXPECT_EQ(order.safe_partial_sums, 1u); // A alone is fine
    EXPECT_TRUE(order.result_may_saturate);
    EXPECT_EQ(order.terms, (std::vector<SignedTerm>{{0, false}, {1, false}, {3, true}}));
    EXPECT_EQ(order.partial_sums[1], same({0, 2}));
}

TEST(OrderSum, ASumThatStartsWithASubtractionIsReordered) {
    // −C + A: starting from −C leaves [0,1] at once; A − C with A ∈ [½, 1], C ∈ [0, ½] does not.
    Graph graph = lowered("A - C");
    RangeFacts facts;
    facts.set("A", Interval{0.5, 1}).set("C", Interval{0, 0.5});
    auto bounds = ranges(graph, facts);
    std::vector<SignedTerm> terms{{1, true}, {0, false}};
    SumOrder order = order_sum(terms, bounds);
    EXPECT_EQ(order.terms, (std::vector<SignedTerm>{{0, false}, {1, true}}));
    EXPECT_TRUE(order.saturation_free);
}

TEST(OrderSum, OnlyTheChannelsAskedForCount) {
    // A + B − C with the fact ranges in rgb but alpha unconstrained.
    Graph graph = lowered("A + B - C");
    RangeFacts facts;
    facts.set_channels("A", ChannelRanges{{{0.75, 1}, {0.75, 1}, {0.75, 1}, {0, 1}}});
    facts.set_channels("B", ChannelRanges{{{0, 0.25}, {0, 0.25}, {0, 0.25}, {0, 1}}});
    facts.set_channels("C", ChannelRanges{{{0.5, 0.75}, {0.5, 0.75}, {0.5, 0.75}, {0, 1}}});
    auto bounds = ranges(graph, facts);
    auto terms = sum_terms(graph, graph.output.rgb);
    EXPECT_TRUE(order_sum(terms, bounds, {true, true, true, false}).saturation_free);
    EXPECT_FALSE(order_sum(terms, bounds).saturation_free);
}

TEST(OrderSum, TrivialSums) {
    std::vector<ChannelRanges> bounds{same({0, 1}), same({0, 2})};
    SumOrder empty = order_sum({}, bounds);
    EXPECT_TRUE(empty.saturation_free);
    EXPECT_TRUE(empty.terms.empty());
    std::vector<SignedTerm> one{{1, false}};
    SumOrder single = order_sum(one, bounds);
    EXPECT_TRUE(single.saturation_free); // nothing before the whole
    EXPECT_TRUE(single.result_may_saturate);
    EXPECT_EQ(single.safe_partial_sums, 0u);
}

// Thirteen terms: six P and six N in [½, 33/64] (P added, N subtracted) and S = ¼. As
// written, P0 + P1 saturates at once; the safe orders weave S and the P, N pairs so that every
// partial sum stays near ¼ or ¾. The search must find one among 13! orders.
TEST(OrderSum, SearchesLongSumsExhaustively) {
    Graph graph;
    std::vector<SignedTerm> terms;
    RangeFacts facts;
    for (int i = 0; i < 6; ++i) {
        std::string name = "P" + std::to_string(i);
        facts.set(name, Interval{0.5, 0.515625});
        terms.push_back({graph.texture(name), false});
    }
    for (int i = 0; i < 6; ++i) {
        std::string name = "N" + std::to_string(i);
        facts.set(name, Interval{0.5, 0.515625});
        terms.push_back({graph.texture(name), true});
    }
    facts.set("S", Interval{0.25, 0.25});
    terms.push_back({graph.texture("S"), false});
    auto bounds = ranges(graph, facts);
    EXPECT_TRUE(may_saturate(bounds[0][0] + bounds[1][0]));
    SumOrder order = order_sum(terms, bounds);
    ASSERT_TRUE(order.saturation_free);
    EXPECT_EQ(order.safe_partial_sums, 12u);
    for (std::size_t k = 0; k + 1 < order.partial_sums.size(); ++k) EXPECT_FALSE(may_saturate(order.partial_sums[k]));
    // The first safe order in the search: P0, S, then N, P pairs.
    EXPECT_EQ(order.terms[0], terms[0]);
    EXPECT_EQ(order.terms[1], terms[12]);
    EXPECT_EQ(order.terms[2], terms[6]);
    EXPECT_EQ(order.terms[3], terms[1]);
    // The whole sum: ¼ + 6·[½, 33/64] − 6·[½, 33/64] = [5/32, 11/32], in any order.
    EXPECT_EQ(order.partial_sums.back(), same({0.15625, 0.34375}));
    EXPECT_FALSE(order.result_may_saturate);
}

TEST(OrderSum, LongerSumsUseTheGreedyOrder) {
    // 31 terms, beyond the exhaustive search: 15 P = ½ added, 14 N = ½ subtracted, and two W
    // in [0, 2]. Greedily, P, P, N, P, N, … stays within [0,1]; after 29 terms the partial sum
    // is ½ and W cannot come in without saturating.
    Graph graph;
    std::vector<SignedTerm> terms;
    RangeFacts facts;
    facts.set("P", Interval{0.5, 0.5}).set("N", Interval{0.5, 0.5}).set("W", Interval{0, 2});
    NodeId p = graph.texture("P"), n = graph.texture("N"), w = graph.texture("W");
    for (int i = 0; i < 15; ++i) terms.push_back({p, false});
    for (int i = 0; i < 14; ++i) terms.push_back({n, true});
    terms.push_back({w, false});
    terms.push_back({w, false});
    ASSERT_GT(terms.size(), max_exhaustive_sum_terms);
    auto bounds = ranges(graph, facts);
    SumOrder order = order_sum(terms, bounds);
    EXPECT_FALSE(order.saturation_free);
    EXPECT_EQ(order.safe_partial_sums, 29u);
    ASSERT_EQ(order.terms.size(), 31u);
    EXPECT_EQ(order.terms[0], (SignedTerm{p, false}));
    EXPECT_EQ(order.terms[1], (SignedTerm{p, false}));
    EXPECT_EQ(order.terms[2], (SignedTerm{n, true}));
    EXPECT_EQ(order.terms[28], (SignedTerm{n, true}));
    EXPECT_EQ(order.terms[29], (SignedTerm{w, false}));
    EXPECT_EQ(order.partial_sums[28], same({0.5, 0.5}));
    EXPECT_EQ(order.partial_sums[29], same({0.5, 2.5}));
}

} // namespace
} // namespace passplan::compiler
