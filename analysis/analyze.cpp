#include "analysis/analyze.hpp"

#include "compiler/compile.hpp"
#include "runtime/measured_run.hpp"
#include "runtime/reference.hpp"
#include "support/memory_limit.hpp"

#include <algorithm>
#include <set>

namespace passplan::analysis {

namespace {

Found found_of(const WorstCase& worst, const runtime::ErrorMetrics& error, const runtime::ImageF& error_image,
               const runtime::Bindings& inputs) {
    Found found;
    found.max_lsb = std::max(worst.max_lsb, error.max_lsb);
    if (!(error.max_lsb > worst.max_lsb)) {
        found.channel = worst.channel;
        found.worst_input = worst.worst_input;
        return found;
    }
    const auto at = std::size_t(std::max_element(error_image.rgba.begin(), error_image.rgba.end()) - error_image.rgba.begin());
    const int x = int(at / 4 % std::size_t(error_image.width)), y = int(at / 4 / std::size_t(error_image.width));
    found.from_bound_inputs = true;
    found.channel = int(at % 4);
    found.pixel = std::array<int, 2>{x, y};
    for (const auto& [name, texture] : inputs.textures) found.worst_input[name] = texture.at(x, y);
    if (inputs.primary_color) {
        const auto& color = *inputs.primary_color;
        found.worst_input[std::string(runtime::primary_color_name)] =
            color.width == 1 && color.height == 1 ? color.at(0, 0) : color.at(x, y);
    }
    return found;
}

} // namespace

std::vector<runtime::BindingArgument> complete_bindings(const std::vector<std::string>& given, const plan::Plan& plan,
                                                        const std::vector<std::string>& also) {
    std::vector<runtime::BindingArgument> bindings;
    std::set<std::string> bound;
    for (const auto& text : given) {
        bindings.push_back(runtime::parse_binding_argument(text));
        bound.insert(bindings.back().name);
    }
    std::vector<std::string> inputs = plan.textures;
    for (const auto& name : also)
        if (std::find(inputs.begin(), inputs.end(), name) == inputs.end()) inputs.push_back(name);
    if (plan.uses_primary_color) inputs.emplace_back(runtime::primary_color_name);
    if (plan::uses_fog(plan)) inputs.emplace_back(runtime::fog_coordinate_name);
    std::size_t defaults = 0;
    for (const auto& input : inputs)
        if (!bound.count(input)) bindings.push_back({input, default_binding(defaults++)});
    return bindings;
}

std::string default_binding(std::size_t index) {
    if (index == 0) return "gradient:x";
    if (index == 1) return "gradient:y";
    return "noise:" + std::to_string(index - 1);
}

AnalysisResult analyze_plan(const AnalyzeRequest& request) {
    AnalysisResult result;
    compiler::CandidateOptions candidate_options;
    candidate_options.formats = request.formats;
    candidate_options.log = request.log;
    result.candidates = compiler::plan_candidates(request.source, request.where, request.target, candidate_options);
    result.chosen = compiler::choose_candidate(result.candidates, request.optimize, request.max_error_lsb, request.named,
                                               request.target.name);
    const plan::Plan& plan = result.plan();
    result.graph = compiler::lower_source(request.source, request.where);

    // Memory, before any of it is allocated: the run with its references, the replay's
    // framebuffer, the error image and the heat map a report encodes.
    const std::uint64_t pixels = std::uint64_t(request.size.width) * std::uint64_t(request.size.height);
    MemoryEstimate memory = runtime::estimate_measured_run(plan, request.size.width, request.size.height, false);
    memory.add("the exact and clamped references", pixels * runtime::reference_bytes_per_pixel(plan));
    memory.add("the replay's framebuffer", pixels * runtime::framebuffer_bytes_per_pixel(plan));
    memory.add("the error image and heat map", pixels * (4 * sizeof(double) + 2 * sizeof(plan::Rgba8)));
    check_memory(memory, "analyze at " + std::to_string(request.size.width) + "x" + std::to_string(request.size.height));

    // The exact value is the program's as written, which may read a texture its plan does not
    // (an equal form cancelled it: (A + B)·C − A·C is B·C): every one is bound.
    std::vector<std::string> written_textures;
    for (ir::NodeId id : ir::live_nodes(result.graph))
        if (result.graph[id].op == ir::Op::Texture) written_textures.push_back(result.graph[id].name);
    result.bindings = complete_bindings(request.bindings, plan, written_textures);
    result.inputs = runtime::build_bindings(result.bindings, request.size);
    runtime::check_bindings_cover(result.inputs, plan.textures, plan.uses_primary_color);

    result.replay = replay_passes(plan, result.inputs, request.size, {});
    const int width = request.size.width, height = request.size.height;
    const runtime::ImageF exact = runtime::reference_exact(result.graph, result.inputs, width, height);
    const runtime::ImageF clamped = runtime::reference_clamped(plan, result.inputs, width, height);
    runtime::MetricsOptions metrics_options;
    metrics_options.clamped_reference = &clamped;
    const runtime::Framebuffer* measured = &result.replay.framebuffer;
    runtime::Framebuffer on_device;
    if (request.device_run) {
        on_device = request.device_run(plan, result.inputs, request.size);
        std::size_t differing = 0;
        for (std::size_t i = 0; i < on_device.color.size(); ++i)
            differing += on_device.color[i] != result.replay.framebuffer.color[i] ? 1 : 0;
        result.device_differing_values = differing;
        measured = &on_device;
    }
    result.error = runtime::measure_error(*measured, exact, metrics_options);
    result.error_image = runtime::error_image_lsb(*measured, exact);

    result.worst = search_worst_case(plan, result.graph, request.search);
    result.found = found_of(result.worst, result.error, result.error_image, result.inputs);
    return result;
}

} // namespace passplan::analysis
