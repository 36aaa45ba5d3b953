#pragma once
// ranges: interval bounds on the exact real value of every node, channel by channel.
//
// Why: a fixed-function unit clamps its output to [0,1], so an intermediate value that can
// leave [0,1] is a saturation error waiting to happen. Selection and scheduling use the bounds
// to pick evaluation orders that stay inside (`(A + B) − C` may saturate where `(A − C) + B`
// does not), to know when a clamp changes nothing, and to flag where saturation is
// unavoidable. Like Halide's bounds inference, this is an analysis other passes call.
//
// Inputs (textures, `color`) lie in [0,1] unless RangeFacts say otherwise (a known constant
// or a narrower interval, e.g. from a scene). Every bound is sound for all inputs within
// their ranges: +, −, min, max, swizzle and constants are exact interval arithmetic; ·,
// lerp and each term of dot3 are multilinear, so their bounds are taken at the corners of
// the operand box and are the tightest possible for independent operands (x·x and
// dot3(x, x) are squares, bounded as such). Endpoints are computed in double precision.

#include "compiler/interval.hpp"
#include "compiler/ir.hpp"

#include <array>
#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace passplan::compiler {

using ChannelRanges = std::array<Interval, 4>; // r, g, b, a
using ChannelMask = std::array<bool, 4>;       // which channels matter
inline constexpr ChannelMask all_channels{true, true, true, true};

// Whether any channel in `mask` may leave [0,1].
bool may_saturate(const ChannelRanges& ranges, ChannelMask mask = all_channels);

// What is known about the inputs. Key: a texture's name, or "color" for the primary colour.
struct RangeFacts {
    std::map<std::string, ChannelRanges> inputs;

    RangeFacts& set(const std::string& name, Interval every_channel);
    RangeFacts& set_channels(const std::string& name, const ChannelRanges& ranges);
    RangeFacts& set_constant(const std::string& name, const ir::Vec4& value);
};

// The bounds of every node of `graph`, indexed by node id.
std::vector<ChannelRanges> ranges(const ir::Graph& graph, const RangeFacts& facts = {});

// Bounds the nodes added to `graph` since `computed` was filled (ids computed.size() and up),
// for passes that grow the graph as they go.
void extend_ranges(const ir::Graph& graph, std::vector<ChannelRanges>& computed, const RangeFacts& facts = {});

// --- evaluation orders of sums -----------------------------------------------------------

// One term of a sum of differences: `node`, added or subtracted.
struct SignedTerm {
    ir::NodeId node = 0;
    bool subtract = false;

    friend bool operator==(const SignedTerm&, const SignedTerm&) = default;
};

// The terms of the tree of Add and Subtract nodes rooted at `root`, left to right, signs
// resolved: (A + B) − (C − D) → +A, +B, −C, +D. A root that is neither is one term.
std::vector<SignedTerm> sum_terms(const ir::Graph& graph, ir::NodeId root);

// An order in which to evaluate a sum, left to right: ((t0 ± t1) ± t2) ± …
struct SumOrder {
    std::vector<SignedTerm> terms;
    // The bounds of each partial sum t0, t0 ± t1, …; the last is the whole sum.
    std::vector<ChannelRanges> partial_sums;
    // How many partial sums before the whole stay within [0,1] in the channels asked for.
    std::size_t safe_partial_sums = 0;
    // Every partial sum before the whole stays within [0,1]: no unit clamps on the way.
    bool saturation_free = false;
    // The whole sum may leave [0,1]: its own unit clamps, whatever the order.
    bool result_may_saturate = false;
};

// Sums with at most this many terms are searched exhaustively; longer ones greedily.
inline constexpr std::size_t max_exhaustive_sum_terms = 20;

// An order whose every partial sum before the whole stays within [0,1] (a saturation-free
// order) if one exists; otherwise one that keeps the longest run of leading partial sums
// within [0,1], so the caller can report where saturation is unavoidable. Among equals the
// order closest to the given one is kept. `node_ranges` comes from ranges().
SumOrder order_sum(std::span<const SignedTerm> terms, const std::vector<ChannelRanges>& node_ranges,
                   ChannelMask mask = all_channels);

} // namespace passplan::compiler
