#include "compiler/evaluate.hpp"

#include <algorithm>

namespace passplan::ir {

Evaluator::Evaluator(const Graph& graph)
    : graph_(graph), live_(live_nodes(graph)), leaf_slot_(graph.size(), -1), values_(graph.size()) {
    for (NodeId id : live_) {
        const Op op = graph[id].op;
        if (op == Op::Texture || op == Op::PrimaryColor) {
            leaf_slot_[id] = int(leaves_.size());
            leaves_.push_back(id);
        }
    }
}

Vec4 Evaluator::evaluate(std::span<const Vec4> leaf_values) {
    for (NodeId id : live_) {
        const Node& node = graph_[id];
        const Vec4& a = values_[node.operands[0]];
        const Vec4& b = values_[node.operands[1]];
        const Vec4& c = values_[node.operands[2]];
        Vec4& out = values_[id];
        switch (node.op) {
        case Op::Texture:
        case Op::PrimaryColor: out = leaf_values[std::size_t(leaf_slot_[id])]; break;
        case Op::Constant: out = node.value; break;
        case Op::Add: for (int k = 0; k < 4; ++k) out[k] = a[k] + b[k]; break;
        case Op::Subtract: for (int k = 0; k < 4; ++k) out[k] = a[k] - b[k]; break;
        case Op::Multiply: for (int k = 0; k < 4; ++k) out[k] = a[k] * b[k]; break;
        case Op::Lerp: for (int k = 0; k < 4; ++k) out[k] = a[k] * (1.0 - c[k]) + b[k] * c[k]; break;
        case Op::Dot3: {
            const double d = 4.0 * ((a[0] - 0.5) * (b[0] - 0.5) + (a[1] - 0.5) * (b[1] - 0.5) + (a[2] - 0.5) * (b[2] - 0.5));
            out = {d, d, d, d};
            break;
        }
        case Op::Min: for (int k = 0; k < 4; ++k) out[k] = std::min(a[k], b[k]); break;
        case Op::Max: for (int k = 0; k < 4; ++k) out[k] = std::max(a[k], b[k]); break;
        case Op::Swizzle: {
            const Vec4 source = a;
            for (int k = 0; k < 4; ++k) out[k] = source[node.pattern[k]];
            break;
        }
        }
    }
    const Vec4& rgb = values_[graph_.output.rgb];
    const Vec4& alpha = values_[graph_.output.alpha];
    return {std::clamp(rgb[0], 0.0, 1.0), std::clamp(rgb[1], 0.0, 1.0), std::clamp(rgb[2], 0.0, 1.0),
            std::clamp(alpha[3], 0.0, 1.0)};
}

} // namespace passplan::ir
