#pragma once
// The canonical text of an IR node, in the language's own fully parenthesised syntax
// (`((A * B) + (C * D))`), for listings, plan descriptions and diagnostics. Every binary
// operation is parenthesised, so the text never depends on precedence.
//
// Spelling: Subtract(0, x) prints as a negation `(-x)`; a constant with four equal channels
// prints as a number (`0.5`); one whose channels are all k/255 as `#rrggbb` (alpha 1) or
// `#rrggbbaa`; others as `rgb(...)` (alpha 1) or `rgba(...)`. Numbers are the shortest
// decimal that reads back as the same double. A swizzle prints with one letter when all four
// channels are the same, with three when it keeps alpha, else four; its operand is
// parenthesised unless it is a name or a call. The operands of +, ·, min, max and dot3 print
// in the order of their texts (`(4 * A)`, `((A * B) + (C * D))`), so equal graphs print
// alike however they were built. A shared subexpression is printed at every use, so a
// node's text, which doubles with every level of sharing, is cut after 2,000 bytes with "…".
//
// A constant channel outside [0,1], or a negative number, has no literal in the language: it
// prints as the same notation with the value written out (`rgba(2, -1, 0, 1)`, `(-0.5)`).

#include "compiler/ir.hpp"

#include <functional>
#include <string>
#include <vector>

namespace passplan::ir {

std::string print_node(const Graph& graph, NodeId node);

// Spells a texture's name as a text should show it (assembly's t0, t1, … for temporaries).
using TextureNamer = std::function<std::string(const std::string& name)>;

// print_node with every texture spelt by `namer`. Operands keep the order of their texts
// under the graph's own names, so renaming changes the names and nothing else.
std::string print_node(const Graph& graph, NodeId node, const TextureNamer& namer);

// Prints nodes of one graph again and again (a plan's every pass): the canonical texts that
// order commutative operands are worked out once for the nodes the graph has, and each
// text costs at most its 2,000 bytes, however large the tree below it.
class NodePrinter {
public:
    explicit NodePrinter(const Graph& graph);

    // print_node(graph, node), or print_node(graph, node, *namer). Nodes added to the graph
    // since the last call are taken in.
    std::string print(NodeId node, const TextureNamer* namer = nullptr);

private:
    const Graph& graph_;
    std::vector<bool> known_;           // whose canonical text is worked out
    std::vector<std::string> canonical_; // cut, as print_node(graph, id) gives them

    void take_in(NodeId node);
};

// The program the graph computes: `out = X;` when colour and alpha are one node, else
// `out.rgb = X; out.a = Y;`. It is never cut: where the outputs' texts would reach 64 KiB,
// every operation used more than once is written once, as `let v0 = …; `, and the program
// stays as long as the graph is large.
std::string print_output(const Graph& graph);

// The graph node by node, for tests and `--verbose` logs: one line per node in id order,
// `%2 = multiply %0 %1`, `%0 = texture A`, `%3 = constant 0.5`, `%4 = swizzle %0 .a`, then
// `output %rgb %alpha`.
std::string print_graph(const Graph& graph);

// A constant as print_node writes it.
std::string print_constant(const Vec4& value);

} // namespace passplan::ir
