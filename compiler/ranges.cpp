#include "compiler/ranges.hpp"

#include <algorithm>
#include <cstdint>

namespace passplan::compiler {

using ir::Node;
using ir::NodeId;
using ir::Op;

bool may_saturate(const ChannelRanges& ranges, ChannelMask mask) {
    for (std::size_t i = 0; i < 4; ++i)
        if (mask[i] && may_saturate(ranges[i])) return true;
    return false;
}

RangeFacts& RangeFacts::set(const std::string& name, Interval every_channel) {
    inputs[name] = {every_channel, every_channel, every_channel, every_channel};
    return *this;
}

RangeFacts& RangeFacts::set_channels(const std::string& name, const ChannelRanges& ranges) {
    inputs[name] = ranges;
    return *this;
}

RangeFacts& RangeFacts::set_constant(const std::string& name, const ir::Vec4& value) {
    ChannelRanges ranges;
    for (std::size_t i = 0; i < 4; ++i) ranges[i] = point(value[i]);
    inputs[name] = ranges;
    return *this;
}

std::vector<ChannelRanges> ranges(const ir::Graph& graph, const RangeFacts& facts) {
    std::vector<ChannelRanges> result;
    extend_ranges(graph, result, facts);
    return result;
}

void extend_ranges(const ir::Graph& graph, std::vector<ChannelRanges>& result, const RangeFacts& facts) {
    const NodeId first = NodeId(result.size());
    result.resize(graph.size());
    auto input = [&](const std::string& key) {
        auto found = facts.inputs.find(key);
        return found != facts.inputs.end() ? found->second : ChannelRanges{unit_interval, unit_interval, unit_interval, unit_interval};
    };
    // Ids are topological: every operand is bounded before its users.
    for (NodeId id = first; id < graph.size(); ++id) {
        const Node& node = graph[id];
        const ChannelRanges& a = result[node.operands[0]];
        const ChannelRanges& b = result[node.operands[1]];
        const ChannelRanges& t = result[node.operands[2]];
        bool same_operands = node.operands[0] == node.operands[1];
        ChannelRanges& out = result[id];
        switch (node.op) {
        case Op::Texture: out = input(node.name); break;
        case Op::PrimaryColor: out = input("color"); break;
        case Op::Constant:
            for (std::size_t i = 0; i < 4; ++i) out[i] = point(node.value[i]);
            break;
        case Op::Dot3: {
            Interval sum{0, 0};
            for (std::size_t i = 0; i < 3; ++i) {
                Interval centred_a = a[i] - point(0.5), centred_b = b[i] - point(0.5);
                sum = sum + (same_operands ? square(centred_a) : centred_a * centred_b);
            }
            out.fill(Interval{4 * sum.lo, 4 * sum.hi});
            break;
        }
        case Op::Swizzle:
            for (std::size_t i = 0; i < 4; ++i) out[i] = a[node.pattern[i]];
            break;
        default:
            for (std::size_t i = 0; i < 4; ++i) {
                switch (node.op) {
                case Op::Add: out[i] = a[i] + b[i]; break;
                case Op::Subtract: out[i] = same_operands ? Interval{0, 0} : a[i] - b[i]; break;
                case Op::Multiply: out[i] = same_operands ? square(a[i]) : a[i] * b[i]; break;
                case Op::Lerp: out[i] = lerp(a[i], b[i], t[i]); break;
                case Op::Min: out[i] = {std::min(a[i].lo, b[i].lo), std::min(a[i].hi, b[i].hi)}; break;
                case Op::Max: out[i] = {std::max(a[i].lo, b[i].lo), std::max(a[i].hi, b[i].hi)}; break;
                default: break;
                }
            }
        }
    }
}

// --- sums --------------------------------------------------------------------------------

std::vector<SignedTerm> sum_terms(const ir::Graph& graph, NodeId root) {
    std::vector<SignedTerm> terms;
    // An explicit stack: sums of thousands of terms nest that deep. Right operands are
    // pushed first so that terms come out left to right.
    std::vector<SignedTerm> pending{{root, false}};
    while (!pending.empty()) {
        SignedTerm term = pending.back();
        pending.pop_back();
        const Node& node = graph[term.node];
        if (node.op == Op::Add || node.op == Op::Subtract) {
            bool right_subtracted = term.subtract != (node.op == Op::Subtract);
            pending.push_back({node.operands[1], right_subtracted});
            pending.push_back({node.operands[0], term.subtract});
        } else {
            terms.push_back(term);
        }
    }
    return terms;
}

namespace {

ChannelRanges add_term(const ChannelRanges& partial, const ChannelRanges& term, bool subtract) {
    ChannelRanges result;
    for (std::size_t i = 0; i < 4; ++i) result[i] = subtract ? partial[i] - term[i] : partial[i] + term[i];
    return result;
}

// Depth-first search over which terms are summed so far. Whether a partial sum stays in
// [0,1] depends only on that set, not on its order, so a set from which no safe completion
// exists is remembered and never tried again: at most 2^n sets for n terms.
class SumSearch {
public:
    SumSearch(std::span<const SignedTerm> terms, const std::vector<ChannelRanges>& node_ranges, ChannelMask mask)
        : terms_(terms), mask_(mask), dead_(std::size_t(1) << terms.size(), false) {
        for (const SignedTerm& term : terms) term_ranges_.push_back(node_ranges[term.node]);
    }

    // Indices into terms: a safe order if one exists, else the longest safe start found.
    std::vector<std::size_t> run() {
        std::vector<std::size_t> path;
        search(0, ChannelRanges{}, path);
        return found_ ? path : best_;
    }

private:
    std::span<const SignedTerm> terms_;
    ChannelMask mask_;
    std::vector<ChannelRanges> term_ranges_;
    std::vector<bool> dead_;
    std::vector<std::size_t> best_;
    bool found_ = false;

    bool search(std::uint32_t used, const ChannelRanges& partial, std::vector<std::size_t>& path) {
        if (path.size() > best_.size()) best_ = path;
        // The whole sum is not a partial sum: once n − 1 terms are in, any last term will do.
        if (path.size() + 1 >= terms_.size()) {
            found_ = true;
            return true;
        }
        for (std::size_t i = 0; i < terms_.size(); ++i) {
            std::uint32_t bit = std::uint32_t(1) << i;
            if ((used & bit) || dead_[used | bit]) continue;
            ChannelRanges next = add_term(partial, term_ranges_[i], terms_[i].subtract);
            if (may_saturate(next, mask_)) continue;
            path.push_back(i);
            if (search(used | bit, next, path)) return true;
            path.pop_back();
        }
        dead_[used] = true;
        return false;
    }
};

// For long sums: add, in the given order, the first term that keeps the partial sum safe.
std::vector<std::size_t> greedy_order(std::span<const SignedTerm> terms, const std::vector<ChannelRanges>& node_ranges,
                                      ChannelMask mask) {
    std::vector<std::size_t> path;
    std::vector<bool> used(terms.size(), false);
    ChannelRanges partial{};
    while (path.size() + 1 < terms.size()) {
        bool extended = false;
        for (std::size_t i = 0; i < terms.size() && !extended; ++i) {
            if (used[i]) continue;
            ChannelRanges next = add_term(partial, node_ranges[terms[i].node], terms[i].subtract);
            if (may_saturate(next, mask)) continue;
            used[i] = true;
            path.push_back(i);
            partial = next;
            extended = true;
        }
        if (!extended) break;
    }
    return path;
}

} // namespace

SumOrder order_sum(std::span<const SignedTerm> terms, const std::vector<ChannelRanges>& node_ranges,
                   ChannelMask mask) {
    std::vector<std::size_t> start = terms.size() <= max_exhaustive_sum_terms
                                         ? SumSearch(terms, node_ranges, mask).run()
                                         : greedy_order(terms, node_ranges, mask);
    // Complete the order with the remaining terms, in their given order.
    std::vector<bool> placed(terms.size(), false);
    for (std::size_t i : start) placed[i] = true;
    for (std::size_t i = 0; i < terms.size(); ++i)
        if (!placed[i]) start.push_back(i);

    SumOrder order;
    ChannelRanges partial{};
    bool safe_so_far = true;
    for (std::size_t k = 0; k < start.size(); ++k) {
        const SignedTerm& term = terms[start[k]];
        order.terms.push_back(term);
        partial = add_term(partial, node_ranges[term.node], term.subtract);
        order.partial_sums.push_back(partial);
        if (k + 1 < start.size()) {
            safe_so_far = safe_so_far && !may_saturate(partial, mask);
            if (safe_so_far) ++order.safe_partial_sums;
        }
    }
    order.saturation_free = terms.empty() || order.safe_partial_sums + 1 == terms.size();
    order.result_may_saturate = !terms.empty() && may_saturate(partial, mask);
    return order;
}

} // namespace passplan::compiler
