#pragma once
// stress_chains: numerical stability of long pass chains — how the error of repeated
// blending grows with the number of passes N against the static bound, which pixels get
// stuck, how far the mean drifts, and what dithering does to mean and maximum error.
//
// Chains are built as plans directly (a thousand passes are deeper than any expression the
// grammar accepts): a setup step (a load pass or a clear), then N blending passes. Each
// chain is measured at every N of a sequence (1, 2, 5, 10, …, max) in one execution whose
// ExecuteOptions::after_step observes every prefix. The error is measured against the
// chain's own real arithmetic: runtime::reference_clamped of the same prefix (the plan
// evaluated without rounding, clamping where its units clamp: texels k/255, alpha codes
// k/255 as real coefficients). The bound is compiler::bound_plan's StepBound after pass N
// with constant_error_lsb = 0, since the codes are the chain's meaning. docs/precision.md
// ("Run time against error; stability") has the definitions and the figures of the default
// run.
//
// Stuck: a sample (pixel, channel r, g or b) is stuck at N when its code did not change in
// any of the last k = min(stuck_window, N) passes while the reference moved by more than
// ½ LSB over the same passes, |w(N) − w(N − k)| > ½ LSB; a pixel is stuck when one of its
// channels is. These are round-to-nearest fixed points: round(f(x)) = x although f(x) ≠ x.

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace passplan::analysis {

// The pass counts measured: 1, 2, 5, 10, 20, 50, 100, … (1-2-5 steps) up to max_passes,
// which is always included. max_passes ≥ 1.
std::vector<int> stress_pass_counts(int max_passes);

// One family of chains over fixed inputs.
struct StressCase {
    std::string name;        // "feedback", shown in tables and on stderr
    std::string description; // the recurrence and its blend state
    int width = 0;
    int height = 0;
    runtime::Bindings bindings;
    int setup_steps = 1; // steps before the first chain pass
    // The plan of `passes` chain passes (setup_steps + passes steps).
    std::function<plan::Plan(int passes)> build;
    // true: build(n) is the first setup_steps + n steps of build(m) for every n ≤ m, so one
    // execution of build(max) observes every n. false: each n is a plan of its own (the
    // equal mix, whose coefficient depends on n).
    bool prefix = true;
};

// Inputs of the default cases, 256 × 4: column x holds code x (every 8-bit value) ...
runtime::Texture every_code_texture(int height = 4);
// ... and row y holds one extreme input: 0, 1, 254, 255 (0, 1/255, 254/255, 1) for y = 0..3.
runtime::Texture extreme_rows_texture(int width = 256);

// fb ← (1 − α)·fb + α·A: the framebuffer loaded from `start`, then passes whose fragment is
// A's colour with alpha `alpha` (TEXTURE_ENV_COLOR), blended (SRC_ALPHA, ONE_MINUS_SRC_ALPHA).
StressCase feedback_case(runtime::Texture start, runtime::Texture source, std::uint8_t alpha);
// The equal mix of n layers of A, (SRC_ALPHA, ONE) with alpha round(255/n)/255, from 0.
StressCase equal_mix_case(runtime::Texture source);
// fb ← fb·A: loaded from `start`, then (DST_COLOR, ZERO) passes of A.
StressCase modulation_case(runtime::Texture start, runtime::Texture source);
// fb ← fb + T: loaded from `start`, then (ONE, ONE) passes of the small terms T.
StressCase accumulation_case(runtime::Texture start, runtime::Texture term);
// A random chain: each pass one of OVER with a random alpha, premultiplied OVER, screen,
// modulation by a constant near 1, or the addition of a small constant, over four noise
// textures; the same seed gives the same plan and inputs.
StressCase random_case(std::uint64_t seed, int width = 256, int height = 4);

// feedback (α = 26/255), equal mix, modulation, accumulation of 1/255 and 2/255, and two
// random chains (seed, seed + 1), on the 256 × 4 inputs above.
std::vector<StressCase> default_stress_cases(std::uint64_t seed = 1);
// The first three, for tests and --quick.
std::vector<StressCase> quick_stress_cases();

struct StressOptions {
    int max_passes = 1000;
    RoundingModel rounding = RoundingModel::Exact;
    PixelFormat format = PixelFormat::Rgba8888; // the framebuffer every chain runs into (integer formats)
    int stuck_window = 10; // k of "stuck"
    // Every bound is multiplied by this before the check. Only tests set it (below 1), to
    // inject a violation and see that it is caught.
    double bound_scale = 1.0;
};

// The chain after N passes, without and with dithering (every pass dithers).
struct StressRow {
    int passes = 0;
    double max_lsb = 0;   // max |pipeline − reference| over every pixel and r, g, b
    double mean_lsb = 0;  // mean |pipeline − reference|
    double drift_lsb = 0; // mean (pipeline − reference): signed
    double bound_lsb = 0; // the static bound after pass N (largest over r, g, b)
    std::uint64_t stuck_pixels = 0;
    double dithered_max_lsb = 0;
    double dithered_mean_lsb = 0;
    double dithered_drift_lsb = 0;
    double dithered_bound_lsb = 0;
    std::uint64_t dithered_stuck_pixels = 0;
    bool within_bound = true; // both measured maxima within their bounds
};

struct StressCaseResult {
    std::string name;
    std::string description;
    int width = 0;
    int height = 0;
    std::vector<StressRow> rows; // one per pass count, increasing
};

struct BoundViolation {
    std::string case_name;
    int passes = 0;
    bool dithered = false;
    double measured_lsb = 0;
    double bound_lsb = 0;
};

struct StressResult {
    std::vector<StressCaseResult> cases;
    std::vector<BoundViolation> violations; // every (case, N, dithering) over its bound
};

StressCaseResult measure_stress_case(const StressCase& stress_case, const StressOptions& options,
                                     std::vector<BoundViolation>& violations);

// `progress` (may be empty) is called before each case with its index and the count.
StressResult run_stress(const std::vector<StressCase>& cases, const StressOptions& options,
                        const std::function<void(std::size_t, std::size_t, const StressCase&)>& progress = {});

// The framebuffer codes (4 per pixel) after each of `counts` passes of `stress_case`, for
// following single values; `dither` as ExecuteOptions::dither_override.
std::vector<std::vector<std::uint16_t>> chain_codes(const StressCase& stress_case, const std::vector<int>& counts,
                                                    RoundingModel rounding = RoundingModel::Exact,
                                                    bool dither = false);

} // namespace passplan::analysis
