#include "compiler/sync_order.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace passplan::compiler {

namespace {

// Whether a pass touches nothing but its own pixel's colour, whatever ran before: no tests,
// no scissor, no logic op, every channel written.
bool plain(const plan::Pass& pass) {
    return !pass.alpha_test.enabled && !pass.stencil.enabled && !pass.depth.enabled && !pass.scissor &&
           !pass.logic_op && pass.color_mask == std::array<bool, 4>{true, true, true, true};
}

// A plain pass that also ignores what the framebuffer held: it starts a piece.
bool overwrites(const plan::Pass& pass) { return plain(pass) && !pass.blend.enabled; }

bool reads(const plan::Pass& pass, const std::string& texture) {
    return std::any_of(pass.stages.begin(), pass.stages.end(),
                       [&](const plan::TextureStage& stage) { return stage.texture == texture; });
}

struct Piece {
    std::size_t begin = 0, end = 0; // steps [begin, end)
    std::set<std::string> reads, writes;
};

bool depends(const Piece& later, const Piece& earlier) {
    auto meet = [](const std::set<std::string>& a, const std::set<std::string>& b) {
        return std::any_of(a.begin(), a.end(), [&](const std::string& name) { return b.count(name) > 0; });
    };
    return meet(later.reads, earlier.writes) || meet(later.writes, earlier.reads) || meet(later.writes, earlier.writes);
}

} // namespace

int copies_read_at_once(const plan::Plan& plan) {
    int count = 0;
    for (std::size_t i = 0; i + 1 < plan.steps.size(); ++i) {
        const auto* copy = std::get_if<plan::Copy>(&plan.steps[i]);
        const auto* next = std::get_if<plan::Pass>(&plan.steps[i + 1]);
        if (copy && next && reads(*next, copy->temporary)) ++count;
    }
    return count;
}

void order_for_sync(plan::Plan& plan, PlanMeaning& meaning) {
    const std::vector<plan::Step>& steps = plan.steps;
    if (copies_read_at_once(plan) == 0 || meaning.steps.size() != steps.size()) return;
    std::set<std::string> temporaries;
    for (const plan::Step& step : steps) {
        if (std::holds_alternative<plan::Clear>(step)) return;
        if (const auto* pass = std::get_if<plan::Pass>(&step); pass && !plain(*pass)) return;
        if (const auto* copy = std::get_if<plan::Copy>(&step)) temporaries.insert(copy->temporary);
    }
    // The pieces, each from an overwriting pass to the next; every one but the last ends with
    // a copy (otherwise what it drew would be lost, and the plan is left as it is).
    std::vector<Piece> pieces;
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const auto* pass = std::get_if<plan::Pass>(&steps[i]);
        if (pieces.empty() || (pass && overwrites(*pass))) pieces.push_back({i, i, {}, {}});
        Piece& piece = pieces.back();
        piece.end = i + 1;
        if (pass) {
            for (const plan::TextureStage& stage : pass->stages)
                if (temporaries.count(stage.texture)) piece.reads.insert(stage.texture);
        } else if (const auto* copy = std::get_if<plan::Copy>(&steps[i])) {
            piece.writes.insert(copy->temporary);
        }
    }
    const auto* first = std::get_if<plan::Pass>(&steps.front());
    if (pieces.size() < 3 || !first || !overwrites(*first)) return;
    for (std::size_t p = 0; p + 1 < pieces.size(); ++p)
        if (!std::holds_alternative<plan::Copy>(steps[pieces[p].end - 1])) return;

    // The order of the pieces, the last kept last, with the fewest pieces that start by
    // reading what the piece before them copied last: a search over the orders the
    // dependencies allow, in the plan's order first, so that ties keep the plan's order and
    // the original order is the first one found. It stops after a budget of steps.
    const std::size_t last = pieces.size() - 1;
    auto waits = [&](std::size_t before, std::size_t p) {
        const auto& copy = std::get<plan::Copy>(steps[pieces[before].end - 1]);
        return reads(std::get<plan::Pass>(steps[pieces[p].begin]), copy.temporary);
    };
    // The pieces each piece must run before, and how many pieces each still waits for.
    std::vector<std::vector<std::size_t>> successors(pieces.size());
    std::vector<int> waiting_for(pieces.size(), 0);
    for (std::size_t p = 0; p < last; ++p)
        for (std::size_t q = 0; q < p; ++q)
            if (depends(pieces[p], pieces[q])) {
                successors[q].push_back(p);
                ++waiting_for[p];
            }
    std::vector<bool> placed(pieces.size(), false);
    std::vector<std::size_t> order, best;
    int best_waits = std::numeric_limits<int>::max();
    int budget = 2000;
    auto search = [&](auto& self, int waiting) -> void {
        if (best_waits == 0 || waiting >= best_waits || --budget < 0) return;
        if (order.size() == last) {
            waiting += waits(order.back(), last) ? 1 : 0;
            if (waiting < best_waits) {
                best_waits = waiting;
                best = order;
            }
            return;
        }
        for (std::size_t p = 0; p < last; ++p) {
            if (placed[p] || waiting_for[p] > 0) continue;
            placed[p] = true;
            for (std::size_t next : successors[p]) --waiting_for[next];
            order.push_back(p);
            self(self, waiting + (order.size() > 1 && waits(order[order.size() - 2], p) ? 1 : 0));
            order.pop_back();
            for (std::size_t next : successors[p]) ++waiting_for[next];
            placed[p] = false;
        }
    };
    search(search, 0);
    // The planned order is the first the search finds and wins every tie, so a best order
    // in plan order (or none, past the budget) leaves the plan as it is.
    if (best.size() != last || std::is_sorted(best.begin(), best.end())) return;
    best.push_back(last);

    std::vector<plan::Step> ordered_steps;
    std::vector<StepMeaning> ordered_meanings;
    for (std::size_t p : best)
        for (std::size_t i = pieces[p].begin; i < pieces[p].end; ++i) {
            ordered_steps.push_back(std::move(plan.steps[i]));
            ordered_meanings.push_back(meaning.steps[i]);
        }
    plan.steps = std::move(ordered_steps);
    // meaning.temporaries keeps the copy order of the plan as planned, which the dependencies
    // of the new order respect too: the bound reads the same facts.
    meaning.steps = std::move(ordered_meanings);
}

} // namespace passplan::compiler
