#include "runtime/measured_run.hpp"

#include "runtime/framebuffer.hpp"
#include "runtime/reference.hpp"

#include <algorithm>
#include <chrono>
#include <set>
#include <string>
#include <variant>

namespace passplan::runtime {

std::size_t temporary_count(const plan::Plan& plan) {
    std::set<std::string> temporaries;
    for (const plan::Step& step : plan.steps)
        if (const auto* copy = std::get_if<plan::Copy>(&step)) temporaries.insert(copy->temporary);
    return temporaries.size();
}

std::uint64_t reference_bytes_per_pixel(const plan::Plan& plan) { return 4 * sizeof(double) * (4 + temporary_count(plan)); }

int reference_band_rows(int width) { return std::max(1, (1 << 16) / std::max(1, width)); }

std::uint64_t framebuffer_bytes_per_pixel(PixelFormat format, int depth_bits, int stencil_bits) {
    const std::uint64_t color = info(format).is_float ? 4 * sizeof(float) : 4 * sizeof(std::uint16_t);
    return color + (depth_bits > 0 ? sizeof(std::uint32_t) : 0) + (stencil_bits > 0 ? 1 : 0);
}

std::uint64_t framebuffer_bytes_per_pixel(const plan::Plan& plan) {
    return framebuffer_bytes_per_pixel(plan.framebuffer, plan.depth_bits, plan.stencil_bits);
}

MemoryEstimate estimate_measured_run(const plan::Plan& plan, int width, int height, bool with_error) {
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    const std::size_t temporaries = temporary_count(plan);
    const std::uint64_t inputs = plan.textures.size() + (plan.uses_primary_color ? 1 : 0);
    MemoryEstimate estimate;
    estimate.add("the framebuffer", pixels * framebuffer_bytes_per_pixel(plan));
    estimate.add(std::to_string(inputs) + (inputs == 1 ? " input texture" : " input textures"), pixels * inputs * sizeof(Rgba8));
    estimate.add(std::to_string(temporaries) + (temporaries == 1 ? " temporary" : " temporaries"),
                 pixels * temporaries * sizeof(Rgba8));
    const std::uint64_t band_pixels = std::uint64_t(width) * std::uint64_t(std::min(height, reference_band_rows(width)));
    if (with_error) estimate.add("a band of the references", band_pixels * reference_bytes_per_pixel(plan));
    return estimate;
}

std::optional<ErrorMetrics> measure_against_references(const plan::Plan& plan, const ir::Graph& graph,
                                                       const Bindings& bindings, const Framebuffer& framebuffer) {
    if (graph.size() == 0) return std::nullopt;
    // The references are computed and measured a band of rows at a time.
    const int width = framebuffer.width, height = framebuffer.height;
    ErrorAccumulator accumulator(measured_colors(framebuffer), std::nullopt, true);
    const int rows = reference_band_rows(width);
    for (int row = 0; row < height; row += rows) {
        const int end = std::min(height, row + rows);
        ImageF exact = reference_exact_rows(graph, bindings, width, height, row, end);
        if (const plan::FogState* fog = output_fog(plan)) fog_exact_rows(exact, *fog, bindings, width, height, row);
        const ImageF clamped = reference_clamped_rows(plan, bindings, width, height, row, end);
        accumulator.add_rows(row, exact, &clamped);
    }
    return accumulator.finish();
}

MeasuredRun run_measured(const plan::Plan& plan, const ir::Graph& graph, const Bindings& bindings, int width, int height,
                         const ExecuteOptions& options, bool with_error) {
    MeasuredRun run{make_framebuffer(width, height, plan.framebuffer, plan.depth_bits, plan.stencil_bits), {}, 0, {}};
    const auto start = std::chrono::steady_clock::now();
    run.counters = execute(plan, bindings, run.framebuffer, options);
    run.execute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (with_error) run.error = measure_against_references(plan, graph, bindings, run.framebuffer);
    return run;
}

} // namespace passplan::runtime
