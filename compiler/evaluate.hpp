#pragma once
// The exact meaning of an expression at one point: every node in double precision, no
// rounding, the output clamped to [0,1] once (DESIGN "Semantics"). The references of full
// screens (runtime/reference.hpp) and of scenes (scene/exact_render.hpp) evaluate through it,
// so the arithmetic of each op is written once.

#include "compiler/ir.hpp"

#include <span>
#include <vector>

namespace passplan::ir {

class Evaluator {
public:
    explicit Evaluator(const Graph& graph);

    // The Texture and PrimaryColor nodes the output reads, in the order evaluate() takes
    // their values.
    const std::vector<NodeId>& leaves() const { return leaves_; }

    // The output's RGBA (r, g, b of output.rgb, a of output.alpha), clamped to [0,1];
    // leaf_values[i] is the value of leaves()[i].
    Vec4 evaluate(std::span<const Vec4> leaf_values);

private:
    const Graph& graph_;
    std::vector<NodeId> live_;
    std::vector<NodeId> leaves_;
    std::vector<int> leaf_slot_; // per node: index into leaf_values, −1 for other nodes
    std::vector<Vec4> values_;
};

} // namespace passplan::ir
