// passplan analyze: the precision of a compiled expression as an interval [found, bound] —
// the static bound of the plan (compiler/bound.hpp), the worst error a search of its inputs
// reaches (analysis/worst_case_search.hpp) — with the error measured on bound inputs, per pass
// and per error source, a heat map, and a choice between plans by passes and bound
// (compiler/plan_candidates.hpp). The report's fields are listed in docs/cli.md.

#include "cli/analyze_report.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/metrics_json.hpp"
#include "cli/report.hpp"
#include "compiler/compile.hpp"
#include "compiler/plan_candidates.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"
#include "runtime/reference.hpp"
#include "analysis/worst_case_search.hpp"
#include "support/diagnostic.hpp"
#include "support/output_files.hpp"
#include "support/png_encode.hpp"

#include <algorithm>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

namespace passplan::cli {

namespace {

using Json = nlohmann::ordered_json;

struct AnalyzeCommandOptions {
    std::string expression;
    std::string file;
    std::string target = "gles11";
    std::string rounding;
    std::string framebuffer;
    std::string formats;
    std::vector<std::string> bindings;
    std::string size = "256x256";
    std::string report;
    std::string optimize = "time";
    std::optional<double> max_error;
    bool pareto = false;
    std::uint64_t seed = 1;
    std::uint64_t samples = 262144;
    bool verbose = false;
    bool quiet = false;
};

constexpr const char* channel_names[] = {"r", "g", "b", "a"};

// Inputs the user did not bind get these, in the order of the plan's textures, then `color`:
// with A and B the first two, a 256×256 run enumerates every pair of their codes.
std::string default_binding(std::size_t index) {
    if (index == 0) return "gradient:x";
    if (index == 1) return "gradient:y";
    return "noise:" + std::to_string(index - 1);
}

// The --bind arguments completed with defaults for every input the plan reads.
std::vector<runtime::BindingArgument> complete_bindings(const std::vector<std::string>& given, const plan::Plan& plan) {
    std::vector<runtime::BindingArgument> bindings;
    std::set<std::string> bound;
    for (const auto& text : given) {
        bindings.push_back(runtime::parse_binding_argument(text));
        bound.insert(bindings.back().name);
    }
    std::vector<std::string> inputs = plan.textures;
    if (plan.uses_primary_color) inputs.emplace_back(runtime::primary_color_name);
    std::size_t defaults = 0;
    for (const auto& input : inputs)
        if (!bound.count(input)) bindings.push_back({input, default_binding(defaults++)});
    return bindings;
}

std::vector<PixelFormat> parse_formats(const std::string& list, PixelFormat first) {
    std::vector<PixelFormat> formats{first};
    std::istringstream in(list);
    for (std::string name; std::getline(in, name, ',');) {
        const PixelFormat format = framebuffer_format_option(name, " in --formats");
        if (std::find(formats.begin(), formats.end(), format) == formats.end()) formats.push_back(format);
    }
    return formats;
}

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

// The pass number of each step (0 for copies and clears).
std::vector<int> pass_numbers(const plan::Plan& plan) {
    std::vector<int> numbers;
    int pass = 0;
    for (const auto& step : plan.steps) numbers.push_back(std::holds_alternative<plan::Pass>(step) ? ++pass : 0);
    return numbers;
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
            {"rounding_steps", candidate.bound.rounding_steps}, {"bound_lsb", candidate.bound.max_lsb},
            {"bound_8bit_lsb", candidate.bound_8bit_lsb}};
}

// The worst error seen: the search's, or the bound inputs' where they did worse (a sampled
// search can miss what a given image holds).
Json found_json(const analysis::WorstCase& worst, const runtime::ErrorMetrics& metrics, const runtime::ImageF& error_image,
                const runtime::Bindings& bindings, std::uint64_t seed) {
    Json found;
    found["max_lsb"] = std::max(worst.max_lsb, metrics.max_lsb);
    found["method"] = analysis::name_of(worst.method);
    found["samples"] = worst.samples;
    found["seed"] = seed;
    Json worst_input = Json::object();
    if (metrics.max_lsb > worst.max_lsb) {
        const auto at = std::size_t(std::max_element(error_image.rgba.begin(), error_image.rgba.end()) - error_image.rgba.begin());
        const int x = int(at / 4 % std::size_t(error_image.width)), y = int(at / 4 / std::size_t(error_image.width));
        found["source"] = "bound inputs";
        found["channel"] = channel_names[at % 4];
        for (const auto& [name, texture] : bindings.textures) worst_input[name] = texture.at(x, y);
        if (bindings.primary_color) {
            const auto& color = *bindings.primary_color;
            worst_input[std::string(runtime::primary_color_name)] =
                color.width == 1 && color.height == 1 ? color.at(0, 0) : color.at(x, y);
        }
        found["pixel"] = {x, y};
    } else {
        found["source"] = "search";
        found["channel"] = channel_names[worst.channel];
        for (const auto& [name, value] : worst.worst_input) worst_input[name] = value;
    }
    found["worst_input"] = worst_input;
    return found;
}

// "a.html" → "a.heat.png", "out/r" → "out/r.heat.png".
std::string heat_map_path(const std::string& report) {
    const auto slash = report.find_last_of('/');
    const auto dot = report.find_last_of('.');
    const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
    return (has_extension ? report.substr(0, dot) : report) + ".heat.png";
}

void analyze(const AnalyzeCommandOptions& options) {
    // --- what to analyze: every check before anything runs
    compiler::Target target = compiler::resolve_target(options.target);
    apply_framebuffer_and_rounding(target, options.framebuffer, options.rounding);
    auto optimize = compiler::optimize_from_name(options.optimize);
    if (!optimize) throw InputError("unknown --optimize '" + options.optimize + "' (use time, error or balanced)");
    if (options.max_error && !(*options.max_error >= 0))
        throw InputError("--max-error must be a number of LSB ≥ 0");
    const std::vector<PixelFormat> formats = parse_formats(options.formats, target.framebuffer.format);
    const runtime::ImageSize size = runtime::parse_size(options.size);
    const ProgramSource source = read_program_source(options.expression, options.file);

    compiler::CandidateOptions candidate_options;
    candidate_options.formats = formats;
    if (verbose_requested(options.verbose)) candidate_options.log = &std::cerr;
    const auto candidates = compiler::plan_candidates(source.text, source.where, target, candidate_options);
    const std::string named = options.file.empty() ? source.text : options.file;
    const std::size_t chosen_index = compiler::choose_candidate(candidates, *optimize, options.max_error, named, target.name);
    const compiler::PlanCandidate& chosen = candidates[chosen_index];
    const plan::Plan& plan = chosen.plan;
    const ir::Graph graph = compiler::lower_source(source.text, source.where);

    const auto binding_arguments = complete_bindings(options.bindings, plan);
    const runtime::Bindings bindings = runtime::build_bindings(binding_arguments, size);
    runtime::check_bindings_cover(bindings, plan.textures, plan.uses_primary_color);
    if (!options.report.empty()) {
        OutputFiles::check_destination(options.report);
        OutputFiles::check_destination(heat_map_path(options.report));
    }

    // --- measured on the bound inputs, whole and after every pass
    runtime::Framebuffer framebuffer =
        runtime::make_framebuffer(size.width, size.height, plan.framebuffer, plan.depth_bits, plan.stencil_bits);
    const std::vector<int> passes = pass_numbers(plan);
    std::vector<runtime::ErrorMetrics> after_pass(plan.steps.size());
    runtime::ExecuteOptions execute_options;
    execute_options.after_step = [&](std::size_t step_index, const runtime::Framebuffer& state) {
        if (passes[step_index] == 0) return;
        plan::Plan prefix = plan;
        prefix.steps.resize(step_index + 1);
        after_pass[step_index] = runtime::measure_error(state, runtime::reference_clamped(prefix, bindings, size.width, size.height));
    };
    runtime::execute(plan, bindings, framebuffer, execute_options);
    const runtime::ImageF exact = runtime::reference_exact(graph, bindings, size.width, size.height);
    const runtime::ImageF clamped = runtime::reference_clamped(plan, bindings, size.width, size.height);
    runtime::MetricsOptions metrics_options;
    metrics_options.clamped_reference = &clamped;
    const runtime::ErrorMetrics metrics = runtime::measure_error(framebuffer, exact, metrics_options);
    const runtime::ImageF error_image = runtime::error_image_lsb(framebuffer, exact);

    // --- the worst case the inputs can reach
    analysis::WorstCaseOptions search_options;
    search_options.seed = options.seed;
    search_options.random_samples = options.samples;
    const analysis::WorstCase worst = analysis::search_worst_case(plan, graph, search_options);

    // --- the report
    const compiler::ErrorBound& bound = chosen.bound;
    Json report;
    report["command"] = "analyze";
    report["expression"] = plan.expression;
    report["target"] = plan.target;
    report["rounding"] = std::string(name_of(plan.rounding));
    report["framebuffer"] = std::string(info(plan.framebuffer).name);
    report["width"] = size.width;
    report["height"] = size.height;
    Json bindings_json = Json::object();
    for (const auto& argument : binding_arguments) bindings_json[argument.name] = argument.spec;
    report["bindings"] = bindings_json;
    report["optimize"] = compiler::name_of(*optimize);
    report["max_error_lsb"] = options.max_error ? Json(*options.max_error) : Json(nullptr);
    report["passes"] = chosen.passes;
    report["copies"] = chosen.copies;
    report["stages"] = chosen.stages;
    report["interval_lsb"] = {std::max(worst.max_lsb, metrics.max_lsb), bound.max_lsb};
    report["bound"] = bound_json(bound, passes);
    report["found"] = found_json(worst, metrics, error_image, bindings, options.seed);
    report["error"] = error_json(metrics);
    Json per_pass = Json::array();
    for (const auto& step : bound.steps) {
        const auto* pass = std::get_if<plan::Pass>(&plan.steps[step.step]);
        if (!pass) continue;
        const auto& measured = after_pass[step.step];
        per_pass.push_back({{"pass", passes[step.step]}, {"step", step.step + 1}, {"result", pass->result},
                            {"function", pass_function(*pass)}, {"blend", pass_blend(*pass)},
                            {"stages", pass->stages.size()}, {"rounding_steps", step.rounding_steps},
                            {"bound_lsb", step.bound_lsb}, {"rounding_bound_lsb", step.rounding_lsb},
                            {"measured_rounding_max_lsb", measured.max_lsb},
                            {"measured_rounding_mean_lsb", measured.mean_lsb}, {"may_saturate", step.may_saturate}});
    }
    report["per_pass"] = per_pass;
    report["attribution"] = attribution_json(bound, passes);
    std::string heat_png;
    if (!options.report.empty()) {
        heat_png = encode_png_rgba8(size.width, size.height, heat_map_pixels(error_image, bound.max_lsb));
        report["heat_map"] = {{"path", heat_map_path(options.report)}, {"width", size.width}, {"height", size.height},
                              {"full_scale_lsb", bound.max_lsb}};
    }
    if (options.pareto) {
        Json listed = Json::array();
        for (std::size_t i : compiler::pareto_front(candidates)) listed.push_back(candidate_json(candidates[i], i == chosen_index));
        report["candidates"] = listed;
    }

    // --- outputs: the heat map, then the report, each whole or not at all
    const std::string text = render_analyze_text(report);
    if (!options.report.empty()) {
        OutputFiles outputs;
        const ReportFormat format = report_format_for(options.report);
        outputs.add(options.report, format == ReportFormat::Json   ? report.dump(2) + "\n"
                                    : format == ReportFormat::Html ? render_analyze_html(report, heat_png)
                                                                   : text);
        outputs.add(heat_map_path(options.report), std::move(heat_png));
        outputs.commit();
    }
    if (options.quiet) return;
    if (options.report.empty() || report_format_for(options.report) == ReportFormat::Text) {
        std::cout << text;
    } else {
        std::cout << "passplan analyze: " << plan.expression << " on " << plan.target << ": " << chosen.passes
                  << " passes, bound " << bound.max_lsb << " LSB, found " << std::max(worst.max_lsb, metrics.max_lsb) << " LSB ("
                  << analysis::name_of(worst.method) << "), measured " << metrics.max_lsb << " LSB; wrote " << options.report
                  << ", " << heat_map_path(options.report) << "\n";
    }
}

} // namespace

void add_analyze_command(CLI::App& app) {
    auto options = std::make_shared<AnalyzeCommandOptions>();
    CLI::App* command = app.add_subcommand("analyze", "Bound and measure the precision of a compiled expression");
    command->add_option("expression", options->expression, "The expression or program to analyze");
    command->add_option("-f,--file", options->file, "Read the program from FILE");
    command->add_option("-t,--target", options->target, target_option_help)->capture_default_str();
    command->add_option("--rounding", options->rounding, "Rounding model: exact, llvmpipe, truncate, swrast (default: the target's)");
    command->add_option("--framebuffer", options->framebuffer, "Framebuffer format (default: the target's)");
    command->add_option("--formats", options->formats, "Also consider plans for these framebuffer formats, e.g. rgba16,float32");
    command->add_option("-b,--bind", options->bindings, "NAME=SPEC as for run; unbound inputs get gradient:x, gradient:y, noise:1, noise:2, ...");
    command->add_option("-s,--size", options->size, "Size WxH of the bound inputs")->capture_default_str();
    command->add_option("--report", options->report, "Write a report: FILE.json, FILE.html, or text; and FILE.heat.png");
    command->add_option("--optimize", options->optimize, "Choose the plan for time, error or balanced")->capture_default_str();
    command->add_option("--max-error", options->max_error, "Choose a plan whose bound is within LSB (exit 2 if none is)");
    command->add_flag("--pareto", options->pareto, "List the non-dominated plans (passes, copies, bound)");
    command->add_option("--seed", options->seed, "Seed of the worst-case search")->capture_default_str();
    command->add_option("--samples", options->samples, "Random samples before hill climbing (when not exhaustive)")
        ->capture_default_str();
    command->add_flag("-v,--verbose", options->verbose, "Log each compiler pass with its result and time");
    command->add_flag("-q,--quiet", options->quiet, "Print nothing on success");
    command->final_callback([options] { analyze(*options); });
}

} // namespace passplan::cli
