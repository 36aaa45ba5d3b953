#pragma once
// plan_candidates: the different plans one expression can be compiled into, each with its
// static bound, so that a caller can trade passes for precision (`passplan analyze
// --optimize`, `--max-error`, `--pareto`), as Herbie trades accuracy for speed.
//
// The variants: the scheduler's default objective (fewest passes, then copies, temporaries,
// rounding steps and saturation risks) and its error objective (saturation risks and
// rounding steps first: a constant folded into a combiner stage rather than a blend pass, an
// order of terms whose partial sums cannot clamp), each compiled for every framebuffer
// format asked for (the target's own, and e.g. wider formats for comparison). Identical
// plans are listed once. Bounds are compared across formats in 8-bit LSB: a bound as a
// fraction of full scale, times 255 — the same figure as bound.max_lsb for 8-bit formats.

#include "compiler/bound.hpp"
#include "compiler/plan.hpp"
#include "compiler/schedule.hpp"
#include "compiler/target.hpp"

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace passplan::compiler {

struct PlanCandidate {
    std::vector<ScheduleObjective> objectives; // the objectives that give this plan
    PixelFormat format = PixelFormat::Rgba8888;
    plan::Plan plan;
    ErrorBound bound;
    int passes = 0;
    int copies = 0;
    int stages = 0;
    double bound_8bit_lsb = 0; // the bound in units of 1/255 of full scale, for comparing formats
};

struct CandidateOptions {
    // The framebuffer formats to compile for; empty: the target's own. A format other than
    // the first that the expression cannot be compiled for is left out.
    std::vector<PixelFormat> formats;
    std::ostream* log = nullptr; // compiler passes, as CompileOptions::log
};

// "time", "error".
const char* name_of(ScheduleObjective objective);

// The bound of `bound` in units of 1/255 of full scale: the largest over the stored channels
// of channel_lsb·255/(2^bits − 1) (float32 bounds are in 8-bit LSB already).
double bound_in_8bit_lsb(const ErrorBound& bound);

// Every distinct plan of `source` (as compile() takes it) on `target`, the first being the
// default objective's plan in the first format. InputError as compile() for the first format.
std::vector<PlanCandidate> plan_candidates(std::string_view source, std::string_view where, const Target& target,
                                           const CandidateOptions& options = {});

// The indices of the candidates no other candidate dominates in (passes, copies,
// bound_8bit_lsb) — at most as many passes, copies and as large a bound, and fewer in one;
// of candidates equal in all three, the first. In the candidates' order. Here and in
// choose_candidate, bounds within 1e-9 LSB of each other are equal.
std::vector<std::size_t> pareto_front(const std::vector<PlanCandidate>& candidates);

enum class Optimize : std::uint8_t { Time, Error, Balanced };

// "time", "error", "balanced"; nullopt for anything else.
std::optional<Optimize> optimize_from_name(std::string_view name);
const char* name_of(Optimize optimize);

// How much larger than the best bound a balanced choice may be, in 8-bit LSB.
inline constexpr double balanced_slack_lsb = 0.5;

// The candidate to use. Time: fewest passes, then copies, then the smaller bound. Error: the
// smallest bound, then fewest passes and copies. Balanced: the fewest passes and copies among
// those within balanced_slack_lsb of the smallest bound. With `max_error_lsb`, only
// candidates whose bound_8bit_lsb is within it are considered; when none is, an InputError:
//   no plan for 'AB + CD' on gles11 has a bound within 0.2 LSB; the best is 0.996 LSB (2 passes, rgba8888)
// (`expression` is what the user wrote). Ties go to the earlier candidate.
std::size_t choose_candidate(const std::vector<PlanCandidate>& candidates, Optimize optimize,
                             std::optional<double> max_error_lsb, std::string_view expression,
                             std::string_view target_name);

// "2 passes, rgba8888", "3 passes, 1 copy, rgb565".
std::string describe_candidate(const PlanCandidate& candidate);

} // namespace passplan::compiler
