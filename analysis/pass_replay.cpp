#include "analysis/pass_replay.hpp"

#include "runtime/reference.hpp"

#include <variant>

namespace passplan::analysis {

std::vector<int> pass_numbers(const plan::Plan& plan) {
    std::vector<int> numbers;
    int pass = 0;
    for (const auto& step : plan.steps) numbers.push_back(std::holds_alternative<plan::Pass>(step) ? ++pass : 0);
    return numbers;
}

PassReplay replay_passes(const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                         runtime::ExecuteOptions options) {
    PassReplay replay{runtime::make_framebuffer(size.width, size.height, plan.framebuffer, plan.depth_bits, plan.stencil_bits),
                      {},
                      {}};
    const std::vector<int> passes = pass_numbers(plan);
    options.after_step = [&](std::size_t step_index, const runtime::Framebuffer& state) {
        if (passes[step_index] == 0) return;
        plan::Plan prefix = plan;
        prefix.steps.resize(step_index + 1);
        const runtime::ImageF so_far = runtime::reference_clamped(prefix, bindings, size.width, size.height);
        replay.passes.push_back({step_index, passes[step_index], runtime::measure_error(state, so_far)});
    };
    replay.counters = runtime::execute(plan, bindings, replay.framebuffer, options);
    return replay;
}

} // namespace passplan::analysis
