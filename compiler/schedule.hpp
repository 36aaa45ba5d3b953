#pragma once
// Scheduling: split an expression over passes joined by framebuffer blending, with copies
// to temporary textures where blending cannot express the tree.
//
// The framebuffer is the accumulator. After a sequence of passes it holds
//   F_n = blend_n(P_n, F_{n−1}),   F_1 = P_1,
// where every P_k is a stage chain (compiler/select.hpp) and every blend_k a blend form
// (compiler/blend_forms.hpp). A subexpression X that no chain and no blend form reaches is
// computed first, copied into a temporary texture T (a spill) and replaced by T.
//
// The search, for one channel group: best(E) is the cheapest of
//   1. one pass whose chain computes E;
//   2. best(F) then one blended pass, for every way of writing E = form(P, F) with P a chain:
//      sums and products are flattened and split into every pair of term subsets, lerps are
//      also tried expanded, x − y also as 1 − ((1 − x) + y) (two ADD-only blends);
//   3. best(X), a copy to T, then best(E[X := T]), for every proper subexpression X.
// Costs compare passes first, then copies, then temporaries alive at once, then rounding
// steps (stages, blends, copies), then error: how many intermediate framebuffer values may
// leave [0,1] by their value ranges (compiler/ranges.hpp) and be clamped — so of
// (A + B) − C and (A − C) + B the order whose partial sums stay in range wins. With at most `exhaustive_operations` operations every
// alternative is tried (memoised on the hash-consed node), so the result is the minimum
// over all these plans, unless the search takes more than `search_budget` steps (blends and
// spills tried); larger expressions, and the rest of a search past its budget, are scheduled
// greedily in the order above (first feasible split, the last term as the pass, spilling an
// operand), which is linear in their size. Sums and products flatten into at most 16 terms,
// so a shared subexpression never expands into its tree.
//
// Shared values (a node two nodes read, as `let` gives): the exhaustive search tries spilling
// them first. A greedy schedule is also planned a second way — every shared value that no
// single chain computes is scheduled once, in topological order with the shared values below
// it already in temporaries, and copied; the root last — and the cheaper of the two plans is
// kept. A temporary is alive from its copy to the last piece that reads it, so a let-chain
// needs one temporary at any depth.
//
// RGB and alpha are scheduled apart; assemble (compiler/assemble.hpp) then lets them share passes.

#include "compiler/blend_forms.hpp"
#include "compiler/channel_group.hpp"
#include "compiler/ir.hpp"
#include "compiler/ranges.hpp"
#include "compiler/schedule_step.hpp"
#include "compiler/step_sequence.hpp"
#include "compiler/select.hpp"
#include "compiler/target.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace passplan::compiler {

struct ScheduleCost {
    int passes = 0;
    int copies = 0;
    int temporaries = 0;    // alive at once
    int rounding_steps = 0; // stages + blended passes + copies
    int saturation_risks = 0; // framebuffer states whose value may leave [0,1] before the end

    friend auto operator<=>(const ScheduleCost&, const ScheduleCost&) = default;
};

struct Schedule {
    std::vector<HalfStep> steps;
    ScheduleCost cost;
};

// What the search minimises first. Time: passes, copies, temporaries, rounding steps, then
// saturation risks (the order above). Error: saturation risks and rounding steps first, then
// passes, copies and temporaries — plans that round and clamp less, even if they take longer.
enum class ScheduleObjective : std::uint8_t { Time, Error };

// True when `a` is cheaper than `b` under `objective`.
bool cheaper(const ScheduleCost& a, const ScheduleCost& b, ScheduleObjective objective);

struct ScheduleOptions {
    int exhaustive_operations = 12;
    int search_budget = 20000; // steps of the exhaustive search before it turns greedy
    // Steps of any search before it gives up. Found plans take hundreds or thousands of steps;
    // a search that cannot succeed may try exponentially many forms of a long product.
    int search_limit = 200000;
    RangeFacts facts; // what is known of the inputs' values (default: every input in [0,1])
    ScheduleObjective objective = ScheduleObjective::Time;
    // Whether RGB may blend by the pass's own alpha (SRC_ALPHA factors). Such a pass leaves
    // no alpha for the alpha group to blend its own way, so compile() also plans without them.
    bool source_alpha_forms = true;
};

// Counts the operations (non-leaf nodes) reachable from `node`.
int operation_count(const ir::Graph& graph, ir::NodeId node);

class Scheduler {
public:
    Scheduler(ir::Graph& graph, const Target& target, ScheduleOptions options = {});

    // The cheapest schedule leaving `node`'s value (in `group`) in the framebuffer, or
    // nullopt when the target cannot compute it.
    std::optional<Schedule> schedule(ir::NodeId node, ChannelGroup group);

    // For a node that cannot be scheduled: the smallest subexpression that cannot, and why.
    std::pair<ir::NodeId, std::string> explain_failure(ir::NodeId node, ChannelGroup group);

    Selector& selector() { return selector_; }

    // True when the last schedule() ran out of its search budget and finished greedily: the
    // plan is feasible but may not be the cheapest.
    bool search_was_cut() const { return search_cut_; }
    // The blends and spills the last schedule() tried.
    int search_steps() const { return search_steps_; }
    // Whether the last schedule() stopped at the search limit without a plan.
    bool search_gave_up() const { return gave_up_; }

private:
    struct Decomposition {
        BlendForm form;
        ir::NodeId source;
        ir::NodeId destination;
        std::optional<ir::NodeId> source_alpha; // alpha-group node giving P's alpha
    };

    ir::Graph& graph_;
    const Target& target_;
    ScheduleOptions options_;
    Selector selector_;
    bool exhaustive_ = true;
    bool search_cut_ = false;
    int search_steps_ = 0;
    bool gave_up_ = false;
    // A schedule under search: its steps are shared with the memo's.
    struct Partial {
        StepSequence steps;
        ScheduleCost cost;
    };

    std::map<std::pair<ir::NodeId, ChannelGroup>, std::optional<Partial>> memo_;
    static void append(Partial& schedule, const Partial& more);
    std::set<std::pair<ir::NodeId, ChannelGroup>> in_progress_;
    std::map<ir::NodeId, int> textures_read_;

    std::optional<Partial> best(ir::NodeId node, ChannelGroup group);
    void count_search_step();
    std::vector<Decomposition> decompositions(ir::NodeId node, ChannelGroup group);
    std::vector<ir::NodeId> alternatives(ir::NodeId node, ChannelGroup group);
    std::vector<ir::NodeId> spill_candidates(ir::NodeId node, ChannelGroup group);
    bool fits_alone(const PassHalf& pass, ChannelGroup group) const;
    std::optional<Partial> with_blend(const Decomposition& decomposition, ir::NodeId node, ChannelGroup group,
                                      const std::optional<Partial>& to_beat);
    // Every pass reads at most texture_units textures, and every texture the value depends on
    // is read by some pass: a bound the search prunes with.
    int passes_lower_bound(ir::NodeId node);
    std::optional<Partial> with_spill(ir::NodeId node, ir::NodeId spilled, ChannelGroup group,
                                      const std::optional<Partial>& to_beat);

    // Node builders that fold the trivial cases (x + 0, 1·x, one-term sums) as they build.
    ir::NodeId sum(const std::vector<std::pair<ir::NodeId, bool>>& signed_terms);
    ir::NodeId product(const std::vector<ir::NodeId>& factors);
    ir::NodeId complement(ir::NodeId node);
    // `node` with every key of `replacements` below it replaced by its value.
    ir::NodeId substitute_all(ir::NodeId node, const std::map<ir::NodeId, ir::NodeId>& replacements,
                              std::map<ir::NodeId, ir::NodeId>& done);
    // Every value below `node` that two nodes read, unless one chain computes it, scheduled
    // once and copied into a temporary, in topological order, then `node` over them.
    std::optional<Partial> schedule_shared_once(ir::NodeId node, ChannelGroup group);
};

// The name of the temporary texture that holds `value` once it is spilled.
std::string temporary_name(ir::NodeId value);

} // namespace passplan::compiler
