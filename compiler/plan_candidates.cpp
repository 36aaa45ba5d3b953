#include "compiler/plan_candidates.hpp"

#include "compiler/compile.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

namespace passplan::compiler {

const char* name_of(ScheduleObjective objective) {
    return objective == ScheduleObjective::Time ? "time" : "error";
}

const char* name_of(Optimize optimize) {
    switch (optimize) {
    case Optimize::Time: return "time";
    case Optimize::Error: return "error";
    case Optimize::Balanced: return "balanced";
    }
    return "time";
}

std::optional<Optimize> optimize_from_name(std::string_view name) {
    for (Optimize optimize : {Optimize::Time, Optimize::Error, Optimize::Balanced})
        if (name == name_of(optimize)) return optimize;
    return std::nullopt;
}

double bound_in_8bit_lsb(const ErrorBound& bound) {
    if (info(bound.format).is_float) return bound.max_lsb;
    double largest = 0;
    for (std::size_t c = 0; c < 4; ++c) {
        const int bits = bound.channel_bits[c];
        if (bits <= 0) continue;
        largest = std::max(largest, bound.channel_lsb[c] * 255.0 / double((1u << bits) - 1u));
    }
    return largest;
}

std::vector<PlanCandidate> plan_candidates(std::string_view source, std::string_view where, const Target& target,
                                           const CandidateOptions& options) {
    std::vector<PixelFormat> formats = options.formats;
    if (formats.empty()) formats.push_back(target.framebuffer.format);
    std::vector<PlanCandidate> candidates;
    for (std::size_t f = 0; f < formats.size(); ++f) {
        Target variant = target;
        use_framebuffer_format(variant, formats[f]);
        for (ScheduleObjective objective : {ScheduleObjective::Time, ScheduleObjective::Error}) {
            CompileOptions compile_options;
            compile_options.log = options.log;
            compile_options.schedule.objective = objective;
            Compiled compiled;
            try {
                compiled = compile(source, where, variant, compile_options);
            } catch (const InputError&) {
                // The default plan in the format in use must exist; the rest are alternatives.
                if (f == 0 && objective == ScheduleObjective::Time) throw;
                continue;
            }
            auto same = std::find_if(candidates.begin(), candidates.end(),
                                     [&](const PlanCandidate& c) { return c.plan == compiled.plan; });
            if (same != candidates.end()) {
                same->objectives.push_back(objective);
                continue;
            }
            PlanCandidate candidate;
            candidate.objectives = {objective};
            candidate.format = formats[f];
            candidate.bound = bound_plan(compiled.plan, bound_facts_for(compiled.graph, compiled.meaning));
            candidate.bound_8bit_lsb = bound_in_8bit_lsb(candidate.bound);
            const auto summary = plan::summarize(compiled.plan);
            candidate.passes = summary.passes;
            candidate.copies = summary.copies;
            candidate.stages = summary.stages;
            candidate.plan = std::move(compiled.plan);
            candidates.push_back(std::move(candidate));
        }
    }
    return candidates;
}

namespace {

// Bounds closer than this are equal: the same bound reached in two formats differs only by
// floating-point noise (192.246/65535·255 against 0.748).
constexpr double bound_resolution_lsb = 1e-9;

long long bound_key(double lsb) { return std::llround(lsb / bound_resolution_lsb); }

} // namespace

std::vector<std::size_t> pareto_front(const std::vector<PlanCandidate>& candidates) {
    auto key = [](const PlanCandidate& c) { return std::make_tuple(c.passes, c.copies, bound_key(c.bound_8bit_lsb)); };
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const auto [passes, copies, bound] = key(candidates[i]);
        bool kept = true;
        for (std::size_t j = 0; j < candidates.size() && kept; ++j) {
            if (j == i) continue;
            const auto [other_passes, other_copies, other_bound] = key(candidates[j]);
            const bool no_worse = other_passes <= passes && other_copies <= copies && other_bound <= bound;
            const bool equal = other_passes == passes && other_copies == copies && other_bound == bound;
            if (no_worse && (!equal || j < i)) kept = false;
        }
        if (kept) front.push_back(i);
    }
    return front;
}

std::string describe_candidate(const PlanCandidate& candidate) {
    std::string text = std::to_string(candidate.passes) + (candidate.passes == 1 ? " pass" : " passes");
    if (candidate.copies > 0) text += ", " + std::to_string(candidate.copies) + (candidate.copies == 1 ? " copy" : " copies");
    return text + ", " + std::string(info(candidate.format).name);
}

namespace {

std::string lsb_text(double value, const char* format) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}

} // namespace

std::size_t choose_candidate(const std::vector<PlanCandidate>& candidates, Optimize optimize,
                             std::optional<double> max_error_lsb, std::string_view expression,
                             std::string_view target_name) {
    auto time_key = [&](std::size_t i) {
        return std::make_tuple(candidates[i].passes, candidates[i].copies, bound_key(candidates[i].bound_8bit_lsb));
    };
    auto error_key = [&](std::size_t i) {
        return std::make_tuple(bound_key(candidates[i].bound_8bit_lsb), candidates[i].passes, candidates[i].copies);
    };
    std::vector<std::size_t> allowed;
    std::size_t best_bound = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (error_key(i) < error_key(best_bound)) best_bound = i;
        if (!max_error_lsb || bound_key(candidates[i].bound_8bit_lsb) <= bound_key(*max_error_lsb)) allowed.push_back(i);
    }
    if (candidates.empty() || allowed.empty()) {
        std::string message = "no plan for '" + std::string(expression) + "' on " + std::string(target_name) +
                              " has a bound within " + lsb_text(max_error_lsb.value_or(0), "%g") + " LSB";
        if (!candidates.empty())
            message += "; the best is " + lsb_text(candidates[best_bound].bound_8bit_lsb, "%.3f") + " LSB (" +
                       describe_candidate(candidates[best_bound]) + ")";
        throw InputError(message);
    }
    std::size_t chosen = allowed.front();
    if (optimize == Optimize::Error) {
        for (std::size_t i : allowed)
            if (error_key(i) < error_key(chosen)) chosen = i;
        return chosen;
    }
    long long limit = std::numeric_limits<long long>::max();
    if (optimize == Optimize::Balanced) {
        double smallest = candidates[allowed.front()].bound_8bit_lsb;
        for (std::size_t i : allowed) smallest = std::min(smallest, candidates[i].bound_8bit_lsb);
        limit = bound_key(smallest + balanced_slack_lsb);
    }
    bool found = false;
    for (std::size_t i : allowed) {
        if (bound_key(candidates[i].bound_8bit_lsb) > limit) continue;
        if (!found || time_key(i) < time_key(chosen)) chosen = i;
        found = true;
    }
    return chosen;
}

} // namespace passplan::compiler
