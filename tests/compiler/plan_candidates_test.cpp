// Plan candidates: the variants of one expression with their bounds, the Pareto filter over
// (passes, copies, bound), the choice for --optimize and --max-error (with the exact message
// when no plan is within the limit), and bounds compared across framebuffer formats.

#include "compiler/plan_candidates.hpp"

#include "compiler/compile.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace passplan::compiler {
namespace {

// A function, not a global: the built-in table may not be initialised before main.
const Target& gles11_target() {
    static const Target target = builtin_target("gles11");
    return target;
}

PlanCandidate synthetic(int passes, int copies, double bound) {
    PlanCandidate candidate;
    candidate.passes = passes;
    candidate.copies = copies;
    candidate.bound_8bit_lsb = bound;
    candidate.bound.max_lsb = bound;
    return candidate;
}

// Bounds within 1e-9 LSB are the same bound (in two formats, up to floating-point noise).
bool dominates(const PlanCandidate& a, const PlanCandidate& b) {
    return a.passes <= b.passes && a.copies <= b.copies && a.bound_8bit_lsb <= b.bound_8bit_lsb + 1e-9 &&
           (a.passes < b.passes || a.copies < b.copies || a.bound_8bit_lsb < b.bound_8bit_lsb - 1e-9);
}

// Expressions whose plans differ in passes, copies, blends and constants.
const std::vector<std::string> suite{"AB", "AB + CD", "lerp(A, B, 0.25)", "0.3A + 0.7B", "A + B + C", "(A - B)C",
                                     "AB + CD + EF", "1 - AB", "ABCD", "A - B + C", "lerp(A, B, C.a)"};

TEST(PlanCandidates, AbPlusCdOnGles11IsTwoPassesWithTwoRoundedProducts) {
    auto candidates = plan_candidates("AB + CD", "<expr>", gles11_target());
    ASSERT_FALSE(candidates.empty());
    const PlanCandidate& first = candidates.front();
    EXPECT_EQ(first.objectives.front(), ScheduleObjective::Time);
    EXPECT_EQ(first.format, PixelFormat::Rgba8888);
    EXPECT_EQ(first.passes, 2);
    EXPECT_EQ(first.copies, 0);
    // Each MODULATE rounds by at most 127/255 (a·b mod 255 is never 127.5); the blend ONE, ONE
    // adds two codes exactly.
    EXPECT_NEAR(first.bound.max_lsb, 2 * 127.0 / 255.0, 1e-12);
    EXPECT_EQ(first.bound_8bit_lsb, first.bound.max_lsb);
    for (const auto& candidate : candidates) EXPECT_GE(candidate.bound_8bit_lsb, 2 * 127.0 / 255.0 - 1e-12);
}

TEST(PlanCandidates, TheErrorObjectiveFindsAFormThatCannotSaturateAtTheSamePassCount) {
    // (D·A + D)·(A·D·color) on gles11, 3 passes either way. Fewest copies first, the form as
    // written computes D·A + D, which exceeds 1 where the whole does not (the sampled search
    // finds 127.5 LSB). Error first, the e-graph's distributed form A·D·color·A·D +
    // A·D·color·D keeps every intermediate in [0, 1], for one copy: 889/255 LSB.
    auto candidates = plan_candidates("(D*A + D) * (A*D*color)", "<expr>", gles11_target());
    auto with = [&](ScheduleObjective objective) {
        auto found = std::find_if(candidates.begin(), candidates.end(), [&](const PlanCandidate& candidate) {
            return std::find(candidate.objectives.begin(), candidate.objectives.end(), objective) !=
                   candidate.objectives.end();
        });
        EXPECT_NE(found, candidates.end());
        return *found;
    };
    const PlanCandidate time = with(ScheduleObjective::Time);
    const PlanCandidate error = with(ScheduleObjective::Error);
    EXPECT_EQ(time.passes, 3);
    EXPECT_EQ(time.copies, 0);
    EXPECT_GT(time.bound.saturation_lsb, 0.0);
    EXPECT_EQ(error.passes, 3);
    EXPECT_EQ(error.copies, 1);
    EXPECT_EQ(error.bound.saturation_lsb, 0.0);
    EXPECT_NEAR(error.bound.max_lsb, 889.0 / 255.0, 1e-9);
}

TEST(PlanCandidates, IdenticalPlansAreListedOnce) {
    for (const auto& source : suite) {
        auto candidates = plan_candidates(source, "<expr>", gles11_target());
        for (std::size_t i = 0; i < candidates.size(); ++i)
            for (std::size_t j = i + 1; j < candidates.size(); ++j) EXPECT_FALSE(candidates[i].plan == candidates[j].plan) << source;
        std::size_t objectives = 0;
        for (const auto& candidate : candidates) objectives += candidate.objectives.size();
        EXPECT_EQ(objectives, 2u) << source; // time and error, each once
    }
}

TEST(PlanCandidates, WiderFormatsAreComparedInEightBitLsb) {
    CandidateOptions options;
    options.formats = {PixelFormat::Rgba8888, PixelFormat::Rgba16, PixelFormat::Float32};
    auto candidates = plan_candidates("lerp(A, B, 0.25)", "<expr>", gles11_target(), options);
    bool saw_rgba16 = false;
    for (const auto& candidate : candidates) {
        EXPECT_EQ(candidate.plan.framebuffer, candidate.format);
        if (candidate.format == PixelFormat::Rgba16) {
            saw_rgba16 = true;
            EXPECT_NEAR(candidate.bound_8bit_lsb, candidate.bound.max_lsb * 255.0 / 65535.0, 1e-12);
        } else {
            EXPECT_EQ(candidate.bound_8bit_lsb, candidate.bound.max_lsb);
        }
    }
    EXPECT_TRUE(saw_rgba16);
}

TEST(PlanCandidates, ParetoFrontOfASyntheticSetIsExact) {
    std::vector<PlanCandidate> candidates{synthetic(2, 0, 1.0),  synthetic(3, 0, 0.5), synthetic(3, 0, 0.7),
                                          synthetic(2, 1, 0.9),  synthetic(1, 0, 2.0), synthetic(2, 0, 1.0),
                                          synthetic(4, 0, 0.5)};
    // (3,0,0.7) and (4,0,0.5) are dominated by (3,0,0.5); the second (2,0,1.0) repeats the
    // first; (2,1,0.9) stays, since every plan with fewer copies has a larger bound.
    EXPECT_EQ(pareto_front(candidates), (std::vector<std::size_t>{0, 1, 3, 4}));
}

TEST(PlanCandidates, ParetoFrontHasNoDominatedEntryAndCoversEveryOther) {
    CandidateOptions options;
    options.formats = {PixelFormat::Rgba8888, PixelFormat::Rgba16, PixelFormat::Float32};
    for (const auto& source : suite) {
        auto candidates = plan_candidates(source, "<expr>", gles11_target(), options);
        auto front = pareto_front(candidates);
        ASSERT_FALSE(front.empty()) << source;
        for (std::size_t i : front)
            for (const auto& other : candidates) EXPECT_FALSE(dominates(other, candidates[i])) << source;
        for (std::size_t i = 0; i < candidates.size(); ++i) {
            if (std::find(front.begin(), front.end(), i) != front.end()) continue;
            bool covered = false;
            for (std::size_t k : front)
                covered = covered || dominates(candidates[k], candidates[i]) ||
                          (candidates[k].passes == candidates[i].passes && candidates[k].copies == candidates[i].copies &&
                           std::abs(candidates[k].bound_8bit_lsb - candidates[i].bound_8bit_lsb) <= 1e-9);
            EXPECT_TRUE(covered) << source << " candidate " << i;
        }
    }
}

TEST(PlanCandidates, ChoiceForEachObjectiveOnASyntheticSet) {
    std::vector<PlanCandidate> candidates{synthetic(2, 0, 1.0), synthetic(3, 0, 0.3), synthetic(4, 0, 0.2),
                                          synthetic(1, 0, 2.0), synthetic(3, 1, 0.25)};
    EXPECT_EQ(choose_candidate(candidates, Optimize::Time, std::nullopt, "E", "t"), 3u);
    EXPECT_EQ(choose_candidate(candidates, Optimize::Error, std::nullopt, "E", "t"), 2u);
    // Within 0.5 LSB of the best (0.2): bounds ≤ 0.7; of those the fewest passes: 3 passes, 0.3.
    EXPECT_EQ(choose_candidate(candidates, Optimize::Balanced, std::nullopt, "E", "t"), 1u);
    // --max-error keeps bounds ≤ 1.0; time then takes the fewest passes among them.
    EXPECT_EQ(choose_candidate(candidates, Optimize::Time, 1.0, "E", "t"), 0u);
    EXPECT_EQ(choose_candidate(candidates, Optimize::Time, 0.25, "E", "t"), 4u);
    EXPECT_EQ(choose_candidate(candidates, Optimize::Error, 5.0, "E", "t"), 2u);
}

TEST(PlanCandidates, ErrorNeverChoosesALargerBoundThanTime) {
    CandidateOptions options;
    options.formats = {PixelFormat::Rgba8888, PixelFormat::Float32};
    for (const auto& source : suite) {
        auto candidates = plan_candidates(source, "<expr>", gles11_target(), options);
        const auto& time = candidates[choose_candidate(candidates, Optimize::Time, std::nullopt, source, "gles11")];
        const auto& error = candidates[choose_candidate(candidates, Optimize::Error, std::nullopt, source, "gles11")];
        const auto& balanced = candidates[choose_candidate(candidates, Optimize::Balanced, std::nullopt, source, "gles11")];
        EXPECT_LE(error.bound_8bit_lsb, time.bound_8bit_lsb) << source;
        EXPECT_LE(error.bound_8bit_lsb, balanced.bound_8bit_lsb) << source;
        EXPECT_LE(time.passes, balanced.passes) << source;
        EXPECT_LE(balanced.bound_8bit_lsb, error.bound_8bit_lsb + balanced_slack_lsb) << source;
        // In the target's own format, time is the compiler's own plan.
        auto own = plan_candidates(source, "<expr>", gles11_target());
        EXPECT_EQ(choose_candidate(own, Optimize::Time, std::nullopt, source, "gles11"), 0u) << source;
    }
}

TEST(PlanCandidates, UnreachableMaxErrorNamesTheBestBound) {
    auto candidates = plan_candidates("AB + CD", "<expr>", gles11_target());
    try {
        choose_candidate(candidates, Optimize::Time, 0.2, "AB + CD", "gles11");
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        EXPECT_STREQ(error.what(),
                     "passplan: error: no plan for 'AB + CD' on gles11 has a bound within 0.2 LSB; the best is 0.996 LSB "
                     "(2 passes, rgba8888)\n");
    }
    EXPECT_EQ(choose_candidate(candidates, Optimize::Time, 1.0, "AB + CD", "gles11"), 0u);
    EXPECT_EQ(describe_candidate(synthetic(3, 1, 0)), "3 passes, 1 copy, rgba8888");
}

TEST(PlanCandidates, OptimizeNames) {
    EXPECT_EQ(optimize_from_name("time"), Optimize::Time);
    EXPECT_EQ(optimize_from_name("error"), Optimize::Error);
    EXPECT_EQ(optimize_from_name("balanced"), Optimize::Balanced);
    EXPECT_EQ(optimize_from_name("fast"), std::nullopt);
    EXPECT_STREQ(name_of(Optimize::Balanced), "balanced");
    EXPECT_STREQ(name_of(ScheduleObjective::Error), "error");
}

TEST(PlanCandidates, BadExpressionIsTheCompilersError) {
    EXPECT_THROW(plan_candidates("dot3(A, B)", "<expr>", builtin_target("gl11")), InputError);
}

} // namespace
} // namespace passplan::compiler
