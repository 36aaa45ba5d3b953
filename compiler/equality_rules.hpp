#pragma once
// Equality saturation: the rules that grow an e-graph (compiler/egraph.hpp) with the other
// ways of writing each value, and the loop that applies them within limits.
//
// Every rule is exact in real arithmetic, for every input: both sides have the same real
// RGBA value, so any form extracted computes the expression exactly (rounding and clamping
// are the plan's error, measured and bounded as for any plan). The scheduler already
// flattens sums and products and tries every split of their terms, and lerp as a sum of
// products, so the rules add what it cannot see: distribution and factoring, lerp from
// its sum of products, complements, subtraction reversed through complements and the
// identities that those leave (x·1, x + 0, …, constants folded). Factoring also reaches
// across one level of a sum, (p + a·b) + a·c, the only association made here.

#include "compiler/egraph.hpp"

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace passplan::compiler {

struct EqualityRule {
    std::string_view name;    // "distribute"
    std::string_view rewrite; // "a·(b + c) = a·b + a·c"
    // The classes equal to the node of class `of` that the rule finds, added to the e-graph.
    void (*apply)(EGraph& egraph, ClassId of, const ir::Node& node, std::vector<ClassId>& equal);
};

std::span<const EqualityRule> equality_rules();

struct SaturationLimits {
    std::size_t max_nodes = 1000; // stop growing past this many e-nodes
    int max_rounds = 8;           // applications of every rule to every node
};

struct SaturationLog {
    int rounds = 0;
    bool saturated = false; // no rule added anything new: every form the rules reach is in
    std::size_t nodes = 0, classes = 0;
    std::vector<std::size_t> fired; // per rule, how many equalities it found new
};

// Applies the rules until nothing changes or a limit is reached; rebuilds after each round.
SaturationLog saturate(EGraph& egraph, const SaturationLimits& limits = {});

} // namespace passplan::compiler
