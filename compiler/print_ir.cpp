#include "compiler/print_ir.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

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

// Longer node texts are cut, so that a deeply shared graph (let t1 = t0·t0; …), whose text
// doubles with every level, prints in linear time and space.
constexpr std::size_t max_node_text = 2000;
const std::string cut_mark = "…";

void cut(std::string& text) {
    if (text.size() <= max_node_text) return;
    std::size_t end = max_node_text;
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end; // whole UTF-8 characters
    text.resize(end);
    text += cut_mark;
}

// Texts of every node `roots` need; with `limit`, a text longer than max_node_text is cut.
struct NodeTexts {
    std::vector<std::string> canonical, shown;
};

NodeTexts node_texts(const Graph& graph, const std::vector<NodeId>& roots, const TextureNamer* namer, bool limit) {
    NodeId top = 0;
    for (NodeId root : roots) top = std::max(top, root);
    std::vector<bool> needed(top + 1, false);
    for (NodeId root : roots) needed[root] = true;
    for (NodeId id = top + 1; id-- > 0;) {
        if (!needed[id]) continue;
        for (int k = 0; k < arity(graph[id].op); ++k) needed[graph[id].operands[std::size_t(k)]] = true;
    }
    NodeTexts texts;
    texts.canonical.resize(top + 1);
    if (namer) texts.shown.resize(top + 1);
    // Ids are topological, so every operand's text exists before its user's.
    for (NodeId id = 0; id <= top; ++id) {
        if (!needed[id]) continue;
        texts.canonical[id] = node_text(graph, graph[id], texts.canonical, texts.canonical, nullptr);
        if (namer) texts.shown[id] = node_text(graph, graph[id], texts.canonical, texts.shown, namer);
        if (limit) {
            cut(texts.canonical[id]);
            if (namer) cut(texts.shown[id]);
        }
    }
    if (!namer) texts.shown = std::move(texts.canonical);
    return texts;
}

std::string print_node_with(const Graph& graph, NodeId node, const TextureNamer* namer) {
    return node_texts(graph, {node}, namer, true).shown[node];
}

// The length of a node's text printed as a tree, saturating at `cap`.
std::vector<std::size_t> tree_lengths(const Graph& graph, NodeId top, std::size_t cap) {
    std::vector<std::size_t> length(top + 1, 0);
    for (NodeId id = 0; id <= top; ++id) {
        std::size_t total = 8; // operator, brackets, a short leaf
        const Node& n = graph[id];
        if (n.op == Op::Texture) total += n.name.size();
        for (int k = 0; k < arity(n.op); ++k) total += length[n.operands[std::size_t(k)]];
        length[id] = std::min(total, cap);
    }
    return length;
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
    const NodeId rgb = graph.output.rgb, alpha = graph.output.alpha;
    const NodeId top = std::max(rgb, alpha);
    auto outputs = [&](const std::vector<std::string>& text) {
        if (rgb == alpha) return "out = " + text[rgb] + ";";
        return "out.rgb = " + text[rgb] + "; out.a = " + text[alpha] + ";";
    };
    constexpr std::size_t max_tree_text = std::size_t(1) << 16;
    const std::vector<std::size_t> length = tree_lengths(graph, top, max_tree_text);
    if (length[rgb] < max_tree_text && length[alpha] < max_tree_text)
        return outputs(node_texts(graph, {rgb, alpha}, nullptr, false).shown);

    // A text too long to print as a tree: every operation used more than once is written
    // once, as a let named v0, v1, … (skipping the names of textures).
    std::vector<int> uses(top + 1, 0);
    std::vector<bool> reached(top + 1, false);
    reached[rgb] = reached[alpha] = true;
    std::set<std::string> taken;
    for (NodeId id = top + 1; id-- > 0;) {
        if (!reached[id]) continue;
        if (graph[id].op == Op::Texture) taken.insert(graph[id].name);
        for (int k = 0; k < arity(graph[id].op); ++k) {
            NodeId operand = graph[id].operands[std::size_t(k)];
            reached[operand] = true;
            ++uses[operand];
        }
    }
    std::vector<std::string> text(top + 1);
    std::string lets;
    int next = 0;
    for (NodeId id = 0; id <= top; ++id) {
        if (!reached[id]) continue;
        text[id] = node_text(graph, graph[id], text, text, nullptr);
        if (uses[id] < 2 || arity(graph[id].op) == 0) continue;
        std::string name;
        do name = "v" + std::to_string(next++);
        while (taken.count(name));
        lets += "let " + name + " = " + text[id] + "; ";
        text[id] = std::move(name);
    }
    return lets + outputs(text);
}

} // namespace passplan::ir
