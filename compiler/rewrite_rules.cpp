#include "compiler/rewrite_rules.hpp"

#include <algorithm>
#include <stdexcept>

namespace passplan::compiler {

using namespace passplan::ir;

namespace {

using Result = std::optional<NodeId>;

const Vec4 zero{0, 0, 0, 0};
const Vec4 one{1, 1, 1, 1};

bool is_op(const Rewriter& rw, NodeId id, Op op) { return rw[id].op == op; }

// Calls `match(x, y)` with the operands of a commutative node in both orders; the first
// result wins.
template <class Match> Result either_order(const Node& node, Match match) {
    if (Result result = match(node.operands[0], node.operands[1])) return result;
    return match(node.operands[1], node.operands[0]);
}

// --- constants ---------------------------------------------------------------------------

Result fold_constants(Rewriter& rw, const Node& node) {
    int count = arity(node.op);
    if (count == 0) return std::nullopt;
    std::array<Vec4, 3> values{};
    for (int i = 0; i < count; ++i) {
        const Node& operand = rw[node.operands[std::size_t(i)]];
        if (operand.op != Op::Constant) return std::nullopt;
        values[std::size_t(i)] = operand.value;
    }
    return rw.constant(fold_constant(node, values));
}

// (x + c1) + c2 → x + (c1 + c2), and the same for ·.
Result fold_nested_constants(Rewriter& rw, const Node& node) {
    if (node.op != Op::Add && node.op != Op::Multiply) return std::nullopt;
    return either_order(node, [&](NodeId inner, NodeId outer_constant) -> Result {
        if (!is_op(rw, outer_constant, Op::Constant) || rw[inner].op != node.op) return std::nullopt;
        const Node& inner_node = rw[inner];
        return either_order(inner_node, [&](NodeId x, NodeId inner_constant) -> Result {
            if (!is_op(rw, inner_constant, Op::Constant) || is_op(rw, x, Op::Constant)) return std::nullopt;
            NodeId folded = rw.binary(node.op, inner_constant, outer_constant);
            return rw.binary(node.op, x, folded);
        });
    });
}

// --- identities --------------------------------------------------------------------------

Result multiply_by_one(Rewriter& rw, const Node& node) {
    if (node.op != Op::Multiply) return std::nullopt;
    return either_order(node, [&](NodeId x, NodeId c) -> Result { return rw.is_constant(c, 1) ? Result(x) : std::nullopt; });
}

Result multiply_by_zero(Rewriter& rw, const Node& node) {
    if (node.op != Op::Multiply) return std::nullopt;
    if (rw.is_constant(node.operands[0], 0) || rw.is_constant(node.operands[1], 0)) return rw.constant(zero);
    return std::nullopt;
}

Result add_zero(Rewriter& rw, const Node& node) {
    if (node.op != Op::Add) return std::nullopt;
    return either_order(node, [&](NodeId x, NodeId c) -> Result { return rw.is_constant(c, 0) ? Result(x) : std::nullopt; });
}

Result subtract_zero(Rewriter& rw, const Node& node) {
    if (node.op != Op::Subtract || !rw.is_constant(node.operands[1], 0)) return std::nullopt;
    return node.operands[0];
}

Result subtract_self(Rewriter& rw, const Node& node) {
    if (node.op != Op::Subtract || node.operands[0] != node.operands[1]) return std::nullopt;
    return rw.constant(zero);
}

// a − (a − x) → x; with a = 1 this is the double complement 1 − (1 − x) → x.
Result subtract_subtraction(Rewriter& rw, const Node& node) {
    if (node.op != Op::Subtract || !is_op(rw, node.operands[1], Op::Subtract)) return std::nullopt;
    const Node& inner = rw[node.operands[1]];
    if (inner.operands[0] != node.operands[0]) return std::nullopt;
    return inner.operands[1];
}

// (a + b) − b → a and (a + b) − a → b.
Result subtract_addend(Rewriter& rw, const Node& node) {
    if (node.op != Op::Subtract || !is_op(rw, node.operands[0], Op::Add)) return std::nullopt;
    return either_order(rw[node.operands[0]], [&](NodeId kept, NodeId removed) -> Result {
        return removed == node.operands[1] ? Result(kept) : std::nullopt;
    });
}

// (a − b) + b → a.
Result add_subtrahend(Rewriter& rw, const Node& node) {
    if (node.op != Op::Add) return std::nullopt;
    return either_order(node, [&](NodeId difference, NodeId b) -> Result {
        if (!is_op(rw, difference, Op::Subtract) || rw[difference].operands[1] != b) return std::nullopt;
        return rw[difference].operands[0];
    });
}

Result min_max_self(Rewriter&, const Node& node) {
    if ((node.op != Op::Min && node.op != Op::Max) || node.operands[0] != node.operands[1]) return std::nullopt;
    return node.operands[0];
}

// --- lerp --------------------------------------------------------------------------------

Result lerp_same_ends(Rewriter&, const Node& node) {
    if (node.op != Op::Lerp || node.operands[0] != node.operands[1]) return std::nullopt;
    return node.operands[0];
}

Result lerp_at_zero(Rewriter& rw, const Node& node) {
    if (node.op != Op::Lerp || !rw.is_constant(node.operands[2], 0)) return std::nullopt;
    return node.operands[0];
}

Result lerp_at_one(Rewriter& rw, const Node& node) {
    if (node.op != Op::Lerp || !rw.is_constant(node.operands[2], 1)) return std::nullopt;
    return node.operands[1];
}

// lerp(0, b, t) → b·t: one product instead of an interpolation.
Result lerp_from_zero(Rewriter& rw, const Node& node) {
    if (node.op != Op::Lerp || !rw.is_constant(node.operands[0], 0)) return std::nullopt;
    return rw.binary(Op::Multiply, node.operands[1], node.operands[2]);
}

// lerp(a, 0, t) → a·(1 − t).
Result lerp_to_zero(Rewriter& rw, const Node& node) {
    if (node.op != Op::Lerp || !rw.is_constant(node.operands[1], 0)) return std::nullopt;
    NodeId complement = rw.binary(Op::Subtract, rw.constant(one), node.operands[2]);
    return rw.binary(Op::Multiply, node.operands[0], complement);
}

// The ways to read `id` as factor·cofactor: both orders of a product, and id·1.
std::vector<std::pair<NodeId, NodeId>> factorings(Rewriter& rw, NodeId id) {
    std::vector<std::pair<NodeId, NodeId>> result;
    if (is_op(rw, id, Op::Multiply)) {
        const Node& product = rw[id];
        result.emplace_back(product.operands[0], product.operands[1]);
        result.emplace_back(product.operands[1], product.operands[0]);
    }
    result.emplace_back(id, rw.constant(one));
    return result;
}

// Whether `complement` is 1 − t: the node (1 − t), or constants that sum to 1 exactly.
bool complements(Rewriter& rw, NodeId t, NodeId complement) {
    const Node& node = rw[complement];
    if (node.op == Op::Subtract) return rw.is_constant(node.operands[0], 1) && node.operands[1] == t;
    if (node.op != Op::Constant || !is_op(rw, t, Op::Constant)) return false;
    for (std::size_t i = 0; i < 4; ++i) {
        // The real sum of the two doubles must be 1: the rounded sum is 1 and its rounding
        // error (Knuth's two-sum) is 0. 0.3 + 0.7 rounds to 1 but is not 1.
        double a = rw[t].value[i], b = node.value[i];
        double sum = a + b, b_part = sum - a, error = (a - (sum - b_part)) + (b - b_part);
        if (sum != 1 || error != 0) return false;
    }
    return true;
}

// a·t + b·(1 − t) → lerp(b, a, t), in every operand order (so a·(1 − t) + b·t → lerp(a, b, t)),
// with a or b allowed to be an implicit 1 (t + b·(1 − t) → lerp(b, 1, t)) and constant
// weights that sum to 1 (0.25·a + 0.75·b → lerp(b, a, 0.25)).
Result lerp_from_blend(Rewriter& rw, const Node& node) {
    if (node.op != Op::Add) return std::nullopt;
    return either_order(node, [&](NodeId weighted, NodeId complemented) -> Result {
        for (auto [t, a] : factorings(rw, weighted)) {
            for (auto [complement, b] : factorings(rw, complemented)) {
                if (complements(rw, t, complement)) return rw.lerp(b, a, t);
            }
        }
        return std::nullopt;
    });
}

// a + (b − a)·t → lerp(a, b, t).
Result lerp_from_offset(Rewriter& rw, const Node& node) {
    if (node.op != Op::Add) return std::nullopt;
    return either_order(node, [&](NodeId a, NodeId product) -> Result {
        if (!is_op(rw, product, Op::Multiply)) return std::nullopt;
        return either_order(rw[product], [&](NodeId difference, NodeId t) -> Result {
            if (!is_op(rw, difference, Op::Subtract) || rw[difference].operands[1] != a) return std::nullopt;
            return rw.lerp(a, rw[difference].operands[0], t);
        });
    });
}

// --- swizzles ----------------------------------------------------------------------------

Result identity_swizzle(Rewriter&, const Node& node) {
    if (node.op != Op::Swizzle || node.pattern != std::array<std::uint8_t, 4>{0, 1, 2, 3}) return std::nullopt;
    return node.operands[0];
}

// x.p.q → x.(p∘q): channel i of the result is channel p[q[i]] of x.
Result swizzle_of_swizzle(Rewriter& rw, const Node& node) {
    if (node.op != Op::Swizzle || !is_op(rw, node.operands[0], Op::Swizzle)) return std::nullopt;
    const Node& inner = rw[node.operands[0]];
    std::array<std::uint8_t, 4> pattern{};
    for (std::size_t i = 0; i < 4; ++i) pattern[i] = inner.pattern[node.pattern[i]];
    return rw.swizzle(inner.operands[0], pattern);
}

constexpr RewriteRule rules[] = {
    {"fold-constants", "op(c1, c2, …) → c (every op, swizzles of constants too)", fold_constants},
    {"fold-nested-constants", "(x + c1) + c2 → x + (c1 + c2), (x·c1)·c2 → x·(c1·c2)", fold_nested_constants},
    {"multiply-by-one", "x·1 → x", multiply_by_one},
    {"multiply-by-zero", "x·0 → 0", multiply_by_zero},
    {"add-zero", "x + 0 → x", add_zero},
    {"subtract-zero", "x − 0 → x", subtract_zero},
    {"subtract-self", "x − x → 0", subtract_self},
    {"subtract-subtraction", "a − (a − x) → x (so 1 − (1 − x) → x)", subtract_subtraction},
    {"subtract-addend", "(a + b) − b → a", subtract_addend},
    {"add-subtrahend", "(a − b) + b → a", add_subtrahend},
    {"min-max-self", "min(x, x) → x, max(x, x) → x", min_max_self},
    {"lerp-same-ends", "lerp(a, a, t) → a", lerp_same_ends},
    {"lerp-at-zero", "lerp(a, b, 0) → a", lerp_at_zero},
    {"lerp-at-one", "lerp(a, b, 1) → b", lerp_at_one},
    {"lerp-from-zero", "lerp(0, b, t) → b·t", lerp_from_zero},
    {"lerp-to-zero", "lerp(a, 0, t) → a·(1 − t)", lerp_to_zero},
    {"lerp-from-blend", "a·t + b·(1 − t) → lerp(b, a, t) (and mirrored forms)", lerp_from_blend},
    {"lerp-from-offset", "a + (b − a)·t → lerp(a, b, t)", lerp_from_offset},
    {"identity-swizzle", "x.rgba → x", identity_swizzle},
    {"swizzle-of-swizzle", "x.p.q → x.(p∘q)", swizzle_of_swizzle},
};

} // namespace

std::span<const RewriteRule> rewrite_rules() { return rules; }

Vec4 fold_constant(const Node& node, const std::array<Vec4, 3>& operands) {
    const Vec4& a = operands[0];
    const Vec4& b = operands[1];
    const Vec4& t = operands[2];
    Vec4 result{};
    if (node.op == Op::Dot3) {
        double sum = 0;
        for (std::size_t i = 0; i < 3; ++i) sum += (a[i] - 0.5) * (b[i] - 0.5);
        result.fill(4 * sum);
        return result;
    }
    for (std::size_t i = 0; i < 4; ++i) {
        switch (node.op) {
        case Op::Add: result[i] = a[i] + b[i]; break;
        case Op::Subtract: result[i] = a[i] - b[i]; break;
        case Op::Multiply: result[i] = a[i] * b[i]; break;
        case Op::Lerp: result[i] = a[i] * (1 - t[i]) + b[i] * t[i]; break;
        case Op::Min: result[i] = std::min(a[i], b[i]); break;
        case Op::Max: result[i] = std::max(a[i], b[i]); break;
        case Op::Swizzle: result[i] = a[node.pattern[i]]; break;
        case Op::Constant: result[i] = node.value[i]; break;
        default: throw std::logic_error(std::string("cannot fold ") + op_name(node.op));
        }
    }
    return result;
}

NodeId Rewriter::make(Node node) {
    if (is_commutative(node.op) && node.operands[0] > node.operands[1]) std::swap(node.operands[0], node.operands[1]);
    if (auto found = made_.find(node); found != made_.end()) return found->second;
    for (const RewriteRule& rule : rules) {
        if (Result result = rule.apply(*this, node)) {
            changed_ = true;
            if (applied_) applied_->push_back(rule.name);
            made_.emplace(node, *result);
            return *result;
        }
    }
    NodeId id = graph_.add(node, where_);
    made_.emplace(std::move(node), id);
    return id;
}

NodeId Rewriter::constant(const Vec4& value) { return make(ir::constant_node(value)); }

NodeId Rewriter::binary(Op op, NodeId a, NodeId b) { return make(ir::binary_node(op, a, b)); }

NodeId Rewriter::lerp(NodeId a, NodeId b, NodeId t) { return make(ir::lerp_node(a, b, t)); }

NodeId Rewriter::swizzle(NodeId a, std::array<std::uint8_t, 4> pattern) {
    Node node;
    node.op = Op::Swizzle;
    node.operands = {a, 0, 0};
    node.pattern = pattern;
    return make(std::move(node));
}

bool Rewriter::is_constant(NodeId id, double value) const {
    const Node& node = graph_[id];
    return node.op == Op::Constant && node.value == Vec4{value, value, value, value};
}

} // namespace passplan::compiler
