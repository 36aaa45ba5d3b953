#pragma once
// Executes a plan on the integrated fragment pipeline: every pass is compiled once into a
// stage list (combine.hpp, fragment_ops.hpp, blend.hpp), or into one fused stage when a
// fast path matches (fast_paths.hpp), and run over 64-pixel spans, tile by tile. A tile is a
// band of whole rows: full rows keep memory access sequential, where square tiles of an image
// whose rows are a power of two bytes apart would evict each other from the cache. Every
// step of the plan, copies to temporaries included, runs on a tile while the tile is in
// cache: each is pixel for pixel. Results are the same bytes for every tile size and thread
// count, since each pixel depends only on its own history and its position: tiles run in
// parallel on the process's thread pool (support/thread_pool.hpp).
//
// Full-screen passes: every pixel is one fragment, texel (x, y) of every texture feeds pixel
// (x, y), so textures must have the framebuffer's size. The primary colour is the pass's
// constant, else the bound `color` image (or a 1×1 image as a constant), else GL's default
// current colour (1, 1, 1, 1) when the plan does not use `color`.

#include "compiler/plan.hpp"
#include "runtime/image.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>

namespace passplan::runtime {

struct ExecuteOptions {
    std::optional<RoundingModel> rounding; // empty: the plan's model
    std::optional<bool> dither_override;   // set: every pass and clear dithers (or not)
    int tile_size = 16;                    // rows per tile (band), ≥ 1
    int threads = 0;                       // threads running tiles; 0: default_thread_count()
    bool fast_paths = true;                // false: always the general stage lists
    // Called after every step with its index, e.g. for per-pass error metrics. Setting it runs
    // the steps one at a time over the whole framebuffer (same results).
    std::function<void(std::size_t step_index, const Framebuffer&)> after_step;
};

struct ExecuteCounters {
    int passes_run = 0;
    int fast_path_passes = 0;            // passes that ran as one fused stage
    int copies = 0;
    int clears = 0;
    std::uint64_t fragments = 0;         // fragments that entered the per-fragment operations
    std::uint64_t fragments_written = 0; // fragments that passed every test and were stored
    std::uint64_t stage_evaluations = 0; // texture-unit evaluations (units × fragments)
    std::uint64_t spans = 0;             // stage-list runs
    std::uint64_t tiles = 0;             // tile visits (each runs every step, or one with after_step)
};

// Runs every step of `plan` into `framebuffer`. Bad input (a texture without binding, a
// size mismatch, an invalid stage or copy) is an InputError raised before anything runs.
ExecuteCounters execute(const plan::Plan& plan, const Bindings& bindings, Framebuffer& framebuffer,
                        const ExecuteOptions& options = {});

} // namespace passplan::runtime
