#include "compiler/ir.hpp"

#include <algorithm>
#include <bit>
#include <functional>
#include <initializer_list>

namespace passplan::ir {

int arity(Op op) {
    switch (op) {
    case Op::Texture:
    case Op::PrimaryColor:
    case Op::Constant: return 0;
    case Op::Swizzle: return 1;
    case Op::Lerp: return 3;
    default: return 2;
    }
}

bool is_commutative(Op op) {
    return op == Op::Add || op == Op::Multiply || op == Op::Min || op == Op::Max || op == Op::Dot3;
}

const char* op_name(Op op) {
    switch (op) {
    case Op::Texture: return "texture";
    case Op::PrimaryColor: return "color";
    case Op::Constant: return "constant";
    case Op::Add: return "add";
    case Op::Subtract: return "subtract";
    case Op::Multiply: return "multiply";
    case Op::Lerp: return "lerp";
    case Op::Dot3: return "dot3";
    case Op::Min: return "min";
    case Op::Max: return "max";
    case Op::Swizzle: return "swizzle";
    }
    return "?";
}

static void mix(std::size_t& seed, std::size_t value) {
    seed ^= value + 0x9e3779b97f4a7c15ull + (seed << 6) + (seed >> 2);
}

std::size_t NodeHash::operator()(const Node& node) const {
    std::size_t seed = std::size_t(node.op);
    for (NodeId operand : node.operands) mix(seed, operand);
    // +0.0 and −0.0 compare equal, so they must hash alike.
    for (double channel : node.value) mix(seed, std::bit_cast<std::uint64_t>(channel + 0.0));
    mix(seed, std::hash<std::string>{}(node.name));
    for (auto channel : node.pattern) mix(seed, channel);
    return seed;
}

NodeId Graph::add(Node node, std::optional<SourceLocation> where) {
    int count = arity(node.op);
    for (int i = count; i < 3; ++i) node.operands[std::size_t(i)] = 0;
    if (is_commutative(node.op) && node.operands[0] > node.operands[1])
        std::swap(node.operands[0], node.operands[1]);
    if (node.op != Op::Constant) node.value = Vec4{0, 0, 0, 0};
    if (node.op != Op::Texture) node.name.clear();
    if (node.op != Op::Swizzle) node.pattern = {0, 1, 2, 3};
    for (double& channel : node.value) channel += 0.0; // −0 → +0

    auto found = index_.find(node);
    if (found != index_.end()) {
        if (!locations_[found->second] && where) locations_[found->second] = where;
        return found->second;
    }
    NodeId id = NodeId(nodes_.size());
    index_.emplace(node, id);
    nodes_.push_back(std::move(node));
    locations_.push_back(where);
    return id;
}

NodeId Graph::texture(const std::string& name, std::optional<SourceLocation> where) {
    Node node;
    node.op = Op::Texture;
    node.name = name;
    return add(std::move(node), where);
}

NodeId Graph::primary_color(std::optional<SourceLocation> where) {
    Node node;
    node.op = Op::PrimaryColor;
    return add(std::move(node), where);
}

Node constant_node(const Vec4& value) {
    Node node;
    node.op = Op::Constant;
    node.value = value;
    return node;
}

Node binary_node(Op op, NodeId a, NodeId b) {
    Node node;
    node.op = op;
    node.operands = {a, b, 0};
    return node;
}

Node lerp_node(NodeId a, NodeId b, NodeId t) {
    Node node;
    node.op = Op::Lerp;
    node.operands = {a, b, t};
    return node;
}

NodeId Graph::constant(Vec4 value, std::optional<SourceLocation> where) { return add(constant_node(value), where); }

NodeId Graph::binary(Op op, NodeId a, NodeId b, std::optional<SourceLocation> where) {
    return add(binary_node(op, a, b), where);
}

NodeId Graph::lerp(NodeId a, NodeId b, NodeId t, std::optional<SourceLocation> where) {
    return add(lerp_node(a, b, t), where);
}

NodeId Graph::swizzle(NodeId a, std::array<std::uint8_t, 4> pattern, std::optional<SourceLocation> where) {
    Node node;
    node.op = Op::Swizzle;
    node.operands = {a, 0, 0};
    node.pattern = pattern;
    return add(std::move(node), where);
}

namespace {

// A walk from the roots, then the ids in order (ids are topological): its cost is what is
// reachable, not the graph's size — the scheduler asks this of small nodes of a large graph.
std::vector<NodeId> reachable_from(const Graph& graph, std::initializer_list<NodeId> roots) {
    NodeId top = 0;
    for (NodeId root : roots) top = std::max(top, root);
    std::vector<bool> seen(std::size_t(top) + 1, false);
    std::vector<NodeId> order, pending(roots);
    while (!pending.empty()) {
        NodeId id = pending.back();
        pending.pop_back();
        if (seen[id]) continue;
        seen[id] = true;
        order.push_back(id);
        const Node& node = graph[id];
        for (int k = 0; k < arity(node.op); ++k) pending.push_back(node.operands[std::size_t(k)]);
    }
    std::sort(order.begin(), order.end());
    return order;
}

} // namespace

std::vector<NodeId> live_nodes(const Graph& graph) {
    if (graph.size() == 0) return {};
    return reachable_from(graph, {graph.output.rgb, graph.output.alpha});
}

std::vector<NodeId> nodes_below(const Graph& graph, NodeId node) { return reachable_from(graph, {node}); }

std::set<std::string> inputs_without_alpha_reads(const Graph& graph) {
    std::set<std::string> inputs, alpha_read;
    if (graph.size() == 0) return inputs;
    // The channels of each node some output needs, as bits r = 1, g = 2, b = 4, a = 8, swept
    // from the last node down: operands are added before the nodes that use them.
    std::vector<std::uint8_t> needed(graph.size(), 0);
    needed[graph.output.rgb] |= 0x7;
    needed[graph.output.alpha] |= 0x8;
    for (NodeId id = NodeId(graph.size()); id-- > 0;) {
        const Node& node = graph[id];
        const std::uint8_t mask = needed[id];
        if (node.op == Op::Texture && mask != 0) {
            inputs.insert(node.name);
            if (mask & 0x8) alpha_read.insert(node.name);
        }
        if (mask == 0) continue;
        for (int k = 0; k < arity(node.op); ++k) {
            std::uint8_t operand = mask;
            if (node.op == Op::Dot3) operand = 0x7;
            if (node.op == Op::Swizzle) {
                operand = 0;
                for (int c = 0; c < 4; ++c)
                    if (mask & (1u << c)) operand |= std::uint8_t(1u << node.pattern[std::size_t(c)]);
            }
            needed[node.operands[std::size_t(k)]] |= operand;
        }
    }
    for (const auto& name : alpha_read) inputs.erase(name);
    return inputs;
}

void fail_at(const Graph& graph, NodeId node, const std::string& message) {
    auto where = graph.location(node);
    if (!where) throw InputError(Diagnostic{graph.source_name, std::nullopt, message, ""});
    throw InputError(make_diagnostic(graph.source_name, graph.source_text, *where, message));
}

} // namespace passplan::ir
