#pragma once
// An e-graph over the IR (equality saturation, as egg — Willsey et al., POPL 2021 — has it):
// classes of expressions known to have the same exact real value, each class a set of
// e-nodes whose operands are classes. Adding a node that exists returns its class
// (hash-consing); merging two classes records that they are equal; rebuild() restores
// congruence (two nodes with the same op and equal operands are in one class).
//
// The rules that grow it are in compiler/equality_rules.hpp; compile() extracts from it the
// forms the scheduler tries (compiler/compile.cpp).

#include "compiler/ir.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

namespace passplan::compiler {

using ClassId = std::uint32_t;

class EGraph {
public:
    // The class of `node`, whose operands are classes of this e-graph (new if none holds it).
    ClassId add(ir::Node node);
    ClassId constant(const ir::Vec4& value);
    ClassId constant(double value) { return constant(ir::Vec4{value, value, value, value}); }
    ClassId binary(ir::Op op, ClassId a, ClassId b);
    ClassId lerp(ClassId a, ClassId b, ClassId t);

    // The class `node` of `graph` is in, adding the nodes below it. `done` maps the graph's
    // nodes already added.
    ClassId add_graph(const ir::Graph& graph, ir::NodeId node, std::map<ir::NodeId, ClassId>& done);

    ClassId find(ClassId id) const;
    // Records that a and b are equal; true when they were not known to be.
    bool merge(ClassId a, ClassId b);
    // Restores congruence after merges.
    void rebuild();

    // The canonical classes, and the e-nodes of one (operands canonical after rebuild()).
    std::vector<ClassId> classes() const;
    const std::vector<ir::Node>& nodes(ClassId id) const { return nodes_[find(id)]; }
    std::size_t node_count() const { return node_count_; }
    std::size_t class_count() const { return class_count_; }

    // The value of a class that holds a constant.
    std::optional<ir::Vec4> constant_value(ClassId id) const;

private:
    mutable std::vector<ClassId> parent_;
    std::vector<std::vector<ir::Node>> nodes_; // valid for canonical classes
    std::unordered_map<ir::Node, ClassId, ir::NodeHash> index_;
    std::size_t node_count_ = 0;
    std::size_t class_count_ = 0;

    ir::Node canonical(ir::Node node) const;
};

// One member of every class, each chosen to make its class's tree smallest (every node
// counts 1, a class below counts its own size): the compact form of every value.
class SmallestTerms {
public:
    explicit SmallestTerms(const EGraph& egraph);
    // The chosen node of a class; its size as a tree (saturating, as a double).
    const ir::Node& node(ClassId id) const;
    double size(ClassId id) const;
    // The size of a node's tree when its operands take their chosen forms.
    double size_of(const ir::Node& node) const;

private:
    const EGraph& egraph_;
    std::vector<double> size_;
    std::vector<std::optional<ir::Node>> chosen_;
};

// The graph computing `roots` (classes, in order), each root's class taking the node given
// for it and every other class its smallest term; `into` gets the nodes, and the ids of
// the roots are returned.
std::vector<ir::NodeId> extract(const EGraph& egraph, const SmallestTerms& terms,
                                const std::vector<std::pair<ClassId, ir::Node>>& roots, ir::Graph& into);

} // namespace passplan::compiler
