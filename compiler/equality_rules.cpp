#include "compiler/equality_rules.hpp"

#include "compiler/rewrite_rules.hpp"

#include <array>
#include <tuple>
#include <utility>

namespace passplan::compiler {

using ir::Node;
using ir::Op;

namespace {

using Found = std::vector<ClassId>;

// A rule looks at this many nodes of one op in an operand's class: the pairs it matches
// grow as the product of two classes' sizes, and classes grow as they merge.
constexpr std::size_t max_matched_nodes = 6;

// The nodes of a class with op `op`, the first max_matched_nodes in the class's order (a
// copy: adding to the e-graph moves its lists).
std::vector<Node> nodes_of(const EGraph& egraph, ClassId id, Op op) {
    std::vector<Node> found;
    for (const Node& node : egraph.nodes(id)) {
        if (node.op != op) continue;
        found.push_back(node);
        if (found.size() == max_matched_nodes) break;
    }
    return found;
}

bool is_constant(const EGraph& egraph, ClassId id, double value) {
    auto constant = egraph.constant_value(id);
    return constant && *constant == ir::Vec4{value, value, value, value};
}

bool same(const EGraph& egraph, ClassId a, ClassId b) { return egraph.find(a) == egraph.find(b); }

ClassId complement(EGraph& egraph, ClassId x) { return egraph.binary(Op::Subtract, egraph.constant(1.0), x); }

// a·(b ± c) = a·b ± a·c
void distribute(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Multiply) return;
    for (int k = 0; k < 2; ++k) {
        const ClassId other = node.operands[std::size_t(1 - k)];
        for (Op op : {Op::Add, Op::Subtract})
            for (const Node& sum : nodes_of(egraph, node.operands[std::size_t(k)], op))
                equal.push_back(egraph.binary(op, egraph.binary(Op::Multiply, other, sum.operands[0]),
                                              egraph.binary(Op::Multiply, other, sum.operands[1])));
    }
}

// a·b ± a·c = a·(b ± c)
void factor(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add && node.op != Op::Subtract) return;
    for (const Node& left : nodes_of(egraph, node.operands[0], Op::Multiply))
        for (const Node& right : nodes_of(egraph, node.operands[1], Op::Multiply))
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) {
                    if (!same(egraph, left.operands[std::size_t(i)], right.operands[std::size_t(j)])) continue;
                    const ClassId rest = egraph.binary(node.op, left.operands[std::size_t(1 - i)], right.operands[std::size_t(1 - j)]);
                    equal.push_back(egraph.binary(Op::Multiply, left.operands[std::size_t(i)], rest));
                }
}

// a ± a·c = a·(1 ± c) and a·c ± a = a·(c ± 1): a factor that stands alone is a product by 1.
void factor_alone(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add && node.op != Op::Subtract) return;
    for (int side = 0; side < 2; ++side) {
        const ClassId alone = node.operands[std::size_t(side)];
        for (const Node& product : nodes_of(egraph, node.operands[std::size_t(1 - side)], Op::Multiply))
            for (int i = 0; i < 2; ++i) {
                if (!same(egraph, product.operands[std::size_t(i)], alone)) continue;
                const ClassId one = egraph.constant(1.0), other = product.operands[std::size_t(1 - i)];
                const ClassId rest = side == 0 ? egraph.binary(node.op, one, other) : egraph.binary(node.op, other, one);
                equal.push_back(egraph.binary(Op::Multiply, alone, rest));
            }
    }
}

// (a + b) − a = b, (a − b) + b = a.
void cancel(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op == Op::Subtract) {
        for (const Node& sum : nodes_of(egraph, node.operands[0], Op::Add))
            for (int k = 0; k < 2; ++k)
                if (same(egraph, sum.operands[std::size_t(k)], node.operands[1])) equal.push_back(sum.operands[std::size_t(1 - k)]);
    }
    if (node.op == Op::Add) {
        for (int side = 0; side < 2; ++side)
            for (const Node& difference : nodes_of(egraph, node.operands[std::size_t(side)], Op::Subtract))
                if (same(egraph, difference.operands[1], node.operands[std::size_t(1 - side)]))
                    equal.push_back(difference.operands[0]);
    }
}

// (p + a·b) + a·c = p + a·(b + c): terms that share a factor are factored wherever they
// stand in a sum (association in general is the scheduler's, which flattens sums).
void factor_across(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add) return;
    for (int side = 0; side < 2; ++side) {
        const ClassId y = node.operands[std::size_t(1 - side)];
        const std::vector<Node> y_products = nodes_of(egraph, y, Op::Multiply);
        if (y_products.empty()) continue;
        for (const Node& inner : nodes_of(egraph, node.operands[std::size_t(side)], Op::Add))
            for (int k = 0; k < 2; ++k) {
                const ClassId p = inner.operands[std::size_t(1 - k)];
                for (const Node& left : nodes_of(egraph, inner.operands[std::size_t(k)], Op::Multiply))
                    for (const Node& right : y_products)
                        for (int i = 0; i < 2; ++i)
                            for (int j = 0; j < 2; ++j) {
                                if (!same(egraph, left.operands[std::size_t(i)], right.operands[std::size_t(j)])) continue;
                                const ClassId rest = egraph.binary(Op::Add, left.operands[std::size_t(1 - i)],
                                                                   right.operands[std::size_t(1 - j)]);
                                equal.push_back(egraph.binary(
                                    Op::Add, p, egraph.binary(Op::Multiply, left.operands[std::size_t(i)], rest)));
                            }
            }
    }
}

// lerp(a, b, t) = a·(1 − t) + b·t
void expand_lerp(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Lerp) return;
    const auto [a, b, t] = node.operands;
    equal.push_back(egraph.binary(Op::Add, egraph.binary(Op::Multiply, a, complement(egraph, t)),
                                  egraph.binary(Op::Multiply, b, t)));
}

// a·(1 − t) + b·t = lerp(a, b, t)
void contract_lerp(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add) return;
    for (int side = 0; side < 2; ++side)
        for (const Node& weighted : nodes_of(egraph, node.operands[std::size_t(side)], Op::Multiply))
            for (const Node& other : nodes_of(egraph, node.operands[std::size_t(1 - side)], Op::Multiply))
                for (int i = 0; i < 2; ++i)
                    for (const Node& one_minus : nodes_of(egraph, weighted.operands[std::size_t(i)], Op::Subtract)) {
                        if (!is_constant(egraph, one_minus.operands[0], 1.0)) continue;
                        const ClassId t = one_minus.operands[1];
                        for (int j = 0; j < 2; ++j)
                            if (same(egraph, other.operands[std::size_t(j)], t))
                                equal.push_back(egraph.lerp(weighted.operands[std::size_t(1 - i)],
                                                            other.operands[std::size_t(1 - j)], t));
                    }
}

// a·c + b·d = lerp(a, b, d) for constants c + d = 1 in [0, 1]: halving a sum is one
// INTERPOLATE, ½(x + y) = lerp(x, y, ½), where x + y would saturate before the halving.
void complementary_weights(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add) return;
    auto weight = [&](const Node& product, int k) { return egraph.constant_value(product.operands[std::size_t(k)]); };
    for (const Node& left : nodes_of(egraph, node.operands[0], Op::Multiply))
        for (const Node& right : nodes_of(egraph, node.operands[1], Op::Multiply))
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) {
                    const auto c = weight(left, i), d = weight(right, j);
                    if (!c || !d) continue;
                    bool complementary = true;
                    for (int channel = 0; channel < 4; ++channel) {
                        const double t = (*d)[std::size_t(channel)];
                        complementary &= t >= 0.0 && t <= 1.0 && (*c)[std::size_t(channel)] + t == 1.0;
                    }
                    if (complementary)
                        equal.push_back(egraph.lerp(left.operands[std::size_t(1 - i)], right.operands[std::size_t(1 - j)],
                                                    right.operands[std::size_t(j)]));
                }
}

// 1 − (1 − x) = x
void double_complement(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Subtract || !is_constant(egraph, node.operands[0], 1.0)) return;
    for (const Node& inner : nodes_of(egraph, node.operands[1], Op::Subtract))
        if (is_constant(egraph, inner.operands[0], 1.0)) equal.push_back(inner.operands[1]);
}

// 1 − (x + y) = (1 − x) − y: a complement taken through a sum, term by term.
void complement_sum(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Subtract || !is_constant(egraph, node.operands[0], 1.0)) return;
    for (const Node& sum : nodes_of(egraph, node.operands[1], Op::Add))
        for (int k = 0; k < 2; ++k)
            equal.push_back(egraph.binary(Op::Subtract, complement(egraph, sum.operands[std::size_t(k)]),
                                          sum.operands[std::size_t(1 - k)]));
}

// 1 − (x − y) = (1 − x) + y
void complement_difference(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Subtract || !is_constant(egraph, node.operands[0], 1.0)) return;
    for (const Node& difference : nodes_of(egraph, node.operands[1], Op::Subtract))
        if (!is_constant(egraph, difference.operands[0], 1.0))
            equal.push_back(egraph.binary(Op::Add, complement(egraph, difference.operands[0]), difference.operands[1]));
}

// (x − y) + c = x + (c − y) for a constant c: the subtrahend moves to the constant, where
// factoring can reach it (½ − ½·B = ½·(1 − B)). Only constants move: moving every addend
// would grow each sum of differences by its every regrouping.
void associate_difference(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add) return;
    for (int side = 0; side < 2; ++side) {
        const ClassId z = node.operands[std::size_t(1 - side)];
        if (!egraph.constant_value(z)) continue;
        for (const Node& difference : nodes_of(egraph, node.operands[std::size_t(side)], Op::Subtract))
            equal.push_back(egraph.binary(Op::Add, difference.operands[0], egraph.binary(Op::Subtract, z, difference.operands[1])));
    }
}

// (x − y) + z = (x + (1 − y)) − (1 − z): a difference offset by z is a sum of complements
// less a constant. For z = ½ that is ADD_SIGNED, x + (1 − y) − ½, which clamps once at the
// end where x − y would clamp at 0 first.
void signed_offset(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add) return;
    for (int side = 0; side < 2; ++side) {
        const ClassId z = node.operands[std::size_t(1 - side)];
        if (!egraph.constant_value(z)) continue; // a texture z would take one more unit for 1 − z
        for (const Node& difference : nodes_of(egraph, node.operands[std::size_t(side)], Op::Subtract)) {
            if (egraph.constant_value(difference.operands[0])) continue; // 1 − y: its complement is y
            equal.push_back(egraph.binary(Op::Subtract,
                                          egraph.binary(Op::Add, difference.operands[0], complement(egraph, difference.operands[1])),
                                          complement(egraph, z)));
        }
    }
}

// (c·x)·y = c·(x·y) and c·(d·x) = (c·d)·x for constants c and d: a scale leaves a product
// for the combiner's own scale at the end, where 2A·2B would clamp 2A first, and scales that
// cancel fold away ((2A·B)·½ = A·B).
void hoist_scale(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Multiply) return;
    for (int side = 0; side < 2; ++side) {
        const ClassId y = node.operands[std::size_t(1 - side)];
        const auto y_constant = egraph.constant_value(y);
        for (const Node& scaled : nodes_of(egraph, node.operands[std::size_t(side)], Op::Multiply))
            for (int k = 0; k < 2; ++k) {
                const ClassId c = scaled.operands[std::size_t(k)], x = scaled.operands[std::size_t(1 - k)];
                const auto c_constant = egraph.constant_value(c);
                if (!c_constant || egraph.constant_value(x)) continue;
                if (y_constant) {
                    ir::Vec4 product;
                    for (std::size_t channel = 0; channel < 4; ++channel) product[channel] = (*c_constant)[channel] * (*y_constant)[channel];
                    equal.push_back(egraph.binary(Op::Multiply, egraph.constant(product), x));
                } else {
                    equal.push_back(egraph.binary(Op::Multiply, c, egraph.binary(Op::Multiply, x, y)));
                }
            }
    }
}

// x + (1 − x)·y = lerp(y, 1, x): the screen blend 1 − (1 − A)(1 − B) is one INTERPOLATE.
void lerp_to_one(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Add) return;
    for (int side = 0; side < 2; ++side) {
        const ClassId x = node.operands[std::size_t(side)];
        for (const Node& product : nodes_of(egraph, node.operands[std::size_t(1 - side)], Op::Multiply))
            for (int i = 0; i < 2; ++i)
                for (const Node& one_minus : nodes_of(egraph, product.operands[std::size_t(i)], Op::Subtract))
                    if (is_constant(egraph, one_minus.operands[0], 1.0) && same(egraph, one_minus.operands[1], x))
                        equal.push_back(egraph.lerp(product.operands[std::size_t(1 - i)], egraph.constant(1.0), x));
    }
}

// a − b = (1 − b) − (1 − a): a subtraction the framebuffer can run the other way round.
void reverse_subtraction(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    if (node.op != Op::Subtract || egraph.constant_value(node.operands[0])) return;
    equal.push_back(egraph.binary(Op::Subtract, complement(egraph, node.operands[1]), complement(egraph, node.operands[0])));
}

// x·1 = x, x·0 = 0, x + 0 = x, x − 0 = x, x − x = 0, lerp(a, a, t) = a, and constants folded.
void identities(EGraph& egraph, ClassId, const Node& node, Found& equal) {
    const int count = ir::arity(node.op);
    if (count == 0) return;
    std::array<ir::Vec4, 3> values{};
    bool all_constant = true;
    for (int k = 0; k < count; ++k) {
        auto value = egraph.constant_value(node.operands[std::size_t(k)]);
        all_constant &= value.has_value();
        if (value) values[std::size_t(k)] = *value;
    }
    if (all_constant) {
        equal.push_back(egraph.constant(fold_constant(node, values)));
        return;
    }
    const ClassId a = node.operands[0], b = node.operands[1];
    switch (node.op) {
    case Op::Multiply:
        for (auto [x, y] : {std::pair(a, b), std::pair(b, a)}) {
            if (is_constant(egraph, y, 1.0)) equal.push_back(x);
            if (is_constant(egraph, y, 0.0)) equal.push_back(y);
        }
        break;
    case Op::Add:
        if (is_constant(egraph, b, 0.0)) equal.push_back(a);
        if (is_constant(egraph, a, 0.0)) equal.push_back(b);
        break;
    case Op::Subtract:
        if (is_constant(egraph, b, 0.0)) equal.push_back(a);
        if (same(egraph, a, b)) equal.push_back(egraph.constant(0.0));
        break;
    case Op::Lerp:
        if (same(egraph, a, b)) equal.push_back(a);
        break;
    default: break;
    }
}

constexpr EqualityRule rules[] = {
    {"distribute", "a·(b ± c) = a·b ± a·c", distribute},
    {"factor", "a·b ± a·c = a·(b ± c)", factor},
    {"factor-across", "(p + a·b) + a·c = p + a·(b + c)", factor_across},
    {"factor-alone", "a ± a·c = a·(1 ± c), a·c ± a = a·(c ± 1)", factor_alone},
    {"cancel", "(a + b) − a = b, (a − b) + b = a", cancel},
    {"expand-lerp", "lerp(a, b, t) = a·(1 − t) + b·t", expand_lerp},
    {"contract-lerp", "a·(1 − t) + b·t = lerp(a, b, t)", contract_lerp},
    {"complementary-weights", "a·c + b·t = lerp(a, b, t) for constants c + t = 1", complementary_weights},
    {"double-complement", "1 − (1 − x) = x", double_complement},
    {"complement-sum", "1 − (x + y) = (1 − x) − y", complement_sum},
    {"complement-difference", "1 − (x − y) = (1 − x) + y", complement_difference},
    {"associate-difference", "(x − y) + c = x + (c − y) for a constant c", associate_difference},
    {"signed-offset", "(x − y) + c = (x + (1 − y)) − (1 − c) for a constant c", signed_offset},
    {"hoist-scale", "(c·x)·y = c·(x·y), (c·x)·d = (c·d)·x for constants c, d", hoist_scale},
    {"lerp-to-one", "x + (1 − x)·y = lerp(y, 1, x)", lerp_to_one},
    {"reverse-subtraction", "a − b = (1 − b) − (1 − a)", reverse_subtraction},
    {"identities", "x·1 = x, x·0 = 0, x ± 0 = x, x − x = 0, lerp(a, a, t) = a, constants folded", identities},
};

} // namespace

std::span<const EqualityRule> equality_rules() { return rules; }

SaturationLog saturate(EGraph& egraph, const SaturationLimits& limits) {
    SaturationLog log;
    log.fired.assign(std::size(rules), 0);
    std::vector<ClassId> equal;
    while (log.rounds < limits.max_rounds) {
        ++log.rounds;
        const std::size_t nodes_before = egraph.node_count();
        // Matches are collected over the round's e-graph, then merged: a round sees the
        // classes as they were when it began.
        std::vector<std::tuple<ClassId, ClassId, std::size_t>> found;
        bool full = false;
        for (ClassId id : egraph.classes()) {
            const std::vector<Node> nodes = egraph.nodes(id);
            for (const Node& node : nodes) {
                for (std::size_t r = 0; r < std::size(rules); ++r) {
                    equal.clear();
                    rules[r].apply(egraph, id, node, equal);
                    for (ClassId other : equal) found.emplace_back(id, other, r);
                }
                full = egraph.node_count() > limits.max_nodes;
                if (full) break;
            }
            if (full) break;
        }
        bool changed = false;
        for (auto [id, other, r] : found)
            if (egraph.merge(id, other)) {
                ++log.fired[r];
                changed = true;
            }
        egraph.rebuild();
        if (!changed && egraph.node_count() == nodes_before) {
            log.saturated = true;
            break;
        }
        if (egraph.node_count() > limits.max_nodes) break;
    }
    log.nodes = egraph.node_count();
    log.classes = egraph.class_count();
    return log;
}

} // namespace passplan::compiler
