#pragma once
// worst_case_search: the largest |pipeline − exact| a plan really reaches, found by running
// it — the lower end of the interval [found, bound] whose upper end is the static bound
// (compiler/bound.hpp), as FPTaylor reports its results.
//
// The unknowns are 8-bit input channels: channel c of a texture or of `color`. The exact
// value of output channel c depends on a few of them (output_dependencies, read from the
// graph: a swizzle moves a channel, DOT3 mixes r, g and b). When every measured output
// channel depends on at most two input channels, and the input channels can be split into
// two groups so that no output channel reads two of the same group, all 256² combinations
// are tried at once: pixel (x, y) of a 256×256 batch gives the first group x and the second
// y, so every output channel sees every pair of its inputs (exhaustive; AB: all 65,536 pairs).
// Otherwise the search samples: seeded random batches whose bytes favour the edge codes
// (0, 1, 127, 128, 254, 255 …), then hill climbing from the worst points found, each round
// moving one or two of the input channels that the worst output channel reads by ±1 … ±128
// and keeping every move that makes the error larger.
//
// Each batch fills every input texture of a W×H image with one sample per pixel, runs
// runtime::execute on it and measures against runtime::reference_exact, so the search sees
// exactly what `passplan run` would. Results depend only on the plan, the graph and the
// options: the same seed gives the same worst case.

#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"

#include <array>
#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace passplan::analysis {

// Channel `channel` (0 = r … 3 = a) of the input `input` (a texture name, or "color").
struct InputChannel {
    std::string input;
    int channel = 0;
    friend auto operator<=>(const InputChannel&, const InputChannel&) = default;
};

// For each output channel r, g, b, a: the input channels its exact value depends on, sorted.
std::array<std::vector<InputChannel>, 4> output_dependencies(const ir::Graph& graph);

enum class SearchMethod : std::uint8_t { Exhaustive, Sampled };

// "exhaustive", "random+climb".
const char* name_of(SearchMethod method);

struct WorstCaseOptions {
    std::uint64_t seed = 1;
    std::uint64_t random_samples = 262144; // sampled search: the random phase (rounded up to whole batches)
    int climb_rounds = 16;                 // sampled search: rounds of hill climbing
    int climb_starts = 64;                 // the worst points each round climbs from
    int batch_width = 256;                 // a batch is batch_width × batch_height samples
    int batch_height = 256;
    std::optional<RoundingModel> rounding; // empty: the plan's
    std::optional<bool> dither;            // as runtime::ExecuteOptions::dither_override
};

struct WorstCase {
    double max_lsb = 0;                          // the largest error seen, LSB of the output format
    int channel = 0;                             // the output channel where it occurs
    std::map<std::string, runtime::Rgba8> worst_input;    // every input's value there
    std::uint64_t samples = 0;                   // input combinations evaluated
    SearchMethod method = SearchMethod::Sampled;
};

// Searches the inputs of `plan` (its textures and, when it uses it, `color`) for the largest
// error against `graph`'s exact value, in every channel the framebuffer stores. Bad plans are
// InputErrors, as for runtime::execute.
WorstCase search_worst_case(const plan::Plan& plan, const ir::Graph& graph, const WorstCaseOptions& options = {});

} // namespace passplan::analysis
