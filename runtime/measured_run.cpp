#include "runtime/measured_run.hpp"

#include "runtime/framebuffer.hpp"
#include "runtime/reference.hpp"

#include <chrono>

namespace passplan::runtime {

MeasuredRun run_measured(const plan::Plan& plan, const ir::Graph& graph, const Bindings& bindings, int width, int height,
                         const ExecuteOptions& options, bool with_error) {
    MeasuredRun run{make_framebuffer(width, height, plan.framebuffer, plan.depth_bits, plan.stencil_bits), {}, 0, {}};
    const auto start = std::chrono::steady_clock::now();
    run.counters = execute(plan, bindings, run.framebuffer, options);
    run.execute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (with_error) {
        const ImageF exact = reference_exact(graph, bindings, width, height);
        const ImageF clamped = reference_clamped(plan, bindings, width, height);
        MetricsOptions metrics_options;
        metrics_options.clamped_reference = &clamped;
        run.error = measure_error(run.framebuffer, exact, metrics_options);
    }
    return run;
}

} // namespace passplan::runtime
