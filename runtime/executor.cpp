#include "runtime/executor.hpp"

#include "runtime/binding_check.hpp"
#include "runtime/fragment_ops.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/pass_program.hpp"
#include "runtime/span.hpp"
#include "support/diagnostic.hpp"
#include "support/thread_pool.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <variant>

namespace passplan::runtime {

namespace {

struct CompiledStep {
    const plan::Step* step = nullptr;
    std::unique_ptr<PassProgram> pass;  // for a Pass
    Texture* temporary = nullptr;       // for a Copy: where it goes
};

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// The textures a pass may read: temporaries produced by earlier copies, then the bindings.
class TextureTable {
public:
    TextureTable(const Bindings& bindings, const Framebuffer& framebuffer)
        : bindings_(bindings), framebuffer_(framebuffer) {}

    const Texture& find(const std::string& name) const {
        if (auto temporary = temporaries_.find(name); temporary != temporaries_.end()) return temporary->second;
        auto bound = bindings_.textures.find(name);
        if (bound == bindings_.textures.end()) throw InputError(unbound_input_message(name));
        const Texture& texture = bound->second;
        if (texture.width != framebuffer_.width || texture.height != framebuffer_.height)
            throw InputError("texture '" + name + "' is " + size_text(texture.width, texture.height) +
                             " but the framebuffer is " + size_text(framebuffer_.width, framebuffer_.height));
        return texture;
    }

    // The storage a copy fills; std::map keeps it in place as other temporaries appear.
    Texture& declare_temporary(const std::string& name, TextureFormat format) {
        Texture& texture = temporaries_[name];
        texture.width = framebuffer_.width;
        texture.height = framebuffer_.height;
        texture.base_format = format;
        texture.texels.assign(std::size_t(framebuffer_.width) * std::size_t(framebuffer_.height), Rgba8{0, 0, 0, 0});
        return texture;
    }

private:
    const Bindings& bindings_;
    const Framebuffer& framebuffer_;
    std::map<std::string, Texture> temporaries_;
};

struct Tile {
    int x0, y0, x1, y1;
};

} // namespace

ExecuteCounters execute(const plan::Plan& plan, const Bindings& bindings, Framebuffer& framebuffer,
                        const ExecuteOptions& options) {
    if (options.tile_size < 1)
        throw InputError("tile size " + std::to_string(options.tile_size) + " is not at least 1");
    if (options.threads < 0 || options.threads > max_thread_count)
        throw InputError("thread count " + std::to_string(options.threads) + " is not from 0 (one per core) to " +
                         std::to_string(max_thread_count));
    const RoundingModel model = options.rounding.value_or(plan.rounding);
    const bool clear_dither = options.dither_override.value_or(false);

    // Compile and check everything before running anything.
    TextureTable textures(bindings, framebuffer);
    std::vector<CompiledStep> steps;
    int pass_number = 0;
    for (const plan::Step& step : plan.steps) {
        CompiledStep compiled;
        compiled.step = &step;
        if (const auto* pass = std::get_if<plan::Pass>(&step)) {
            const bool dither = options.dither_override.value_or(pass->dither);
            const TextureLookup find_texture = [&](const std::string& name) -> const Texture& {
                return textures.find(name);
            };
            compiled.pass = std::make_unique<PassProgram>(
                plan, *pass, ++pass_number, find_texture, bindings, framebuffer,
                PassProgramOptions{model, dither, options.fast_paths, FragmentInputs::FullScreen});
        } else if (const auto* copy = std::get_if<plan::Copy>(&step)) {
            if (!can_copy(framebuffer.format, copy->format)) {
                (void)copy_to_texture(framebuffer, copy->format, model, copy->temporary); // throws the message
            }
            compiled.temporary = &textures.declare_temporary(copy->temporary, copy->format);
        }
        steps.push_back(std::move(compiled));
    }

    ExecuteCounters counters;
    const std::uint64_t pixels = std::uint64_t(framebuffer.width) * std::uint64_t(framebuffer.height);
    const int tile_size = options.tile_size;
    const std::size_t tile_count = std::size_t((framebuffer.height + tile_size - 1) / tile_size);
    ThreadPool& pool = shared_pool(resolved_thread_count(options.threads));
    // Each worker has its thread's span and counts what it stores; the sums do not depend on
    // which worker ran which tile.
    struct WorkerState {
        std::uint64_t fragments_written = 0;
        std::uint64_t spans = 0;
    };
    std::vector<WorkerState> workers(std::size_t(pool.size()));
    for (const CompiledStep& step : steps) {
        if (step.pass) {
            ++counters.passes_run;
            counters.fast_path_passes += step.pass->fused() ? 1 : 0;
            counters.fragments += pixels;
            counters.stage_evaluations += pixels * std::uint64_t(step.pass->unit_count());
        } else if (step.temporary) {
            ++counters.copies;
        } else {
            ++counters.clears;
        }
    }
    // Runs steps [begin, end) over every tile. Every step is pixel for pixel (a full-screen
    // pass reads texel (x, y) of its textures for pixel (x, y), a copy writes texel (x, y)
    // from pixel (x, y)), so a tile runs all of them, copies included, while it is in
    // cache, and the tiles run on any threads in any order with the same bytes.
    auto run_steps = [&](std::size_t begin, std::size_t end) {
        pool.parallel_for(tile_count, [&](std::size_t tile_index, int worker_index) {
            WorkerState& worker = workers[std::size_t(worker_index)];
            const int y0 = int(tile_index) * tile_size;
            const Tile tile{0, y0, framebuffer.width, std::min(y0 + tile_size, framebuffer.height)};
            for (std::size_t index = begin; index < end; ++index) {
                const CompiledStep& step = steps[index];
                if (step.pass) {
                    const SpanLease lease;
                    worker.fragments_written += run_full_screen(*step.pass, framebuffer, tile.x0, tile.y0, tile.x1,
                                                                tile.y1, lease.span(), worker.spans);
                } else if (step.temporary) {
                    copy_rows_to_texture(framebuffer, *step.temporary, model, tile.y0, tile.y1);
                } else {
                    const auto& clear = std::get<plan::Clear>(*step.step);
                    clear_rectangle(framebuffer, clear, model, clear_dither, tile.x0, tile.y0, tile.x1, tile.y1);
                }
            }
        });
        counters.tiles += tile_count;
    };
    if (options.after_step) {
        for (std::size_t index = 0; index < steps.size(); ++index) {
            run_steps(index, index + 1);
            options.after_step(index, framebuffer);
        }
    } else if (!steps.empty()) {
        run_steps(0, steps.size());
    }
    for (const WorkerState& worker : workers) {
        counters.fragments_written += worker.fragments_written;
        counters.spans += worker.spans;
    }
    return counters;
}

} // namespace passplan::runtime
