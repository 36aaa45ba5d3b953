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

// Appends a node's text to `out`, each operand by `operand(i, out)`; `swap` puts the first
// two operands of a commutative op the other way round.
template <class WriteOperand>
void write_node(const Graph& graph, const Node& node, bool swap, const TextureNamer* namer, WriteOperand&& operand,
                std::string& out) {
    auto write = [&](int i) { operand(swap && i < 2 ? 1 - i : i, out); };
    auto call = [&](const char* name, int count) {
        out += name;
        out += '(';
        for (int i = 0; i < count; ++i) {
            if (i) out += ", ";
            write(i);
        }
        out += ')';
    };
    auto infix = [&](const char* op) {
        out += '(';
        write(0);
        out += op;
        write(1);
        out += ')';
    };
    switch (node.op) {
    case Op::Texture: out += namer ? (*namer)(node.name) : node.name; return;
    case Op::PrimaryColor: out += "color"; return;
    case Op::Constant: out += print_constant(node.value); return;
    case Op::Add: infix(" + "); return;
    case Op::Subtract: {
        const Node& left = graph[node.operands[0]];
        if (left.op == Op::Constant && left.value == Vec4{0, 0, 0, 0}) {
            out += "(-";
            write(1);
            out += ')';
            return;
        }
        infix(" - ");
        return;
    }
    case Op::Multiply: infix(" * "); return;
    case Op::Lerp: call("lerp", 3); return;
    case Op::Dot3: call("dot3", 2); return;
    case Op::Min: call("min", 2); return;
    case Op::Max: call("max", 2); return;
    case Op::Swizzle: {
        Op inner = graph[node.operands[0]].op;
        bool bare = inner == Op::Texture || inner == Op::PrimaryColor || inner == Op::Lerp || inner == Op::Dot3 ||
                    inner == Op::Min || inner == Op::Max;
        const std::size_t start = out.size();
        operand(0, out);
        // Binary operations already carry their parentheses; a negation too.
        bool parenthesised = out.size() > start && out[start] == '(';
        if (!bare && !parenthesised) {
            out.insert(start, 1, '(');
            out += ')';
        }
        out += '.';
        out += swizzle_letters(node.pattern);
        return;
    }
    }
    out += '?';
}

// Commutative operands print in the order of their canonical texts (under the graph's own
// names), so the text does not depend on node ids (that is, on the order the graph was built).
bool swapped(const Node& node, const std::vector<std::string>& canonical) {
    return is_commutative(node.op) && canonical[node.operands[1]] < canonical[node.operands[0]];
}

// `text` holds the operands' texts as shown, `canonical` the same under the graph's own names.
std::string node_text(const Graph& graph, const Node& node, const std::vector<std::string>& canonical,
                      const std::vector<std::string>& text, const TextureNamer* namer) {
    std::string out;
    write_node(graph, node, swapped(node, canonical), namer,
               [&](int i, std::string& to) { to += text[node.operands[std::size_t(i)]]; }, out);
    return out;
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

// The uncut texts of every node `roots` need.
std::vector<std::string> node_texts(const Graph& graph, const std::vector<NodeId>& roots) {
    NodeId top = 0;
    for (NodeId root : roots) top = std::max(top, root);
    std::vector<bool> needed(top + 1, false);
    for (NodeId root : roots) needed[root] = true;
    for (NodeId id = top + 1; id-- > 0;) {
        if (!needed[id]) continue;
        for (int k = 0; k < arity(graph[id].op); ++k) needed[graph[id].operands[std::size_t(k)]] = true;
    }
    std::vector<std::string> texts(top + 1);
    // Ids are topological, so every operand's text exists before its user's.
    for (NodeId id = 0; id <= top; ++id)
        if (needed[id]) texts[id] = node_text(graph, graph[id], texts, texts, nullptr);
    return texts;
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

NodePrinter::NodePrinter(const Graph& graph) : graph_(graph) {}

std::string NodePrinter::print(NodeId node, const TextureNamer* namer) {
    take_in(node);
    if (!namer) return canonical_[node];
    // The shown text, written from the top and stopped once it is longer than the cut: a
    // text costs its first 2,000 bytes however large the tree below it is.
    std::string out;
    auto write = [&](auto& self, NodeId id, std::string& to) -> void {
        if (to.size() > max_node_text) return;
        const Node& n = graph_[id];
        write_node(graph_, n, swapped(n, canonical_), namer,
                   [&](int i, std::string& same) { self(self, n.operands[std::size_t(i)], same); }, to);
    };
    write(write, node, out);
    cut(out);
    return out;
}

void NodePrinter::take_in(NodeId node) {
    if (known_.size() < graph_.size()) {
        known_.resize(graph_.size(), false);
        canonical_.resize(graph_.size());
    }
    // The nodes below `node` not yet known, then their texts in id order: operands first.
    std::vector<NodeId> pending{node}, unknown;
    while (!pending.empty()) {
        NodeId id = pending.back();
        pending.pop_back();
        if (known_[id]) continue;
        known_[id] = true;
        unknown.push_back(id);
        for (int k = 0; k < arity(graph_[id].op); ++k) pending.push_back(graph_[id].operands[std::size_t(k)]);
    }
    std::sort(unknown.begin(), unknown.end());
    for (NodeId id : unknown) {
        canonical_[id] = node_text(graph_, graph_[id], canonical_, canonical_, nullptr);
        cut(canonical_[id]);
    }
}

std::string print_node(const Graph& graph, NodeId node) { return NodePrinter(graph).print(node); }

std::string print_node(const Graph& graph, NodeId node, const TextureNamer& namer) {
    return NodePrinter(graph).print(node, &namer);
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
        return outputs(node_texts(graph, {rgb, alpha}));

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
