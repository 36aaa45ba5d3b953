#pragma once
// simplify: rewrites the IR into a simpler graph with exactly the same real value.
//
// Why: what the user writes (`A·1 + 0`, `B·(1 − t) + A·t`, `lerp(A, B, 0)`, `C.rgba`) should
// not cost combiner stages or passes, and later passes match canonical shapes (a lerp is one
// INTERPOLATE) instead of every way of spelling them. Every rule (compiler/rewrite_rules.hpp,
// a table) holds for all inputs, so no rounding or clamping is assumed: the result computes
// the same exact real RGBA at every node that survives, and the same output.
//
// The rules are applied bottom-up as each node is rebuilt, and the whole graph is rebuilt
// until no rule fires (a fixed point). The result holds only nodes the output reaches; a
// node keeps the source location of the node it came from, so diagnostics still point at
// the user's text.

#include "compiler/ir.hpp"

#include <string_view>
#include <vector>

namespace passplan::compiler {

struct SimplifyLog {
    std::vector<std::string_view> rules_applied; // rule names, in the order they fired
    int rounds = 0;                              // graph rebuilds until nothing changed
};

ir::Graph simplify(const ir::Graph& graph, SimplifyLog* log = nullptr);

// The same graph with only the nodes the output reaches, renumbered in order.
ir::Graph without_dead_nodes(const ir::Graph& graph);

} // namespace passplan::compiler
