#include "runtime/measured_run.hpp"

#include "runtime/framebuffer.hpp"
#include "runtime/reference.hpp"

#include <chrono>
#include <set>
#include <string>
#include <variant>

namespace passplan::runtime {

std::uint64_t framebuffer_bytes_per_pixel(const plan::Plan& plan) {
    const std::uint64_t color = info(plan.framebuffer).is_float ? 4 * sizeof(float) : 4 * sizeof(std::uint16_t);
    return color + (plan.depth_bits > 0 ? sizeof(std::uint32_t) : 0) + (plan.stencil_bits > 0 ? 1 : 0);
}

MemoryEstimate estimate_measured_run(const plan::Plan& plan, int width, int height, bool with_error) {
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    std::set<std::string> temporaries;
    for (const plan::Step& step : plan.steps)
        if (const auto* copy = std::get_if<plan::Copy>(&step)) temporaries.insert(copy->temporary);
    const std::uint64_t inputs = plan.textures.size() + (plan.uses_primary_color ? 1 : 0);
    MemoryEstimate estimate;
    estimate.add("the framebuffer", pixels * framebuffer_bytes_per_pixel(plan));
    estimate.add(std::to_string(inputs) + (inputs == 1 ? " input texture" : " input textures"), pixels * inputs * sizeof(Rgba8));
    estimate.add(std::to_string(temporaries.size()) + (temporaries.size() == 1 ? " temporary" : " temporaries"),
                 pixels * temporaries.size() * sizeof(Rgba8));
    // The exact reference, and the clamped one with its framebuffer, temporaries and one
    // texture read at a time, all four doubles per pixel.
    if (with_error) estimate.add("the exact and clamped references", pixels * 4 * sizeof(double) * (4 + temporaries.size()));
    return estimate;
}

MeasuredRun run_measured(const plan::Plan& plan, const ir::Graph& graph, const Bindings& bindings, int width, int height,
                         const ExecuteOptions& options, bool with_error) {
    MeasuredRun run{make_framebuffer(width, height, plan.framebuffer, plan.depth_bits, plan.stencil_bits), {}, 0, {}};
    const auto start = std::chrono::steady_clock::now();
    run.counters = execute(plan, bindings, run.framebuffer, options);
    run.execute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (with_error && graph.size() > 0) {
        const ImageF exact = reference_exact(graph, bindings, width, height);
        const ImageF clamped = reference_clamped(plan, bindings, width, height);
        MetricsOptions metrics_options;
        metrics_options.clamped_reference = &clamped;
        run.error = measure_error(run.framebuffer, exact, metrics_options);
    }
    return run;
}

} // namespace passplan::runtime
