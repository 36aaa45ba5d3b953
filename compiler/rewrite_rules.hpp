#pragma once
// The simplifier's rewrite rules, as a table: each rule has a name, the rewrite it performs
// written out (`x·1 → x`), and a function that either returns the node a matching node
// becomes or nothing. Every rule preserves the exact real value of all four channels, so a
// rule may only fire when it holds for every input, with no facts about ranges.
//
// Rules see a candidate node whose operands are already simplified, and build what they
// return through the Rewriter, so results are simplified too (the rules run to a fixed point
// bottom-up). To add a rule: write its function in rewrite_rules.cpp, add a row to the
// table, and add a test to tests/compiler/simplify_test.cpp named after it.

#include "compiler/ir.hpp"

#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace passplan::compiler {

class Rewriter;

struct RewriteRule {
    std::string_view name;    // "multiply-by-one"
    std::string_view rewrite; // "x·1 → x"
    std::optional<ir::NodeId> (*apply)(Rewriter& rewriter, const ir::Node& node);
};

// Every rule, in the order they are tried.
std::span<const RewriteRule> rewrite_rules();

// The exact value of `op` on constant operands (channel by channel, in double arithmetic).
ir::Vec4 fold_constant(const ir::Node& node, const std::array<ir::Vec4, 3>& operands);

// Builds simplified nodes into `graph`; each node made is first offered to every rule.
class Rewriter {
public:
    // `applied` (optional) receives the name of each rule that fires, in order.
    Rewriter(ir::Graph& graph, std::vector<std::string_view>* applied) : graph_(graph), applied_(applied) {}

    // The source location given to the nodes made from now on.
    void set_location(std::optional<SourceLocation> where) { where_ = where; }

    // `node` (operands in this graph), simplified: the rules are applied until none matches.
    ir::NodeId make(ir::Node node);

    ir::NodeId constant(const ir::Vec4& value);
    ir::NodeId binary(ir::Op op, ir::NodeId a, ir::NodeId b);
    ir::NodeId lerp(ir::NodeId a, ir::NodeId b, ir::NodeId t);
    ir::NodeId swizzle(ir::NodeId a, std::array<std::uint8_t, 4> pattern);

    const ir::Node& operator[](ir::NodeId id) const { return graph_[id]; }
    // Whether `id` is a constant with `value` in every channel.
    bool is_constant(ir::NodeId id, double value) const;

    bool changed() const { return changed_; }

private:
    ir::Graph& graph_;
    std::vector<std::string_view>* applied_;
    std::optional<SourceLocation> where_;
    std::unordered_map<ir::Node, ir::NodeId, ir::NodeHash> made_;
    bool changed_ = false;
};

} // namespace passplan::compiler
