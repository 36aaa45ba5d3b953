#include "compiler/egraph.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace passplan::compiler {

using ir::Node;
using ir::Op;

Node EGraph::canonical(Node node) const {
    for (int k = 0; k < ir::arity(node.op); ++k) node.operands[std::size_t(k)] = find(node.operands[std::size_t(k)]);
    for (int k = ir::arity(node.op); k < 3; ++k) node.operands[std::size_t(k)] = 0;
    if (ir::is_commutative(node.op) && node.operands[0] > node.operands[1]) std::swap(node.operands[0], node.operands[1]);
    if (node.op != Op::Constant) node.value = ir::Vec4{0, 0, 0, 0};
    if (node.op != Op::Texture) node.name.clear();
    if (node.op != Op::Swizzle) node.pattern = {0, 1, 2, 3};
    for (double& channel : node.value) channel += 0.0; // −0 → +0
    return node;
}

ClassId EGraph::add(Node node) {
    node = canonical(std::move(node));
    if (auto found = index_.find(node); found != index_.end()) return find(found->second);
    ClassId id = ClassId(parent_.size());
    parent_.push_back(id);
    nodes_.push_back({node});
    index_.emplace(std::move(node), id);
    ++node_count_;
    ++class_count_;
    return id;
}

ClassId EGraph::constant(const ir::Vec4& value) { return add(ir::constant_node(value)); }

ClassId EGraph::binary(Op op, ClassId a, ClassId b) { return add(ir::binary_node(op, a, b)); }

ClassId EGraph::lerp(ClassId a, ClassId b, ClassId t) { return add(ir::lerp_node(a, b, t)); }

ClassId EGraph::add_graph(const ir::Graph& graph, ir::NodeId node, std::map<ir::NodeId, ClassId>& done) {
    // Ids are topological: adding the nodes below in id order meets every operand first.
    for (ir::NodeId id : ir::nodes_below(graph, node)) {
        if (done.count(id)) continue;
        Node copy = graph[id];
        for (int k = 0; k < ir::arity(copy.op); ++k) copy.operands[std::size_t(k)] = done.at(copy.operands[std::size_t(k)]);
        done.emplace(id, add(std::move(copy)));
    }
    return find(done.at(node));
}

ClassId EGraph::find(ClassId id) const {
    ClassId root = id;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[id] != root) id = std::exchange(parent_[id], root);
    return root;
}

bool EGraph::merge(ClassId a, ClassId b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (nodes_[a].size() < nodes_[b].size()) std::swap(a, b);
    parent_[b] = a;
    nodes_[a].insert(nodes_[a].end(), nodes_[b].begin(), nodes_[b].end());
    nodes_[b].clear();
    nodes_[b].shrink_to_fit();
    --class_count_;
    return true;
}

void EGraph::rebuild() {
    // Re-canonicalise every node; two equal nodes in different classes merge their classes,
    // which may make more nodes equal: repeat until nothing merges.
    bool merged = true;
    while (merged) {
        merged = false;
        index_.clear();
        node_count_ = 0;
        std::vector<std::pair<ClassId, ClassId>> equal;
        for (ClassId id = 0; id < parent_.size(); ++id) {
            if (find(id) != id) continue;
            std::vector<Node>& list = nodes_[id];
            for (Node& node : list) node = canonical(std::move(node));
            std::sort(list.begin(), list.end(), [](const Node& a, const Node& b) {
                return std::tie(a.op, a.operands, a.value, a.name, a.pattern) <
                       std::tie(b.op, b.operands, b.value, b.name, b.pattern);
            });
            list.erase(std::unique(list.begin(), list.end()), list.end());
            node_count_ += list.size();
            for (const Node& node : list) {
                auto [found, inserted] = index_.emplace(node, id);
                if (!inserted && find(found->second) != id) equal.emplace_back(found->second, id);
            }
        }
        for (auto [a, b] : equal) merged |= merge(a, b);
    }
}

std::vector<ClassId> EGraph::classes() const {
    std::vector<ClassId> result;
    for (ClassId id = 0; id < parent_.size(); ++id)
        if (find(id) == id) result.push_back(id);
    return result;
}

std::optional<ir::Vec4> EGraph::constant_value(ClassId id) const {
    for (const Node& node : nodes(id))
        if (node.op == Op::Constant) return node.value;
    return std::nullopt;
}

// --- extraction -------------------------------------------------------------------------

SmallestTerms::SmallestTerms(const EGraph& egraph) : egraph_(egraph) {
    const std::vector<ClassId> classes = egraph.classes();
    const std::size_t count = classes.empty() ? 0 : std::size_t(classes.back()) + 1;
    size_.assign(count, std::numeric_limits<double>::infinity());
    chosen_.assign(count, std::nullopt);
    // Sizes only fall, and a class's size depends on smaller classes' sizes: relax until
    // nothing falls (at most once per class, as in Bellman–Ford).
    bool fell = true;
    for (std::size_t round = 0; fell && round <= count; ++round) {
        fell = false;
        for (ClassId id : classes) {
            for (const Node& node : egraph.nodes(id)) {
                const double size = size_of(node);
                if (size < size_[id]) {
                    size_[id] = size;
                    chosen_[id] = node;
                    fell = true;
                }
            }
        }
    }
}

double SmallestTerms::size_of(const Node& node) const {
    double total = 1;
    for (int k = 0; k < ir::arity(node.op); ++k) total += size_[egraph_.find(node.operands[std::size_t(k)])];
    return std::min(total, 1e300);
}

const Node& SmallestTerms::node(ClassId id) const { return *chosen_[egraph_.find(id)]; }
double SmallestTerms::size(ClassId id) const { return size_[egraph_.find(id)]; }

std::vector<ir::NodeId> extract(const EGraph& egraph, const SmallestTerms& terms,
                                const std::vector<std::pair<ClassId, Node>>& roots, ir::Graph& into) {
    // Every class below a root is built as its smallest term, once; a root as the node given.
    std::map<ClassId, ir::NodeId> built;
    struct Frame {
        ClassId of;   // the class the node belongs to
        Node node;
        bool smallest; // the class's smallest term, so built once for all its readers
        bool expanded;
    };
    auto build = [&](ClassId root, const Node& top) {
        std::vector<Frame> stack{{egraph.find(root), top, false, false}};
        ir::NodeId last = 0;
        while (!stack.empty()) {
            Frame frame = stack.back();
            stack.pop_back();
            if (frame.smallest && built.count(frame.of)) continue;
            const int count = ir::arity(frame.node.op);
            if (!frame.expanded) {
                frame.expanded = true;
                stack.push_back(frame);
                for (int k = count; k-- > 0;) {
                    ClassId operand = egraph.find(frame.node.operands[std::size_t(k)]);
                    if (!built.count(operand)) stack.push_back({operand, terms.node(operand), true, false});
                }
                continue;
            }
            Node copy = frame.node;
            for (int k = 0; k < count; ++k)
                copy.operands[std::size_t(k)] = built.at(egraph.find(frame.node.operands[std::size_t(k)]));
            last = into.add(std::move(copy));
            if (frame.smallest) built.emplace(frame.of, last);
        }
        return last;
    };
    std::vector<ir::NodeId> result;
    for (const auto& [root, node] : roots) result.push_back(build(root, node));
    return result;
}

} // namespace passplan::compiler
