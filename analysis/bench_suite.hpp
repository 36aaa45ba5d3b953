#pragma once
// bench_suite: run time against error over a suite of expressions — every entry compiled for
// every target, rounding model and framebuffer format, executed with and without dithering;
// for each plan the median execution time over repeated runs (with its spread), the error
// measured against the expression's exact meaning, and the static bound. `passplan bench`
// prints the table and plots time against error with the Pareto front.
//
// A suite is JSON (bench/suite/default.json is the built-in one):
//
//   {"description": "...",
//    "entries": [{"name": "AB + CD", "expression": "AB + CD",
//                 "bindings": {"A": "gradient:x", "B": "gradient:y", "C": "noise:1", "D": "noise:2"}}]}
//
// Bindings are the specs of `passplan run --bind` (docs/bindings.md), one per texture the
// expression reads (and `color` when it reads the vertex colour). Every mistake in a suite
// is an InputError located in the file, caret included; an expression error points into the
// expression inside the JSON string.

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/metrics.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace passplan::analysis {

struct BenchEntry {
    std::string name;
    std::string expression;
    std::vector<runtime::BindingArgument> bindings;
};

struct BenchSuite {
    std::string where; // the file, or "default.json (built in)"
    std::string description;
    std::vector<BenchEntry> entries;
};

// Parses and checks a suite: syntax, fields, unique names, binding specs, expressions, and
// that every texture an expression reads is bound. `where` names it in diagnostics.
BenchSuite parse_bench_suite(std::string text, std::string where);

struct BenchConfig {
    std::vector<std::string> targets{"gles11", "gles11-ext"}; // built-in names or FILE.json
    std::vector<RoundingModel> roundings{RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate,
                                         RoundingModel::Swrast};
    std::vector<PixelFormat> formats{PixelFormat::Rgba8888, PixelFormat::Rgb565};
    std::vector<bool> dither{false, true};
    runtime::ImageSize size{256, 256};
    int repeat = 3;     // timed runs per point (after one untimed run), ≥ 1
    int tile_size = 64; // rows per tile, as `passplan run`
    // When set (`bench --backend gl`), each point is also timed on a device: one run's time in
    // milliseconds, or an InputError naming what the device cannot do.
    std::function<double(const plan::Plan&, const runtime::Bindings&, runtime::ImageSize, bool dither)> device_run_ms;
};

// What one point is: an entry on a target, under a model, into a format, dithered or not.
struct BenchKey {
    std::string entry;
    std::string target;
    RoundingModel rounding = RoundingModel::Exact;
    PixelFormat format = PixelFormat::Rgba8888;
    bool dither = false;
};

struct BenchPoint {
    BenchKey key;
    std::string expression; // the plan's canonical text
    int passes = 0;
    int copies = 0;
    int stages = 0;
    std::vector<double> run_ms; // every timed run, in order
    double median_ms = 0;
    double min_ms = 0;
    double max_ms = 0;
    double median_mpix_per_s = 0; // width·height / median time
    double min_mpix_per_s = 0;    // from the slowest run
    double max_mpix_per_s = 0;    // from the fastest run
    runtime::ErrorMetrics error;  // against the exact meaning, split into rounding and saturation
    double bound_lsb = 0;         // compiler::bound_plan's max_lsb for this model, format and dithering
    bool within_bound = true;
    std::optional<double> device_median_ms; // with BenchConfig::device_run_ms, the device's median
    std::string device_refusal;             // or why the device cannot run the plan
};

// An entry a target cannot compile (dot3 on a target without DOT3): no point, a reason.
struct BenchSkip {
    std::string entry;
    std::string target;
    PixelFormat format = PixelFormat::Rgba8888;
    std::string reason; // the compiler's message
};

struct BenchResult {
    std::vector<BenchPoint> points; // entry-major, then target, format, rounding, dithering
    std::vector<BenchSkip> skipped;
    double wall_ms = 0;              // the whole run, compilation and references included
};

// Called before each point is measured, with its index, the number of points and its key.
using BenchProgress = std::function<void(std::size_t index, std::size_t count, const BenchKey& key)>;

// Compiles everything first (so bad input stops the run before anything is timed), then
// measures every point. Targets that do not exist, image bindings that cannot be read and
// similar input errors are InputErrors.
BenchResult run_bench(const BenchSuite& suite, const BenchConfig& config, const BenchProgress& progress = {});

// The median of `values` (the mean of the two middle ones for an even count); 0 when empty.
double median_of(std::vector<double> values);

} // namespace passplan::analysis
