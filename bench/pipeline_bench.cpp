// Throughput of the fragment pipeline in Mpix/s at 1024×1024, beside memcpy of the same
// bytes and beside pixman doing the same ADD and OVER on a8r8g8b8, measured in the same run.
// Each blend equation and each combine function is one single-pass plan; the 2-pass
// AB + CD plan is the project's running example. The ratios are printed at the end.
//
//   pipeline_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include "compiler/plan.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "support/thread_pool.hpp"

#include <benchmark/benchmark.h>
#include <pixman.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace passplan;
using runtime::Bindings;
using runtime::Framebuffer;
using runtime::Texture;

constexpr int side = 1024;
constexpr std::int64_t pixels = std::int64_t(side) * side;
constexpr int threads_side = 2048; // the thread-scaling plan's size

Texture noise_texture(std::uint32_t seed, int size) {
    std::mt19937 random(seed);
    Texture texture;
    texture.width = texture.height = size;
    texture.texels.resize(std::size_t(size) * std::size_t(size));
    for (auto& texel : texture.texels)
        for (auto& channel : texel) channel = std::uint8_t(random());
    return texture;
}

// Textures A..D of size² noise, made once per size.
const Bindings& bindings(int size = side) {
    static std::map<int, Bindings> shared;
    Bindings& result = shared[size];
    if (result.textures.empty()) {
        const char* names[] = {"A", "B", "C", "D"};
        for (std::uint32_t index = 0; index < 4; ++index) result.textures[names[index]] = noise_texture(index + 1, size);
    }
    return result;
}

void set_rate(benchmark::State& state, int size = side) {
    state.counters["Mpix/s"] = benchmark::Counter(double(size) * double(size) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

plan::TextureStage stage(const std::string& texture, TexEnvMode mode) {
    plan::TextureStage result;
    result.texture = texture;
    result.mode = mode;
    return result;
}

// Runs `plan` at size² on `threads` threads (one unless a benchmark measures scaling), into
// `format` under `model` (exact rgba8888 unless a benchmark compares them).
void run_plan(benchmark::State& state, const plan::Plan& plan, int threads = 1, int size = side,
              PixelFormat format = PixelFormat::Rgba8888, RoundingModel model = RoundingModel::Exact) {
    Framebuffer framebuffer = runtime::make_framebuffer(size, size, format);
    runtime::ExecuteOptions options;
    options.threads = threads;
    options.rounding = model;
    if (const char* tile = std::getenv("PASSPLAN_TILE")) options.tile_size = std::atoi(tile);
    runtime::execute(plan, bindings(size), framebuffer, options); // warm the framebuffer
    for (auto _ : state) {
        runtime::execute(plan, bindings(size), framebuffer, options);
        benchmark::ClobberMemory();
    }
    set_rate(state, size);
}

void memcpy_bench(benchmark::State& state) {
    std::vector<std::uint32_t> source(static_cast<std::size_t>(pixels), 0x12345678u);
    std::vector<std::uint32_t> destination(static_cast<std::size_t>(pixels));
    for (auto _ : state) {
        std::memcpy(destination.data(), source.data(), source.size() * sizeof(std::uint32_t));
        benchmark::DoNotOptimize(destination.data());
        benchmark::ClobberMemory();
    }
    set_rate(state);
}
BENCHMARK(memcpy_bench)->Name("memcpy_rgba8")->Unit(benchmark::kMillisecond);

// One pass: unit 0 REPLACE A, then the blend equation onto the framebuffer.
plan::Plan blend_plan(BlendEquation equation, BlendFactor source, BlendFactor destination) {
    plan::Pass pass;
    pass.stages = {stage("A", TexEnvMode::Replace)};
    pass.blend.enabled = true;
    pass.blend.equation_rgb = pass.blend.equation_alpha = equation;
    pass.blend.source_rgb = pass.blend.source_alpha = source;
    pass.blend.destination_rgb = pass.blend.destination_alpha = destination;
    plan::Plan plan;
    plan.steps = {pass};
    return plan;
}

void register_blends() {
    struct Case {
        const char* name;
        BlendEquation equation;
        BlendFactor source, destination;
    };
    const Case cases[] = {
        {"blend_ADD_one_one", BlendEquation::Add, BlendFactor::One, BlendFactor::One},
        {"blend_OVER", BlendEquation::Add, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha},
        {"blend_SUBTRACT", BlendEquation::Subtract, BlendFactor::One, BlendFactor::One},
        {"blend_REVERSE_SUBTRACT", BlendEquation::ReverseSubtract, BlendFactor::One, BlendFactor::One},
        {"blend_MIN", BlendEquation::Min, BlendFactor::One, BlendFactor::One},
        {"blend_MAX", BlendEquation::Max, BlendFactor::One, BlendFactor::One},
        {"blend_ADD_dst_color_zero", BlendEquation::Add, BlendFactor::DstColor, BlendFactor::Zero},
    };
    for (const Case& each : cases) {
        const plan::Plan plan = blend_plan(each.equation, each.source, each.destination);
        benchmark::RegisterBenchmark(each.name, [plan](benchmark::State& state) { run_plan(state, plan); })
            ->Unit(benchmark::kMillisecond);
    }
}

// One pass: unit 0 REPLACE A, unit 1 COMBINE function(TEXTURE B, PREVIOUS, CONSTANT α).
void register_combines() {
    const CombineFunction functions[] = {CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add,
                                         CombineFunction::AddSigned, CombineFunction::Interpolate,
                                         CombineFunction::Subtract, CombineFunction::Dot3Rgb,
                                         CombineFunction::Dot3Rgba};
    for (CombineFunction function : functions) {
        plan::TextureStage combine = stage("B", TexEnvMode::Combine);
        combine.rgb.function = function;
        combine.alpha.function = function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba
                                     ? CombineFunction::Modulate
                                     : function;
        combine.constant = {10, 20, 30, 128};
        plan::Pass pass;
        pass.stages = {stage("A", TexEnvMode::Replace), combine};
        plan::Plan plan;
        plan.steps = {pass};
        const std::string name = "combine_" + std::string(name_of(function));
        benchmark::RegisterBenchmark(name.c_str(), [plan](benchmark::State& state) { run_plan(state, plan); })
            ->Unit(benchmark::kMillisecond);
    }
}

// AB + CD: pass 1 A·B, pass 2 C·D blended ONE, ONE.
plan::Plan ab_plus_cd_plan() {
    plan::Pass first;
    first.stages = {stage("A", TexEnvMode::Replace), stage("B", TexEnvMode::Modulate)};
    plan::Pass second;
    second.stages = {stage("C", TexEnvMode::Replace), stage("D", TexEnvMode::Modulate)};
    second.blend.enabled = true;
    second.blend.source_rgb = second.blend.source_alpha = BlendFactor::One;
    second.blend.destination_rgb = second.blend.destination_alpha = BlendFactor::One;
    plan::Plan plan;
    plan.steps = {first, second};
    return plan;
}
void ab_plus_cd(benchmark::State& state) { run_plan(state, ab_plus_cd_plan()); }
BENCHMARK(ab_plus_cd)->Name("plan_AB_plus_CD_2pass")->Unit(benchmark::kMillisecond);

// The same under every other rounding model and into every other framebuffer format.
void register_models_and_formats() {
    for (RoundingModel model : {RoundingModel::Llvmpipe, RoundingModel::Truncate, RoundingModel::Swrast,
                                RoundingModel::Softpipe}) {
        const std::string name = "model_" + std::string(name_of(model)) + "_AB_plus_CD";
        benchmark::RegisterBenchmark(name.c_str(), [model](benchmark::State& state) {
            run_plan(state, ab_plus_cd_plan(), 1, side, PixelFormat::Rgba8888, model);
        })->Unit(benchmark::kMillisecond);
    }
    for (PixelFormat format : {PixelFormat::Rgb888, PixelFormat::Rgb565, PixelFormat::Rgba4444, PixelFormat::Rgba5551,
                               PixelFormat::L8, PixelFormat::A8, PixelFormat::Rgba16, PixelFormat::Float32}) {
        const std::string name = "format_" + std::string(info(format).name) + "_AB_plus_CD";
        benchmark::RegisterBenchmark(name.c_str(), [format](benchmark::State& state) {
            run_plan(state, ab_plus_cd_plan(), 1, side, format);
        })->Unit(benchmark::kMillisecond);
    }
}

// The same at 2048² on 1 and 2 threads, for the speed-up.
void ab_plus_cd_threads(benchmark::State& state, int threads) {
    run_plan(state, ab_plus_cd_plan(), threads, threads_side);
}
BENCHMARK_CAPTURE(ab_plus_cd_threads, one, 1)->Name("plan_AB_plus_CD_2048_1thread")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(ab_plus_cd_threads, two, 2)->Name("plan_AB_plus_CD_2048_2threads")->Unit(benchmark::kMillisecond)->UseRealTime();

// The bytes AB + CD moves at 2048², streamed with no arithmetic to speak of: four inputs of
// 4 bytes a pixel read, one output written, in bands of 64 rows on 1 and 2 threads of the
// same pool as the executor's. Its speed-up is what this machine's memory allows the plan.
void stream_bench(benchmark::State& state, int threads) {
    const std::size_t count = std::size_t(threads_side) * threads_side;
    static std::vector<std::uint32_t> inputs[4];
    static std::vector<std::uint32_t> output;
    if (output.empty()) {
        for (std::uint32_t index = 0; index < 4; ++index) inputs[index].assign(count, 0x01020304u * (index + 1));
        output.assign(count, 0);
    }
    const std::size_t band = std::size_t(64) * threads_side;
    ThreadPool& pool = shared_pool(threads);
    for (auto _ : state) {
        pool.parallel_for(count / band, [&](std::size_t index, int) {
            const std::uint32_t *a = inputs[0].data(), *b = inputs[1].data(), *c = inputs[2].data(), *d = inputs[3].data();
            std::uint32_t* out = output.data();
            for (std::size_t i = index * band; i < (index + 1) * band; ++i) out[i] = a[i] ^ b[i] ^ c[i] ^ d[i];
        });
        benchmark::DoNotOptimize(output.data());
        benchmark::ClobberMemory();
    }
    set_rate(state, threads_side);
}
BENCHMARK_CAPTURE(stream_bench, one, 1)->Name("stream_AB_plus_CD_bytes_2048_1thread")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(stream_bench, two, 2)->Name("stream_AB_plus_CD_bytes_2048_2threads")->Unit(benchmark::kMillisecond)->UseRealTime();

// The same 32 bands of work with no memory traffic at all (a multiply-add chain per band): its
// speed-up is what the cores the machine gives this process allow.
void compute_bench(benchmark::State& state, int threads) {
    ThreadPool& pool = shared_pool(threads);
    std::uint32_t results[32] = {};
    for (auto _ : state) {
        pool.parallel_for(32, [&](std::size_t index, int) {
            std::uint32_t x = std::uint32_t(index) + 1;
            for (int i = 0; i < 200000; ++i) x = x * 1664525u + 1013904223u;
            results[index] = x;
        });
        benchmark::DoNotOptimize(results);
    }
}
BENCHMARK_CAPTURE(compute_bench, one, 1)->Name("compute_32_bands_1thread")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(compute_bench, two, 2)->Name("compute_32_bands_2threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void pixman_bench(benchmark::State& state, pixman_op_t op) {
    std::mt19937 random(7);
    std::vector<std::uint32_t> source(static_cast<std::size_t>(pixels));
    std::vector<std::uint32_t> destination(static_cast<std::size_t>(pixels));
    for (auto& pixel : source) pixel = std::uint32_t(random());
    for (auto& pixel : destination) pixel = std::uint32_t(random());
    pixman_image_t* source_image =
        pixman_image_create_bits(PIXMAN_a8r8g8b8, side, side, source.data(), side * 4);
    pixman_image_t* destination_image =
        pixman_image_create_bits(PIXMAN_a8r8g8b8, side, side, destination.data(), side * 4);
    for (auto _ : state) {
        pixman_image_composite32(op, source_image, nullptr, destination_image, 0, 0, 0, 0, 0, 0, side, side);
        benchmark::DoNotOptimize(destination.data());
        benchmark::ClobberMemory();
    }
    pixman_image_unref(source_image);
    pixman_image_unref(destination_image);
    set_rate(state);
}
BENCHMARK_CAPTURE(pixman_bench, add, PIXMAN_OP_ADD)->Name("pixman_ADD")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pixman_bench, over, PIXMAN_OP_OVER)->Name("pixman_OVER")->Unit(benchmark::kMillisecond);

// Keeps the median (or the single run) time per benchmark for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& run : runs) {
            const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
            const bool single = run.run_type == Run::RT_Iteration;
            if (median || (single && !medians_.count(run.run_name.function_name)))
                medians_[run.run_name.function_name] = run.GetAdjustedRealTime();
        }
        ConsoleReporter::ReportRuns(runs);
    }
    const std::map<std::string, double>& times() const { return medians_; }

private:
    std::map<std::string, double> medians_;
};

} // namespace

int main(int argc, char** argv) {
    register_blends();
    register_combines();
    register_models_and_formats();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();

    const auto& times = reporter.times();
    auto time_of = [&](const std::string& name) {
        auto found = times.find(name);
        return found == times.end() ? 0.0 : found->second;
    };
    const double memcpy_time = time_of("memcpy_rgba8");
    // Pixel rates in Mpix/s; the 2048 benchmarks cover four times the pixels.
    auto rate_of = [&](const std::string& name, double time_ms) {
        const double size = name.find("2048") != std::string::npos ? threads_side : side;
        return time_ms > 0 ? size * size / 1e3 / time_ms : 0.0;
    };
    const double memcpy_rate = rate_of("memcpy_rgba8", memcpy_time);
    std::printf("\n%-30s %10s %10s %12s\n", "benchmark (1024x1024)", "ms", "Mpix/s", "vs memcpy");
    for (const auto& [name, time_ms] : times) {
        if (name.rfind("compute_", 0) == 0) { // no pixels
            std::printf("%-30s %10.3f\n", name.c_str(), time_ms);
            continue;
        }
        std::printf("%-30s %10.3f %10.1f %11.3fx\n", name.c_str(), time_ms, rate_of(name, time_ms),
                    memcpy_rate > 0 ? rate_of(name, time_ms) / memcpy_rate : 0.0);
    }
    auto ratio = [&](const char* ours, const char* theirs) {
        const double our_time = time_of(ours);
        const double their_time = time_of(theirs);
        if (our_time > 0 && their_time > 0)
            std::printf("%s / %s speed: %.3fx\n", ours, theirs, their_time / our_time);
    };
    std::printf("\n");
    ratio("blend_ADD_one_one", "pixman_ADD");
    ratio("blend_OVER", "pixman_OVER");
    ratio("plan_AB_plus_CD_2048_2threads", "plan_AB_plus_CD_2048_1thread");
    ratio("stream_AB_plus_CD_bytes_2048_2threads", "stream_AB_plus_CD_bytes_2048_1thread");
    ratio("compute_32_bands_2threads", "compute_32_bands_1thread");
    ratio("plan_AB_plus_CD_2048_1thread", "stream_AB_plus_CD_bytes_2048_1thread");
    ratio("plan_AB_plus_CD_2048_2threads", "stream_AB_plus_CD_bytes_2048_2threads");
    // Every other model and format against exact rgba8888 on the same plan.
    double worst_ratio = 0;
    std::string worst_name;
    for (const auto& [name, time_ms] : times)
        if ((name.rfind("model_", 0) == 0 || name.rfind("format_", 0) == 0) && time_of("plan_AB_plus_CD_2pass") > 0 &&
            time_ms / time_of("plan_AB_plus_CD_2pass") > worst_ratio) {
            worst_ratio = time_ms / time_of("plan_AB_plus_CD_2pass");
            worst_name = name;
        }
    if (worst_ratio > 0)
        std::printf("slowest model or format %s: %.2fx exact rgba8888's time\n", worst_name.c_str(), worst_ratio);
    // Every combine function and blend equation against MODULATE, the slowest first.
    const double modulate_time = time_of("combine_MODULATE");
    double slowest = 0;
    std::string slowest_name;
    for (const auto& [name, time_ms] : times)
        if ((name.rfind("combine_", 0) == 0 || name.rfind("blend_", 0) == 0) && time_ms > slowest) {
            slowest = time_ms;
            slowest_name = name;
        }
    if (modulate_time > 0 && slowest > 0)
        std::printf("slowest path %s: %.2fx MODULATE's time, %.3fx memcpy's pixel rate\n", slowest_name.c_str(),
                    slowest / modulate_time, rate_of(slowest_name, slowest) / memcpy_rate);
    // AB + CD reads four RGBA8 textures and writes one RGBA8 image: 20 bytes a pixel,
    // where memcpy moves 8 (4 read, 4 written).
    if (const double plan_time = time_of("plan_AB_plus_CD_2pass"); plan_time > 0 && memcpy_time > 0)
        std::printf("plan_AB_plus_CD_2pass byte rate / memcpy's: %.3fx\n", 20.0 / 8.0 * memcpy_time / plan_time);
    return 0;
}
