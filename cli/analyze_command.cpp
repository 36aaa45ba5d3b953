// passplan analyze: the precision of a compiled expression as an interval [found, bound]
// (analysis/analyze.hpp), written as text, JSON or a self-contained HTML page with a heat map.
// The report's fields are listed in docs/cli.md.

#include "analysis/analyze.hpp"
#include "cli/analyze_json.hpp"
#include "cli/analyze_report.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "cli/report.hpp"
#include "compiler/compile.hpp"
#include "support/diagnostic.hpp"
#include "support/output_files.hpp"
#include "support/png_encode.hpp"

#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>

namespace passplan::cli {

namespace {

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
    std::string seed = "1";
    std::string samples = "262144";
    std::string backend = "emulator";
    bool verbose = false;
    bool quiet = false;
};

std::vector<PixelFormat> parse_formats(const std::string& list, PixelFormat first) {
    std::vector<PixelFormat> formats{first};
    std::istringstream in(list);
    for (std::string name; std::getline(in, name, ',');) {
        const PixelFormat format = framebuffer_format_option(name, " in --formats");
        if (std::find(formats.begin(), formats.end(), format) == formats.end()) formats.push_back(format);
    }
    return formats;
}

void analyze(const AnalyzeCommandOptions& options) {
    // --- what to analyze: every check before anything runs
    analysis::AnalyzeRequest request;
    request.target = resolve_target_option(options.target);
    apply_framebuffer_and_rounding(request.target, options.framebuffer, options.rounding);
    const auto optimize = compiler::optimize_from_name(options.optimize);
    if (!optimize) throw InputError("unknown --optimize '" + options.optimize + "' (use time, error or balanced)");
    request.optimize = *optimize;
    if (options.max_error && !(*options.max_error >= 0))
        throw InputError("--max-error must be a number of LSB ≥ 0");
    request.max_error_lsb = options.max_error;
    request.formats = parse_formats(options.formats, request.target.framebuffer.format);
    request.size = runtime::parse_size(options.size);
    ProgramSource source = read_program_source(options.expression, options.file);
    request.named = options.file.empty() ? source.text : options.file;
    request.source = std::move(source.text);
    request.where = std::move(source.where);
    request.bindings = options.bindings;
    request.search.seed = whole_number_option(options.seed, "--seed", 0, UINT64_MAX);
    request.search.random_samples = whole_number_option(options.samples, "--samples", 1, max_search_samples);
    if (verbose_requested(options.verbose)) request.log = &std::cerr;
    nlohmann::ordered_json device;
    if (options.backend == "gl")
        request.device_run = [&device](const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size) {
            DeviceRun run = run_on_gl(plan, bindings, size, std::nullopt);
            device = std::move(run.device);
            return std::move(run.framebuffer);
        };
    if (!options.report.empty()) {
        OutputFiles::check_destination(options.report);
        OutputFiles::check_destination(heat_map_path(options.report));
    }

    const analysis::AnalysisResult result = analysis::analyze_plan(request);
    nlohmann::ordered_json report = analyze_report_json(request, result, options.report, options.pareto);
    if (request.device_run) {
        report["backend"] = "gl";
        report["device"] = device;
        report["device_differing_values"] = *result.device_differing_values;
    }

    // --- outputs: the report and its heat map, both or neither
    const std::string text = render_analyze_text(report);
    if (!options.report.empty()) {
        const double full_scale = result.chosen_candidate().bound.max_lsb;
        std::string heat_png = encode_png_rgba8(request.size.width, request.size.height,
                                                heat_map_pixels(result.error_image, full_scale));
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
        return;
    }
    const plan::Plan& plan = result.plan();
    std::cout << "passplan analyze: " << plan.expression << " on " << plan.target << ": " << result.chosen_candidate().passes
              << " passes, bound " << result.chosen_candidate().bound.max_lsb << " LSB, found " << result.found.max_lsb
              << " LSB (" << analysis::name_of(result.worst.method) << "), measured " << result.error.max_lsb
              << " LSB; wrote " << options.report << ", " << heat_map_path(options.report) << "\n";
}

} // namespace

void add_analyze_command(CLI::App& app) {
    auto options = std::make_shared<AnalyzeCommandOptions>();
    CLI::App* command = app.add_subcommand("analyze", "Bound and measure the precision of a compiled expression");
    command->add_option("expression", options->expression, "The expression or program to analyze");
    command->add_option("-f,--file", options->file, "Read the program from FILE");
    add_backend_option(command, options->backend);
    add_threads_option(command);
    command->add_option("-t,--target", options->target, target_option_help())->capture_default_str();
    command->add_option("--rounding", options->rounding, "Rounding model: exact, llvmpipe, truncate, swrast, softpipe (default: the target's)");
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
