#pragma once
// The compiler's intermediate representation: a DAG of RGBA-valued nodes with hash-consing,
// so identical subexpressions are one node.
//
// Every node denotes an exact real RGBA vector (no clamping, no rounding): an 8-bit texel
// k means k/255, and only the final output is clamped to [0,1], once. Whatever the
// pipeline does beside that (rounding after each unit, clamping intermediates) is error.
// Node ids are topological: a node's operands always have smaller ids.

#include "support/diagnostic.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

namespace passplan::ir {

using NodeId = std::uint32_t;
using Vec4 = std::array<double, 4>;

enum class Op : std::uint8_t {
    Texture,      // texel of the input texture `name`, k/255 per channel
    PrimaryColor, // the interpolated vertex colour (`color`)
    Constant,     // the real vector `value`, exactly (an 8-bit unit rounds it: that is error)
    Add,          // a + b
    Subtract,     // a − b
    Multiply,     // a · b, channel by channel
    Lerp,         // a·(1 − t) + b·t, channel by channel (operands a, b, t)
    Dot3,         // 4·Σ over r,g,b of (a − ½)(b − ½), the same value in all four channels
    Min,          // min(a, b), channel by channel
    Max,          // max(a, b), channel by channel
    Swizzle,      // channel i is channel pattern[i] of a (0 = r, 1 = g, 2 = b, 3 = a)
};

// Number of operands of each op.
int arity(Op op);
// Add, Multiply, Min and Max: operand order does not change the value.
bool is_commutative(Op op);
const char* op_name(Op op);

struct Node {
    Op op = Op::Constant;
    std::array<NodeId, 3> operands{0, 0, 0}; // the first arity(op) are used
    Vec4 value{0, 0, 0, 0};                  // Constant only
    std::string name;                        // Texture only
    std::array<std::uint8_t, 4> pattern{0, 1, 2, 3}; // Swizzle only

    friend bool operator==(const Node&, const Node&) = default;
};

// The nodes of a constant, a binary operation and a lerp, as every builder of nodes (the
// graph's, the rewriter's, the e-graph's) adds them.
Node constant_node(const Vec4& value);
Node binary_node(Op op, NodeId a, NodeId b);
Node lerp_node(NodeId a, NodeId b, NodeId t);

struct NodeHash {
    std::size_t operator()(const Node& node) const;
};

// The colour of the result is the r, g, b of `rgb`; its alpha is the a of `alpha`. They are
// the same node when the program writes `out = expr`.
struct Output {
    NodeId rgb = 0;
    NodeId alpha = 0;

    friend bool operator==(const Output&, const Output&) = default;
};

class Graph {
public:
    // Adds `node` unless an identical one exists (commutative operands are put in id order
    // first) and returns its id. `where` records the source of the node's first occurrence.
    NodeId add(Node node, std::optional<SourceLocation> where = std::nullopt);

    NodeId texture(const std::string& name, std::optional<SourceLocation> where = std::nullopt);
    NodeId primary_color(std::optional<SourceLocation> where = std::nullopt);
    NodeId constant(Vec4 value, std::optional<SourceLocation> where = std::nullopt);
    NodeId constant(double value, std::optional<SourceLocation> where = std::nullopt) {
        return constant(Vec4{value, value, value, value}, where);
    }
    NodeId binary(Op op, NodeId a, NodeId b, std::optional<SourceLocation> where = std::nullopt);
    NodeId lerp(NodeId a, NodeId b, NodeId t, std::optional<SourceLocation> where = std::nullopt);
    NodeId swizzle(NodeId a, std::array<std::uint8_t, 4> pattern,
                   std::optional<SourceLocation> where = std::nullopt);

    const Node& operator[](NodeId id) const { return nodes_[id]; }
    std::size_t size() const { return nodes_.size(); }
    std::optional<SourceLocation> location(NodeId id) const { return locations_[id]; }

    Output output;
    // The program text and its name ("<expr>" or a file), so that later passes can point a
    // caret at a node's source.
    std::string source_name;
    std::string source_text;
    // Inputs the plan binds as RGB textures (set before planning for classic-mode targets:
    // inputs whose alpha no output reads). In classic modes such a unit passes the previous
    // alpha through, whatever its function.
    std::set<std::string> rgb_inputs;

private:
    std::vector<Node> nodes_;
    std::vector<std::optional<SourceLocation>> locations_;
    std::unordered_map<Node, NodeId, NodeHash> index_;
};

// The node ids reachable from the output, in topological order.
std::vector<NodeId> live_nodes(const Graph& graph);

// The node ids reachable from `node`, itself included, in topological order.
std::vector<NodeId> nodes_below(const Graph& graph, NodeId node);

// The input textures the outputs read only the red, green or blue of: no path from
// output.alpha, nor through a swizzle or DOT3 from output.rgb, reads their alpha.
std::set<std::string> inputs_without_alpha_reads(const Graph& graph);

// A diagnostic pointing at a node's source (or at the whole program when it has none).
[[noreturn]] void fail_at(const Graph& graph, NodeId node, const std::string& message);

} // namespace passplan::ir
