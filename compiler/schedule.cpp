#include "compiler/schedule.hpp"

#include "compiler/pass_builder.hpp"

#include <algorithm>
#include <functional>
#include <tuple>

namespace passplan::compiler {

using ir::NodeId;
using ir::Op;

std::string temporary_name(NodeId value) { return "$" + std::to_string(value); }

int operation_count(const ir::Graph& graph, NodeId node) {
    const std::vector<NodeId> below = ir::nodes_below(graph, node);
    return int(std::count_if(below.begin(), below.end(), [&](NodeId id) { return ir::arity(graph[id].op) > 0; }));
}

Scheduler::Scheduler(ir::Graph& graph, const Target& target, ScheduleOptions options)
    : graph_(graph), target_(target), options_(options), selector_(graph, target, options.facts) {}

// --- node builders ----------------------------------------------------------------------

NodeId Scheduler::sum(const std::vector<std::pair<NodeId, bool>>& signed_terms) {
    std::optional<NodeId> positive, negative;
    for (auto [term, is_positive] : signed_terms) {
        auto& total = is_positive ? positive : negative;
        total = total ? graph_.binary(Op::Add, *total, term) : term;
    }
    if (!negative) return positive ? *positive : graph_.constant(0.0);
    return graph_.binary(Op::Subtract, positive ? *positive : graph_.constant(0.0), *negative);
}

NodeId Scheduler::product(const std::vector<NodeId>& factors) {
    std::optional<NodeId> total;
    for (NodeId factor : factors) total = total ? graph_.binary(Op::Multiply, *total, factor) : factor;
    return total ? *total : graph_.constant(1.0);
}

NodeId Scheduler::complement(NodeId node) {
    const ir::Node& n = graph_[node];
    if (n.op == Op::Subtract && graph_[n.operands[0]].op == Op::Constant &&
        graph_[n.operands[0]].value == ir::Vec4{1, 1, 1, 1})
        return n.operands[1];
    if (n.op == Op::Constant) {
        ir::Vec4 value = n.value;
        for (double& channel : value) channel = 1.0 - channel;
        return graph_.constant(value);
    }
    return graph_.binary(Op::Subtract, graph_.constant(1.0), node);
}

NodeId Scheduler::substitute_all(NodeId node, const std::map<NodeId, NodeId>& replacements,
                                 std::map<NodeId, NodeId>& done) {
    if (auto found = replacements.find(node); found != replacements.end()) return found->second;
    if (auto found = done.find(node); found != done.end()) return found->second;
    ir::Node copy = graph_[node];
    bool changed = false;
    for (int k = 0; k < ir::arity(copy.op); ++k) {
        NodeId operand = copy.operands[std::size_t(k)];
        NodeId replaced = substitute_all(operand, replacements, done);
        changed |= replaced != operand;
        copy.operands[std::size_t(k)] = replaced;
    }
    NodeId result = changed ? graph_.add(std::move(copy), graph_.location(node)) : node;
    done.emplace(node, result);
    return result;
}

// --- decompositions ---------------------------------------------------------------------

// A sum or product is flattened into at most this many terms, and never through a square
// (x + x, x·x): a chain of squares (let t1 = t0·t0; let t2 = t1·t1; …) would otherwise expand
// into exponentially many terms, where spilling its shared values is what the plan needs.
// Past the limit a sum splits into its two operands only, and a product into a subtree and
// the factors nearest its leaves (collect_factors).
constexpr std::size_t max_flattened_terms = 16;

static bool is_square(const ir::Node& n) { return n.operands[0] == n.operands[1]; }

static bool collect_terms_into(const ir::Graph& graph, NodeId node, bool positive,
                               std::vector<std::pair<NodeId, bool>>& terms, bool root = false) {
    const ir::Node& n = graph[node];
    if ((n.op == Op::Add || n.op == Op::Subtract) && (root || !is_square(n))) {
        return collect_terms_into(graph, n.operands[0], positive, terms) &&
               collect_terms_into(graph, n.operands[1], n.op == Op::Add ? positive : !positive, terms);
    }
    terms.emplace_back(node, positive);
    return terms.size() <= max_flattened_terms;
}

// The terms of a sum; `operands_only` when it was too long to flatten.
static std::vector<std::pair<NodeId, bool>> collect_terms(const ir::Graph& graph, NodeId node, bool& operands_only) {
    std::vector<std::pair<NodeId, bool>> terms;
    operands_only = !collect_terms_into(graph, node, true, terms, true);
    if (!operands_only) return terms;
    const ir::Node& n = graph[node];
    return {{n.operands[0], true}, {n.operands[1], n.op == Op::Add}};
}

static bool collect_factors_into(const ir::Graph& graph, NodeId node, std::vector<NodeId>& factors,
                                 bool root = false) {
    const ir::Node& n = graph[node];
    if (n.op == Op::Multiply && (root || !is_square(n)))
        return collect_factors_into(graph, n.operands[0], factors) && collect_factors_into(graph, n.operands[1], factors);
    factors.push_back(node);
    return factors.size() <= max_flattened_terms;
}

// The factors of a product. Past max_flattened_terms, the factors nearest the leaves are
// expanded first and what is left whole comes first: a chain of 40 textures is one subtree of
// 25 and the last 15, a pass's worth of which the splits take from the end.
static std::vector<NodeId> collect_factors(const ir::Graph& graph, NodeId node, bool& operands_only) {
    std::vector<NodeId> factors;
    operands_only = false;
    if (collect_factors_into(graph, node, factors, true)) return factors;
    auto expands = [&](NodeId id) { return graph[id].op == Op::Multiply && !is_square(graph[id]); };
    factors = {graph[node].operands[0], graph[node].operands[1]};
    for (std::size_t i = 0; i < factors.size() && factors.size() < max_flattened_terms;) {
        if (!expands(factors[i])) {
            ++i;
            continue;
        }
        const ir::Node& n = graph[factors[i]];
        factors[i] = n.operands[0];
        factors.insert(factors.begin() + std::ptrdiff_t(i) + 1, n.operands[1]);
    }
    std::stable_partition(factors.begin(), factors.end(), expands);
    return factors;
}

// The node whose alpha a uniform RGB factor reads: s for s.aaa, the constant itself for a
// constant that is the same in r, g and b.
static std::optional<NodeId> alpha_source_of(ir::Graph& graph, NodeId factor) {
    const ir::Node& n = graph[factor];
    if (n.op == Op::Swizzle && n.pattern[0] == 3 && n.pattern[1] == 3 && n.pattern[2] == 3) return n.operands[0];
    if (n.op == Op::Constant) {
        if (auto value = uniform_value(n.value, ChannelGroup::Rgb)) return graph.constant(*value);
    }
    return std::nullopt;
}

// Every proper non-empty subset of n items, fewest items first and, among equals, the later
// items first: the pass then takes the end of a sum and the framebuffer keeps its start,
// so plans follow the order the expression was written in.
static std::vector<std::vector<bool>> proper_subsets(std::size_t count) {
    std::vector<std::uint32_t> masks;
    for (std::uint32_t mask = 1; mask + 1 < (1u << count); ++mask) masks.push_back(mask);
    std::stable_sort(masks.begin(), masks.end(), [](std::uint32_t a, std::uint32_t b) {
        int pa = __builtin_popcount(a), pb = __builtin_popcount(b);
        return pa != pb ? pa < pb : a > b;
    });
    std::vector<std::vector<bool>> subsets;
    for (std::uint32_t mask : masks) {
        std::vector<bool> selected(count);
        for (std::size_t i = 0; i < count; ++i) selected[i] = mask >> i & 1u;
        subsets.push_back(std::move(selected));
    }
    return subsets;
}

// The last `how_many` of `count` items.
static std::vector<bool> last_selected(std::size_t count, std::size_t how_many) {
    std::vector<bool> selected(count, false);
    for (std::size_t i = count - std::min(count, how_many); i < count; ++i) selected[i] = true;
    return selected;
}

// Sums and products of at most this many terms try every subset of terms as the pass: 3^n
// blends over the whole search. Longer ones try every suffix, so that the rest is always a
// prefix and the search stays quadratic in the number of terms.
constexpr std::size_t max_subset_terms = 7;

// The ways a flattened sum or product of `count` terms is split into the pass (selected)
// and the framebuffer (the rest). Greedy: the last `greedy_suffixes` lengths, longest first. A node too long
// to flatten is split into its two operands, either of which may be the pass.
static std::vector<std::vector<bool>> term_splits(std::size_t count, bool exhaustive, std::size_t greedy_suffixes,
                                                  bool operands_only) {
    if (count < 2) return {};
    if (operands_only || (exhaustive && count <= max_subset_terms)) return proper_subsets(count);
    std::vector<std::vector<bool>> splits;
    if (exhaustive) {
        for (std::size_t length = 1; length < count; ++length) splits.push_back(last_selected(count, length));
        return splits;
    }
    // Greedy takes the first split that plans, so the longest first: a pass takes as many
    // terms as its units can, not one at a time.
    for (std::size_t length = std::min(count - 1, greedy_suffixes); length >= 1; --length)
        splits.push_back(last_selected(count, length));
    return splits;
}

std::vector<Scheduler::Decomposition> Scheduler::decompositions(NodeId node, ChannelGroup group) {
    std::vector<Decomposition> result;
    const ir::Node n = graph_[node];
    auto add = [&](BlendForm form, NodeId source, NodeId destination, std::optional<NodeId> source_alpha = {}) {
        if (source == node || destination == node) return;
        if (uses_source_alpha(form) && !options_.source_alpha_forms) return;
        // A part that clamps for nearly every input loses what the whole keeps.
        if ((selector_.surely_saturates_in(source, group) || selector_.surely_saturates_in(destination, group)) &&
            !selector_.surely_saturates_in(node, group))
            return;
        if (realizations(form, group, target_).empty()) return;
        result.push_back(Decomposition{form, source, destination, source_alpha});
    };

    if (n.op == Op::Add || n.op == Op::Subtract) {
        bool operands_only = false;
        const std::vector<std::pair<NodeId, bool>> terms = collect_terms(graph_, node, operands_only);
        const std::size_t count = terms.size();
        auto split = [&](const std::vector<bool>& selected) {
            std::vector<std::pair<NodeId, bool>> chosen, rest;
            for (std::size_t i = 0; i < count; ++i) (selected[i] ? chosen : rest).push_back(terms[i]);
            auto has_positive = [](const auto& list) {
                return std::any_of(list.begin(), list.end(), [](const auto& term) { return term.second; });
            };
            auto negated = [](auto list) {
                for (auto& term : list) term.second = !term.second;
                return list;
            };
            if (has_positive(chosen) && has_positive(rest)) {
                add(BlendForm::Add, sum(chosen), sum(rest));
                // Without (ONE, ONE), (SRC_ALPHA, ONE) adds a pass whose alpha is 1, as
                // units of RGB-bound textures keep a primary alpha of 1 (M3G's ALPHA_ADD).
                if (group == ChannelGroup::Rgb && !graph_.rgb_inputs.empty() &&
                    realizations(BlendForm::Add, group, target_).empty())
                    add(BlendForm::AddTimesSourceAlpha, sum(chosen), sum(rest), graph_.constant(1.0));
                // F + P·s.aaa: one term scaled by a uniform factor is (SRC_ALPHA, ONE).
                if (group == ChannelGroup::Rgb && chosen.size() == 1 && chosen[0].second &&
                    graph_[chosen[0].first].op == Op::Multiply) {
                    const ir::Node term = graph_[chosen[0].first]; // a copy: the builders below grow the graph
                    for (int k = 0; k < 2; ++k) {
                        if (auto alpha = alpha_source_of(graph_, term.operands[std::size_t(k)]))
                            add(BlendForm::AddTimesSourceAlpha, term.operands[std::size_t(1 - k)], sum(rest), alpha);
                    }
                }
            }
            // F − P and P − F when the target has the subtracting equations.
            if (!has_positive(chosen) && has_positive(rest))
                add(BlendForm::DestinationMinusSource, sum(negated(chosen)), sum(rest));
            if (has_positive(chosen) && !has_positive(rest) && !rest.empty())
                add(BlendForm::SourceMinusDestination, sum(chosen), sum(negated(rest)));
        };
        for (const auto& selected : term_splits(count, exhaustive_, 2, operands_only)) split(selected);
        // x − y = 1 − ((1 − x) + y): two ADD-only blends, the second (1 − DST_COLOR, ZERO).
        if (n.op == Op::Subtract) {
            NodeId inner = is_constant(graph_, n.operands[0], group, 1.0)
                               ? n.operands[1]
                               : graph_.binary(Op::Add, complement(n.operands[0]), n.operands[1]);
            add(BlendForm::ComplementOfDestination, graph_.constant(1.0), inner);
        }
    }

    if (n.op == Op::Multiply) {
        bool operands_only = false;
        const std::vector<NodeId> factors = collect_factors(graph_, node, operands_only);
        const std::size_t count = factors.size();
        auto split = [&](const std::vector<bool>& selected, const std::vector<NodeId>& list, BlendForm form) {
            std::vector<NodeId> chosen, rest;
            for (std::size_t i = 0; i < list.size(); ++i) (selected[i] ? chosen : rest).push_back(list[i]);
            add(form, product(chosen), product(rest));
        };
        // Greedy, the pass takes the last k factors for every k a pass can multiply (its units,
        // and the colour or a constant beside them): one factor a pass would waste the units.
        const std::size_t greedy_factors = std::size_t(target_.texture_units) + 1;
        auto splits = [&](const std::vector<NodeId>& list, BlendForm form) {
            for (const auto& selected : term_splits(list.size(), exhaustive_, greedy_factors, operands_only))
                split(selected, list, form);
        };
        splits(factors, BlendForm::Multiply);
        for (std::size_t i = 0; i < count; ++i) {
            std::vector<NodeId> others = factors;
            others.erase(others.begin() + std::ptrdiff_t(i));
            const ir::Node factor = graph_[factors[i]]; // a copy: product() grows the graph
            // 2·P·F: (DST_COLOR, SRC_COLOR).
            if (is_constant(graph_, factors[i], group, 2.0)) splits(others, BlendForm::TwiceProduct);
            // P·(1 − F) and F·(1 − P).
            if (factor.op == Op::Subtract && is_constant(graph_, factor.operands[0], group, 1.0)) {
                add(BlendForm::ComplementOfDestination, product(others), factor.operands[1]);
                if (!others.empty()) add(BlendForm::ComplementOfSource, factor.operands[1], product(others));
            }
        }
    }

    if (n.op == Op::Lerp && group == ChannelGroup::Rgb) {
        if (auto alpha = alpha_source_of(graph_, n.operands[2]))
            add(BlendForm::LerpBySourceAlpha, n.operands[1], n.operands[0], alpha);
    }
    if (n.op == Op::Min || n.op == Op::Max) {
        BlendForm form = n.op == Op::Min ? BlendForm::Minimum : BlendForm::Maximum;
        add(form, n.operands[0], n.operands[1]);
        add(form, n.operands[1], n.operands[0]);
    }
    return result;
}

std::vector<NodeId> Scheduler::alternatives(NodeId node, ChannelGroup) {
    const ir::Node n = graph_[node];
    std::vector<NodeId> result;
    if (n.op == Op::Lerp) {
        // lerp(a, b, t) = a·(1 − t) + b·t
        NodeId a_part = graph_.binary(Op::Multiply, n.operands[0], complement(n.operands[2]));
        NodeId b_part = graph_.binary(Op::Multiply, n.operands[1], n.operands[2]);
        result.push_back(graph_.binary(Op::Add, a_part, b_part, graph_.location(node)));
    }
    return result;
}

// The operations below `node` (itself excluded) that more than one node below it reads: the
// values a plan computes once into a temporary rather than once per use. Largest first, so
// that spilling the outermost shared value leaves the rest to its own schedule.
static std::vector<NodeId> shared_operations(const ir::Graph& graph, NodeId node) {
    const std::vector<NodeId> below = ir::nodes_below(graph, node);
    std::map<NodeId, int> readers;
    for (NodeId id : below) {
        const ir::Node& n = graph[id];
        for (int k = 0; k < ir::arity(n.op); ++k) {
            // An operand read twice by one node (x·x) counts as shared too: it is one value used twice.
            readers[n.operands[std::size_t(k)]] += 1;
        }
    }
    std::vector<NodeId> shared;
    for (auto [id, count] : readers)
        if (count > 1 && id != node && ir::arity(graph[id].op) > 0) shared.push_back(id);
    std::stable_sort(shared.begin(), shared.end(), [](NodeId a, NodeId b) { return a > b; }); // ids are topological
    return shared;
}

std::vector<NodeId> Scheduler::spill_candidates(NodeId node, ChannelGroup) {
    // Shared values first: a plan that spills one computes it once for all its readers, where
    // any other choice computes it once per reader, which doubles with every level of sharing.
    std::vector<NodeId> result = shared_operations(graph_, node);
    auto add = [&](NodeId id) {
        if (std::find(result.begin(), result.end(), id) == result.end()) result.push_back(id);
    };
    if (exhaustive_) {
        for (NodeId id : ir::nodes_below(graph_, node))
            if (id != node && ir::arity(graph_[id].op) > 0) add(id);
        return result;
    }
    // Greedy: the operands only (shared values are computed once by schedule_shared_once).
    result.clear();
    const ir::Node& n = graph_[node];
    std::vector<NodeId> operands;
    for (int k = 0; k < ir::arity(n.op); ++k) {
        NodeId operand = n.operands[std::size_t(k)];
        if (ir::arity(graph_[operand].op) > 0) operands.push_back(operand);
    }
    std::stable_sort(operands.begin(), operands.end(), [&](NodeId a, NodeId b) {
        return operation_count(graph_, a) > operation_count(graph_, b);
    });
    for (NodeId operand : operands) add(operand);
    return result;
}

// --- the search -------------------------------------------------------------------------

bool cheaper(const ScheduleCost& a, const ScheduleCost& b, ScheduleObjective objective) {
    if (objective == ScheduleObjective::Time) return a < b;
    return std::tie(a.saturation_risks, a.rounding_steps, a.passes, a.copies, a.temporaries) <
           std::tie(b.saturation_risks, b.rounding_steps, b.passes, b.copies, b.temporaries);
}

void Scheduler::append(Partial& schedule, const Partial& more) {
    schedule.steps = StepSequence::concat(schedule.steps, more.steps);
    schedule.cost.passes += more.cost.passes;
    schedule.cost.copies += more.cost.copies;
    schedule.cost.rounding_steps += more.cost.rounding_steps;
    schedule.cost.saturation_risks += more.cost.saturation_risks;
    schedule.cost.temporaries = std::max(schedule.cost.temporaries, more.cost.temporaries);
}

void Scheduler::count_search_step() {
    if (++search_steps_ > options_.search_budget && exhaustive_) {
        exhaustive_ = false;
        search_cut_ = true;
    }
    if (search_steps_ > options_.search_limit) gave_up_ = true;
}

int Scheduler::passes_lower_bound(NodeId node) {
    auto found = textures_read_.find(node);
    if (found == textures_read_.end()) {
        const std::vector<NodeId> below = ir::nodes_below(graph_, node);
        int textures = int(std::count_if(below.begin(), below.end(), [&](NodeId id) { return graph_[id].op == Op::Texture; }));
        found = textures_read_.emplace(node, textures).first;
    }
    const int units = std::max(1, target_.texture_units);
    return std::max(1, (found->second + units - 1) / units);
}

std::optional<Scheduler::Partial> Scheduler::with_blend(const Decomposition& decomposition, NodeId node,
                                                       ChannelGroup group, const std::optional<Partial>& to_beat) {
    count_search_step();
    auto chain = selector_.chain(decomposition.source, group);
    if (!chain) return std::nullopt;
    std::optional<Chain> alpha_chain;
    if (decomposition.source_alpha) {
        alpha_chain = selector_.chain(*decomposition.source_alpha, ChannelGroup::Alpha);
        if (!alpha_chain) return std::nullopt;
        if (int(std::max(chain->stages.size(), alpha_chain->stages.size())) > target_.texture_units) return std::nullopt;
    }
    PassHalf pass{*chain, decomposition.form, alpha_chain, node};
    if (!fits_alone(pass, group)) return std::nullopt;
    if (to_beat && options_.objective == ScheduleObjective::Time &&
        passes_lower_bound(decomposition.destination) + 1 > to_beat->cost.passes)
        return std::nullopt;
    auto before = best(decomposition.destination, group);
    if (!before) return std::nullopt;
    Partial schedule = *before;
    schedule.cost.passes += 1;
    schedule.cost.rounding_steps += int(chain->stages.size()) + 1;
    // The framebuffer held the destination value and the stages output the source value: a
    // clamp of either is error the exact value lacks.
    if (selector_.may_saturate_in(decomposition.destination, group)) schedule.cost.saturation_risks += 1;
    if (selector_.may_saturate_in(decomposition.source, group)) schedule.cost.saturation_risks += 1;
    schedule.steps.push_back(std::move(pass));
    return schedule;
}

bool Scheduler::fits_alone(const PassHalf& pass, ChannelGroup group) const {
    return group == ChannelGroup::Rgb ? pass_fits(graph_, target_, &pass, nullptr)
                                      : pass_fits(graph_, target_, nullptr, &pass);
}

std::optional<Scheduler::Partial> Scheduler::with_spill(NodeId node, NodeId spilled, ChannelGroup group,
                                              const std::optional<Partial>& to_beat) {
    if (!target_.temporaries.copy_to_texture || target_.temporaries.max_temporaries < 1) return std::nullopt;
    count_search_step();
    NodeId temporary = graph_.texture(temporary_name(spilled));
    std::map<NodeId, NodeId> done;
    NodeId rest = substitute_all(node, {{spilled, temporary}}, done);
    if (rest == node) return std::nullopt;
    auto first = best(spilled, group);
    if (!first) return std::nullopt;
    // A spill that cannot beat the best plan so far in passes and copies is not searched further.
    if (to_beat && options_.objective == ScheduleObjective::Time &&
        std::pair(first->cost.passes + passes_lower_bound(rest), first->cost.copies + 1) >
            std::pair(to_beat->cost.passes, to_beat->cost.copies))
        return std::nullopt;
    auto second = best(rest, group);
    if (!second) return std::nullopt;
    Partial schedule = *first;
    schedule.steps.push_back(CopyHalf{spilled, temporary});
    schedule.cost.copies += 1;
    schedule.cost.rounding_steps += 1;
    if (selector_.may_saturate_in(spilled, group)) schedule.cost.saturation_risks += 1;
    Partial after = *second;
    after.cost.temporaries += 1; // the temporary stays alive while the rest runs
    append(schedule, after);
    if (schedule.cost.temporaries > target_.temporaries.max_temporaries) return std::nullopt;
    return schedule;
}

std::optional<Scheduler::Partial> Scheduler::best(NodeId node, ChannelGroup group) {
    auto key = std::make_pair(node, group);
    if (auto found = memo_.find(key); found != memo_.end()) return found->second;
    if (in_progress_.count(key) || gave_up_) return std::nullopt;
    in_progress_.insert(key);

    std::optional<Partial> best_schedule;
    auto consider = [&](std::optional<Partial> candidate) {
        if (candidate && (!best_schedule || cheaper(candidate->cost, best_schedule->cost, options_.objective)))
            best_schedule = std::move(candidate);
    };
    if (auto chain = selector_.chain(node, group); chain && fits_alone(PassHalf{*chain, BlendForm::Replace, std::nullopt, node}, group)) {
        Partial schedule;
        schedule.cost = ScheduleCost{1, 0, 0, int(chain->stages.size())};
        schedule.steps.push_back(PassHalf{*chain, BlendForm::Replace, std::nullopt, node});
        consider(std::move(schedule));
    }
    if (!best_schedule) {
        for (const Decomposition& decomposition : decompositions(node, group)) {
            consider(with_blend(decomposition, node, group, best_schedule));
            if (best_schedule && !exhaustive_) break;
        }
        for (NodeId alternative : alternatives(node, group)) {
            if (best_schedule && !exhaustive_) break;
            consider(best(alternative, group));
        }
        if (exhaustive_ || !best_schedule) {
            for (NodeId spilled : spill_candidates(node, group)) {
                if (best_schedule && best_schedule->cost.passes <= 2) break; // a spill costs two passes at least
                consider(with_spill(node, spilled, group, best_schedule));
                if (best_schedule && !exhaustive_) break;
            }
        }
    }
    if (best_schedule) {
        // Whatever the last pass computed (a rewritten form, the rest after a spill), the
        // framebuffer now holds this node's value.
        const auto* last = std::get_if<PassHalf>(&best_schedule->steps.back());
        if (last && last->result != node) {
            PassHalf renamed = *last;
            renamed.result = node;
            best_schedule->steps = best_schedule->steps.with_back(std::move(renamed));
        }
    }
    in_progress_.erase(key);
    memo_.emplace(key, best_schedule);
    return best_schedule;
}

std::optional<Schedule> Scheduler::schedule(NodeId node, ChannelGroup group) {
    exhaustive_ = operation_count(graph_, node) <= options_.exhaustive_operations;
    search_cut_ = false;
    search_steps_ = 0;
    gave_up_ = false;
    auto flattened = [](const std::optional<Partial>& partial) -> std::optional<Schedule> {
        if (!partial) return std::nullopt;
        return Schedule{partial->steps.flatten(), partial->cost};
    };
    if (exhaustive_) return flattened(best(node, group));
    // Greedy: the tree's own plan, and the plan that computes every shared value once; the
    // cheaper. The second keeps a let-chain linear in its length where the first recomputes
    // a value once per reader; the first keeps fewer temporaries alive where sharing is
    // incidental (a random tree over a few textures shares many small products).
    // The shared pieces are scheduled first: a small one is searched exhaustively, where the
    // tree's greedy run would have memoised its greedy plan.
    std::optional<Partial> shared = schedule_shared_once(node, group);
    std::optional<Partial> tree = best(node, group);
    if (shared && (!tree || cheaper(shared->cost, tree->cost, options_.objective))) return flattened(shared);
    return flattened(tree);
}

std::optional<Scheduler::Partial> Scheduler::schedule_shared_once(NodeId node, ChannelGroup group) {
    if (!target_.temporaries.copy_to_texture || target_.temporaries.max_temporaries < 1) return std::nullopt;
    std::vector<NodeId> shared = shared_operations(graph_, node);
    if (shared.empty()) return std::nullopt;
    std::reverse(shared.begin(), shared.end()); // operands before their readers
    // In that order each shared value, its shared operands replaced by their temporaries, is
    // either one chain (left in place: a reader's pass computes it) or scheduled and copied.
    struct Piece {
        NodeId value;           // the value with earlier temporaries in place
        NodeId temporary;       // its temporary; the root has none
        Partial schedule;
    };
    std::vector<Piece> pieces;
    std::map<NodeId, NodeId> replacements, done;
    auto schedule_piece = [&](NodeId value) {
        exhaustive_ = operation_count(graph_, value) <= options_.exhaustive_operations;
        return best(value, group);
    };
    for (NodeId id : shared) {
        NodeId value = substitute_all(id, replacements, done);
        if (selector_.chain(value, group)) {
            replacements[id] = value;
            continue;
        }
        auto schedule = schedule_piece(value);
        if (!schedule) return std::nullopt;
        NodeId temporary = graph_.texture(temporary_name(value));
        replacements[id] = temporary;
        pieces.push_back(Piece{value, temporary, std::move(*schedule)});
    }
    if (pieces.empty()) return std::nullopt;
    NodeId root = substitute_all(node, replacements, done);
    auto last = schedule_piece(root);
    exhaustive_ = false;
    if (!last) return std::nullopt;
    pieces.push_back(Piece{root, 0, std::move(*last)});

    // A temporary is alive from its copy until the last piece that reads it has run.
    std::map<NodeId, std::size_t> last_reader;
    for (std::size_t i = 0; i < pieces.size(); ++i)
        for (NodeId id : ir::nodes_below(graph_, pieces[i].value)) last_reader[id] = i;
    Partial result;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        int alive = 0;
        for (std::size_t j = 0; j < i; ++j)
            if (last_reader.count(pieces[j].temporary) && last_reader[pieces[j].temporary] >= i) ++alive;
        Partial piece = pieces[i].schedule;
        piece.cost.temporaries += alive;
        append(result, piece);
        if (pieces[i].temporary == 0) continue;
        result.steps.push_back(CopyHalf{pieces[i].value, pieces[i].temporary});
        result.cost.copies += 1;
        result.cost.rounding_steps += 1;
        if (selector_.may_saturate_in(pieces[i].value, group)) result.cost.saturation_risks += 1;
    }
    if (result.cost.temporaries > target_.temporaries.max_temporaries) return std::nullopt;
    return result;
}

std::pair<NodeId, std::string> Scheduler::explain_failure(NodeId node, ChannelGroup group) {
    if (gave_up_)
        return {node, "target '" + target_.name + "' found no plan for this expression's " + name_of(group) + " within " +
                          std::to_string(options_.search_limit) + " search steps"};
    // The first node in topological order that cannot be scheduled has operands that can:
    // it is the smallest subexpression at fault.
    const std::vector<NodeId> order = ir::nodes_below(graph_, node);
    NodeId culprit = node;
    for (NodeId id : order) {
        if (selector_.is_leaf(id) && id != node) continue; // a leaf is read, never computed alone
        if (!best(id, group)) {
            culprit = id;
            break;
        }
    }
    const std::string target = "target '" + target_.name + "'";
    const ir::Node& n = graph_[culprit];
    std::string why;
    switch (n.op) {
    case Op::Dot3:
        why = target_.has_dot3() ? target + " cannot compute this dot3 with " + std::to_string(target_.texture_units) +
                                       " texture units and its temporaries"
                                 : target + " has no DOT3 combiner (DOT3_RGB)";
        break;
    case Op::Min:
    case Op::Max:
        why = target + " has no " + std::string(n.op == Op::Min ? "MIN" : "MAX") +
              " blend equation, and no combiner computes " + (n.op == Op::Min ? "min" : "max");
        break;
    case Op::Swizzle:
        why = target + " cannot move one colour channel into another here: stages read .rgb, .a and .aaa of textures, constants and colour only";
        break;
    case Op::Subtract:
        if (!target_.has_rgb_function(CombineFunction::Subtract) && !target_.has_equation(BlendEquation::Subtract) &&
            !target_.has_equation(BlendEquation::ReverseSubtract) &&
            !target_.has_destination_factor(BlendFactor::OneMinusSrcColor) &&
            !target_.has_source_factor(BlendFactor::OneMinusDstColor)) {
            why = target + " cannot subtract: it has no SUBTRACT combiner, no subtracting blend equation and no ONE_MINUS factors";
            break;
        }
        if (!target_.has_combine()) {
            why = target + " cannot subtract here: its classic texture modes have no SUBTRACT and cannot complement";
            break;
        }
        why = target_.temporaries.copy_to_texture && target_.temporaries.max_temporaries > 0
                  ? "this subtraction needs more temporaries than " + target + " allows (" +
                        std::to_string(target_.temporaries.max_temporaries) + ")"
                  : "this subtraction needs a temporary texture, and " + target + " has no copy to texture";
        break;
    case Op::Multiply:
        why = target + " cannot compute this product (a constant factor outside [0, 1] must be a combiner scale of 2 or 4)";
        break;
    case Op::Constant: why = target + " cannot hold this constant: colour constants lie in [0, 1]"; break;
    default:
        why = target + " cannot compute this " + std::string(ir::op_name(n.op)) + " in " + name_of(group) +
              " with its texture units, blending and temporaries";
        break;
    }
    return {culprit, why};
}

} // namespace passplan::compiler
