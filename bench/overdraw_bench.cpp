// Skipping what a scene does not need: examples/scenes/overdraw.json (32 opaque full-screen
// layers listed back to front) rendered with and without skipping. Besides the times, each
// benchmark reports fragments shaded per visible pixel (1.0 is the least a scene can shade).

#include "scene/prepare.hpp"
#include "scene/render.hpp"
#include "scene/scene_json.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace passplan::scene;

const Scene& overdraw_scene() {
    static const Scene scene = load_scene_file(std::string(PASSPLAN_SOURCE_DIR) + "/examples/scenes/overdraw.json");
    return scene;
}

void render_overdraw(benchmark::State& state, bool skip) {
    const PreparedScene prepared = prepare_scene(overdraw_scene());
    RenderOptions options;
    options.skip = skip;
    RenderCounters counters;
    for (auto _ : state) {
        RenderResult result = render_scene(prepared, options);
        benchmark::ClobberMemory();
        counters = result.counters;
    }
    const double visible = double(counters.visible_pixels);
    state.counters["shaded_per_visible_pixel"] = double(counters.fragments.shaded) / visible;
    state.counters["rasterized_per_visible_pixel"] = double(counters.fragments.rasterized) / visible;
    state.SetItemsProcessed(state.iterations() * std::int64_t(visible));
}

void BM_OverdrawWithSkipping(benchmark::State& state) { render_overdraw(state, true); }
void BM_OverdrawWithoutSkipping(benchmark::State& state) { render_overdraw(state, false); }

BENCHMARK(BM_OverdrawWithSkipping)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverdrawWithoutSkipping)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
