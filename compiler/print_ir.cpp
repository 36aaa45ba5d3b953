#include "compiler/print_ir.hpp"

#include <charconv>
#include <cmath>

namespace passplan::ir {

namespace {

std::string number_text(double value) {
    char buffer[400];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, value + 0.0, std::chars_format::fixed);
    return std::string(buffer, result.ptr);
}

// k when value is exactly the double nearest k/255 for an integer k in [0, 255].
std::optional<int> byte_of(double value) {
    double scaled = std::round(value * 255.0);
    if (scaled < 0 || scaled > 255 || scaled / 255.0 != value) return std::nullopt;
    return int(scaled);
}

std::string swizzle_letters(const std::array<std::uint8_t, 4>& pattern) {
    static constexpr char letters[] = "rgba";
    std::string text;
    if (pattern[0] == pattern[1] && pattern[1] == pattern[2] && pattern[2] == pattern[3]) {
        text += letters[pattern[0]];
    } else {
        int count = pattern[3] == 3 ? 3 : 4;
        for (int i = 0; i < count; ++i) text += letters[pattern[std::size_t(i)]];
    }
    return text;
}

// `text` holds the operands' texts as shown, `canonical` the same under the graph's own names,
// which decide the order of commutative operands.
std::string node_text(const Graph& graph, const Node& node, const std::vector<std::string>& canonical,
                      const std::vector<std::string>& text, const TextureNamer* namer) {
    // Commutative operands print in text order, so the text does not depend on node ids
    // (that is, on the order in which the graph was built).
    bool swap = is_commutative(node.op) && canonical[node.operands[1]] < canonical[node.operands[0]];
    auto operand = [&](int i) -> const std::string& {
        if (swap && i < 2) i = 1 - i;
        return text[node.operands[std::size_t(i)]];
    };
    switch (node.op) {
    case Op::Texture: return namer ? (*namer)(node.name) : node.name;
    case Op::PrimaryColor: return "color";
    case Op::Constant: return print_constant(node.value);
    case Op::Add: return "(" + operand(0) + " + " + operand(1) + ")";
    case Op::Subtract: {
        const Node& left = graph[node.operands[0]];
        if (left.op == Op::Constant && left.value == Vec4{0, 0, 0, 0}) return "(-" + operand(1) + ")";
        return "(" + operand(0) + " - " + operand(1) + ")";
    }
    case Op::Multiply: return "(" + operand(0) + " * " + operand(1) + ")";
    case Op::Lerp: return "lerp(" + operand(0) + ", " + operand(1) + ", " + operand(2) + ")";
    case Op::Dot3: return "dot3(" + operand(0) + ", " + operand(1) + ")";
    case Op::Min: return "min(" + operand(0) + ", " + operand(1) + ")";
    case Op::Max: return "max(" + operand(0) + ", " + operand(1) + ")";
    case Op::Swizzle: {
        Op inner = graph[node.operands[0]].op;
        bool bare = inner == Op::Texture || inner == Op::PrimaryColor || inner == Op::Lerp || inner == Op::Dot3 ||
                    inner == Op::Min || inner == Op::Max;
        const std::string& base = operand(0);
        // Binary operations already carry their parentheses; a negation too.
        bool parenthesised = !base.empty() && base.front() == '(';
        return (bare || parenthesised ? base : "(" + base + ")") + "." + swizzle_letters(node.pattern);
    }
    }
    return "?";
}

} // namespace

std::string print_constant(const Vec4& value) {
    if (value[0] == value[1] && value[1] == value[2] && value[2] == value[3]) {
        std::string text = number_text(value[0]);
        return value[0] < 0 ? "(" + text + ")" : text;
    }
    std::array<std::optional<int>, 4> bytes{byte_of(value[0]), byte_of(value[1]), byte_of(value[2]),
                                            byte_of(value[3])};
    if (bytes[0] && bytes[1] && bytes[2] && bytes[3]) {
        static constexpr char digits[] = "0123456789abcdef";
        std::string text = "#";
        int count = *bytes[3] == 255 ? 3 : 4;
        for (int i = 0; i < count; ++i) {
            text += digits[*bytes[std::size_t(i)] >> 4];
            text += digits[*bytes[std::size_t(i)] & 15];
        }
        return text;
    }
    bool opaque = value[3] == 1.0;
    std::string text = opaque ? "rgb(" : "rgba(";
    for (int i = 0; i < (opaque ? 3 : 4); ++i) text += (i ? ", " : "") + number_text(value[std::size_t(i)]);
    return text + ")";
}

namespace {

std::string print_node_with(const Graph& graph, NodeId node, const TextureNamer* namer) {
    // Ids are topological, so every operand's text exists before its user's.
    std::vector<std::string> canonical(node + 1), named(namer ? node + 1 : 0);
    std::vector<bool> needed(node + 1, false);
    needed[node] = true;
    for (NodeId id = node + 1; id-- > 0;) {
        if (!needed[id]) continue;
        for (int k = 0; k < arity(graph[id].op); ++k) needed[graph[id].operands[std::size_t(k)]] = true;
    }
    for (NodeId id = 0; id <= node; ++id) {
        if (!needed[id]) continue;
        canonical[id] = node_text(graph, graph[id], canonical, canonical, nullptr);
        if (namer) named[id] = node_text(graph, graph[id], canonical, named, namer);
    }
    return namer ? named[node] : canonical[node];
}

} // namespace

std::string print_node(const Graph& graph, NodeId node) { return print_node_with(graph, node, nullptr); }

std::string print_node(const Graph& graph, NodeId node, const TextureNamer& namer) {
    return print_node_with(graph, node, &namer);
}

std::string print_graph(const Graph& graph) {
    std::string text;
    for (NodeId id = 0; id < graph.size(); ++id) {
        const Node& node = graph[id];
        text += "%" + std::to_string(id) + " = " + op_name(node.op);
        if (node.op == Op::Texture) text += " " + node.name;
        if (node.op == Op::Constant) text += " " + print_constant(node.value);
        for (int k = 0; k < arity(node.op); ++k) text += " %" + std::to_string(node.operands[std::size_t(k)]);
        if (node.op == Op::Swizzle) text += " ." + swizzle_letters(node.pattern);
        text += "\n";
    }
    if (graph.size() > 0)
        text += "output %" + std::to_string(graph.output.rgb) + " %" + std::to_string(graph.output.alpha) + "\n";
    return text;
}

std::string print_output(const Graph& graph) {
    if (graph.output.rgb == graph.output.alpha) return "out = " + print_node(graph, graph.output.rgb) + ";";
    return "out.rgb = " + print_node(graph, graph.output.rgb) + "; out.a = " + print_node(graph, graph.output.alpha) +
           ";";
}

} // namespace passplan::ir
