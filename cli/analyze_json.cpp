#include "cli/analyze_json.hpp"

#include "cli/metrics_json.hpp"

#include <map>
#include <variant>

namespace passplan::cli {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* channel_names[] = {"r", "g", "b", "a"};

// "MODULATE(A), MODULATE(B)": each unit's function and the texture it reads.
std::string pass_function(const plan::Pass& pass) {
    if (pass.stages.empty()) return "primary colour";
    std::string text;
    for (const auto& stage : pass.stages) {
        if (!text.empty()) text += ", ";
        text += stage.mode == TexEnvMode::Combine ? std::string(name_of(stage.rgb.function)) : std::string(name_of(stage.mode));
        if (stage.mode == TexEnvMode::Combine && stage.alpha.function != stage.rgb.function)
            text += "/" + std::string(name_of(stage.alpha.function));
        if (stage.mode == TexEnvMode::Combine && stage.rgb.scale != 1) text += "×" + std::to_string(stage.rgb.scale);
        if (!stage.texture.empty()) text += "(" + stage.texture + ")";
    }
    return text;
}

std::string pass_blend(const plan::Pass& pass) {
    if (!pass.blend.enabled) return "off";
    std::string text = std::string(name_of(pass.blend.equation_rgb)) + "(" + std::string(name_of(pass.blend.source_rgb)) +
                       ", " + std::string(name_of(pass.blend.destination_rgb)) + ")";
    if (pass.blend.source_alpha != pass.blend.source_rgb || pass.blend.destination_alpha != pass.blend.destination_rgb ||
        pass.blend.equation_alpha != pass.blend.equation_rgb)
        text += " / " + std::string(name_of(pass.blend.equation_alpha)) + "(" + std::string(name_of(pass.blend.source_alpha)) +
                ", " + std::string(name_of(pass.blend.destination_alpha)) + ")";
    return text;
}

Json bound_json(const compiler::ErrorBound& bound, const std::vector<int>& passes) {
    Json json;
    json["max_lsb"] = bound.max_lsb;
    json["rounding_lsb"] = bound.rounding_lsb;
    json["saturation_lsb"] = bound.saturation_lsb;
    json["constant_lsb"] = bound.constant_lsb;
    json["higher_order_lsb"] = bound.higher_order_lsb;
    json["channel_lsb"] = bound.channel_lsb;
    json["rounding_steps"] = bound.rounding_steps;
    Json per_pass = Json::array();
    for (const auto& step : bound.steps) {
        if (passes[step.step] == 0) continue;
        per_pass.push_back({{"pass", passes[step.step]}, {"step", step.step + 1}, {"bound_lsb", step.bound_lsb},
                            {"rounding_lsb", step.rounding_lsb}, {"saturation_lsb", step.saturation_lsb},
                            {"constant_lsb", step.constant_lsb}, {"rounding_steps", step.rounding_steps},
                            {"may_saturate", step.may_saturate}});
    }
    json["per_pass"] = per_pass;
    Json sites = Json::array();
    for (const auto& site : bound.saturation_sites) {
        Json channels = Json::array();
        for (std::size_t c = 0; c < 4; ++c)
            if (site.channels[c]) channels.push_back(channel_names[c]);
        sites.push_back({{"step", site.step + 1}, {"unit", site.unit}, {"channels", channels}, {"distance_lsb", site.distance_lsb}});
    }
    json["saturation_sites"] = sites;
    return json;
}

Json attribution_json(const compiler::ErrorBound& bound, const std::vector<int>& passes) {
    Json attribution = Json::array();
    for (const auto& contribution : bound.attribution) {
        const auto& source = bound.sources[contribution.source];
        attribution.push_back({{"source", source.description}, {"kind", std::string(compiler::name_of(source.kind))},
                               {"step", source.step + 1},
                               {"pass", passes[source.step] ? Json(passes[source.step]) : Json(nullptr)},
                               {"unit", source.unit}, {"own_lsb", source.own_error_lsb}, {"lsb", contribution.lsb}});
    }
    return attribution;
}

Json candidate_json(const compiler::PlanCandidate& candidate, bool chosen) {
    Json objectives = Json::array();
    for (auto objective : candidate.objectives) objectives.push_back(compiler::name_of(objective));
    return {{"chosen", chosen}, {"objectives", objectives}, {"framebuffer", std::string(info(candidate.format).name)},
            {"passes", candidate.passes}, {"copies", candidate.copies}, {"stages", candidate.stages},
            {"sync_points", plan::sync_points_of(candidate.copies)},
            {"rounding_steps", candidate.bound.rounding_steps}, {"bound_lsb", candidate.bound.max_lsb},
            {"bound_8bit_lsb", candidate.bound_8bit_lsb}};
}

Json found_json(const analysis::AnalysisResult& result, std::uint64_t seed) {
    const analysis::Found& found = result.found;
    Json json;
    json["max_lsb"] = found.max_lsb;
    json["method"] = analysis::name_of(result.worst.method);
    json["samples"] = result.worst.samples;
    json["seed"] = seed;
    Json worst_input = Json::object();
    for (const auto& [name, value] : found.worst_input) worst_input[name] = value;
    json["source"] = found.from_bound_inputs ? "bound inputs" : "search";
    json["channel"] = channel_names[found.channel];
    if (found.pixel) json["pixel"] = {(*found.pixel)[0], (*found.pixel)[1]};
    json["worst_input"] = worst_input;
    return json;
}

} // namespace

std::string heat_map_path(const std::string& report) {
    const auto slash = report.find_last_of('/');
    const auto dot = report.find_last_of('.');
    const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
    return (has_extension ? report.substr(0, dot) : report) + ".heat.png";
}

Json analyze_report_json(const analysis::AnalyzeRequest& request, const analysis::AnalysisResult& result,
                         const std::string& report_path, bool pareto) {
    const compiler::PlanCandidate& chosen = result.chosen_candidate();
    const plan::Plan& plan = result.plan();
    const compiler::ErrorBound& bound = chosen.bound;
    const std::vector<int> passes = analysis::pass_numbers(plan);
    std::map<std::size_t, const runtime::ErrorMetrics*> after_pass;
    for (const auto& measured : result.replay.passes) after_pass[measured.step] = &measured.error;

    Json report;
    report["command"] = "analyze";
    report["expression"] = plan.expression;
    report["target"] = plan.target;
    report["rounding"] = std::string(name_of(plan.rounding));
    report["framebuffer"] = std::string(info(plan.framebuffer).name);
    report["width"] = request.size.width;
    report["height"] = request.size.height;
    Json bindings_json = Json::object();
    for (const auto& argument : result.bindings) bindings_json[argument.name] = argument.spec;
    report["bindings"] = bindings_json;
    report["optimize"] = compiler::name_of(request.optimize);
    report["max_error_lsb"] = request.max_error_lsb ? Json(*request.max_error_lsb) : Json(nullptr);
    report["passes"] = chosen.passes;
    report["copies"] = chosen.copies;
    report["stages"] = chosen.stages;
    report["sync_points"] = plan::summarize(plan).sync_points;
    report["interval_lsb"] = {result.found.max_lsb, bound.max_lsb};
    report["bound"] = bound_json(bound, passes);
    report["found"] = found_json(result, request.search.seed);
    report["error"] = error_json(result.error);
    Json per_pass = Json::array();
    for (const auto& step : bound.steps) {
        const auto* pass = std::get_if<plan::Pass>(&plan.steps[step.step]);
        if (!pass) continue;
        const runtime::ErrorMetrics& measured = *after_pass.at(step.step);
        per_pass.push_back({{"pass", passes[step.step]}, {"step", step.step + 1}, {"result", pass->result},
                            {"function", pass_function(*pass)}, {"blend", pass_blend(*pass)},
                            {"stages", pass->stages.size()}, {"rounding_steps", step.rounding_steps},
                            {"bound_lsb", step.bound_lsb}, {"rounding_bound_lsb", step.rounding_lsb},
                            {"measured_rounding_max_lsb", measured.max_lsb},
                            {"measured_rounding_mean_lsb", measured.mean_lsb}, {"may_saturate", step.may_saturate}});
    }
    report["per_pass"] = per_pass;
    report["attribution"] = attribution_json(bound, passes);
    if (!report_path.empty())
        report["heat_map"] = {{"path", heat_map_path(report_path)}, {"width", request.size.width},
                              {"height", request.size.height}, {"full_scale_lsb", bound.max_lsb}};
    if (pareto) {
        Json listed = Json::array();
        for (std::size_t i : compiler::pareto_front(result.candidates))
            listed.push_back(candidate_json(result.candidates[i], i == result.chosen));
        report["candidates"] = listed;
    }
    return report;
}

} // namespace passplan::cli
