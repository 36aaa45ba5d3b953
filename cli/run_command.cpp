// passplan run: execute a plan (compiled from an expression, or loaded) on the 8-bit
// pipeline, write the image, and report the error against the exact evaluation.

#include "analysis/pass_replay.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "cli/metrics_json.hpp"
#include "cli/report.hpp"
#include "compiler/compile.hpp"
#include "compiler/plan_json.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/image_io.hpp"
#include "runtime/measured_run.hpp"
#include "runtime/metrics.hpp"
#include "support/memory_limit.hpp"
#include "support/output_files.hpp"
#include "support/thread_pool.hpp"

#include <iostream>
#include <memory>

namespace passplan::cli {

namespace {

struct RunCommandOptions {
    std::string expression;
    std::string file;
    std::string plan_file;
    std::string target = "gles11";
    std::vector<std::string> bindings;
    std::string size = "256x256";
    std::string output;
    std::string rounding;
    std::string framebuffer;
    std::string dither;
    std::string report;
    int tile_size = 64;
    std::string backend = "emulator";
    bool verbose = false;
    bool quiet = false;
};

void run(const RunCommandOptions& options) {
    // --- what to run
    compiler::Target target = resolve_target_option(options.target);
    apply_framebuffer_and_rounding(target, options.framebuffer, options.rounding);
    runtime::ImageSize size = runtime::parse_size(options.size);

    compiler::CompileOptions compile_options;
    if (verbose_requested(options.verbose)) compile_options.log = &std::cerr;
    // A plan without an expression runs, and its error is not measured.
    compiler::Compiled compiled =
        plan_from_arguments(options.expression, options.file, options.plan_file, target, compile_options);
    plan::Plan& plan = compiled.plan;
    const ir::Graph& graph = compiled.graph;
    if (!options.plan_file.empty()) {
        if (!options.framebuffer.empty()) plan.framebuffer = target.framebuffer.format;
        if (!options.rounding.empty()) plan.rounding = target.rounding;
    }

    // --- memory, worked out before any of it is allocated
    const bool measure = !options.report.empty() || !options.quiet;
    MemoryEstimate memory = runtime::estimate_measured_run(plan, size.width, size.height, measure);
    const std::uint64_t pixels = std::uint64_t(size.width) * std::uint64_t(size.height);
    if (!options.output.empty()) memory.add("the output image", pixels * 2 * sizeof(plan::Rgba8)); // read back, encoded
    if (!options.report.empty()) memory.add("the per-pass replay", pixels * (runtime::framebuffer_bytes_per_pixel(plan) + 4 * sizeof(double) * 4));
    check_memory(memory, "run at " + options.size);

    // --- inputs, checked before anything runs or is written
    runtime::Bindings bindings = runtime::build_bindings(options.bindings, size);
    require_bindings(bindings, plan);
    for (const std::string& path : {options.output, options.report})
        if (!path.empty()) OutputFiles::check_destination(path);

    // --- execute, and the error against the exact value (the API's path: runtime/measured_run.hpp)
    runtime::ExecuteOptions execute_options;
    execute_options.rounding = plan.rounding;
    execute_options.tile_size = options.tile_size;
    if (options.dither == "on") execute_options.dither_override = true;
    if (options.dither == "off") execute_options.dither_override = false;
    const bool on_device = options.backend == "gl";
    runtime::MeasuredRun measured_run;
    nlohmann::ordered_json device;
    if (on_device) {
        DeviceRun run = run_on_gl(plan, bindings, size, execute_options.dither_override);
        measured_run.framebuffer = std::move(run.framebuffer);
        measured_run.execute_ms = run.execute_ms;
        device = std::move(run.device);
        if (measure) measured_run.error = runtime::measure_against_references(plan, graph, bindings, measured_run.framebuffer);
    } else {
        measured_run = runtime::run_measured(plan, graph, bindings, size.width, size.height, execute_options, measure);
    }
    const runtime::Framebuffer& framebuffer = measured_run.framebuffer;
    const runtime::ExecuteCounters& counters = measured_run.counters;
    const double execute_ms = measured_run.execute_ms;
    const std::optional<runtime::ErrorMetrics>& metrics = measured_run.error;

    // --- per pass: the rounding error accumulated up to each pass (analysis/pass_replay.hpp)
    nlohmann::ordered_json per_pass = nlohmann::ordered_json::array();
    constexpr std::size_t max_steps_measured_per_pass = 64;
    if (!options.report.empty() && !on_device && plan.steps.size() <= max_steps_measured_per_pass) {
        for (const analysis::PassMeasurement& measured : analysis::replay_passes(plan, bindings, size, execute_options).passes) {
            const auto& pass = std::get<plan::Pass>(plan.steps[measured.step]);
            nlohmann::ordered_json entry;
            entry["pass"] = measured.pass;
            entry["step"] = measured.step + 1;
            entry["result"] = pass.result;
            entry["stages"] = pass.stages.size();
            entry["blend"] = pass.blend.enabled;
            entry["rounding_max_lsb"] = measured.error.max_lsb;
            entry["rounding_mean_lsb"] = measured.error.mean_lsb;
            entry["rounding_rms_lsb"] = measured.error.rms_lsb;
            per_pass.push_back(entry);
        }
    }

    // --- outputs, all or none
    const std::string shown_expression = plan.expression.empty() ? "(no expression)" : plan.expression;
    OutputFiles outputs;
    if (!options.output.empty())
        outputs.add(options.output, runtime::encode_texture(options.output, runtime::read_rgba8(framebuffer)));
    auto summary = plan::summarize(plan);
    if (!options.report.empty()) {
        nlohmann::ordered_json report;
        report["command"] = "run";
        report["backend"] = options.backend;
        if (on_device) report["device"] = device;
        report["expression"] = plan.expression;
        report["target"] = plan.target;
        report["rounding"] = std::string(name_of(plan.rounding));
        report["framebuffer"] = std::string(info(plan.framebuffer).name);
        report["width"] = size.width;
        report["height"] = size.height;
        report["passes"] = summary.passes;
        report["copies"] = summary.copies;
        report["stages"] = summary.stages;
        report["sync_points"] = summary.sync_points;
        report["error"] = metrics ? error_json(*metrics) : nlohmann::ordered_json(nullptr);
        report["per_pass"] = per_pass;
        report["timing"]["execute_ms"] = execute_ms;
        report["timing"]["mpix_per_s"] = execute_ms > 0 ? size.width * double(size.height) / (execute_ms * 1000.0) : 0.0;
        if (!on_device) report["timing"]["threads"] = default_thread_count();
        if (!on_device) { // the device counts nothing
            report["counters"]["passes_run"] = counters.passes_run;
            report["counters"]["copies"] = counters.copies;
            report["counters"]["tiles"] = counters.tiles;
            report["counters"]["fragments"] = counters.fragments;
            report["counters"]["fragments_written"] = counters.fragments_written;
            report["counters"]["stage_evaluations"] = counters.stage_evaluations;
        }
        if (!options.output.empty()) report["output"] = options.output;
        outputs.add(options.report, render_report(report, report_format_for(options.report), "passplan run: " + shown_expression));
    }
    outputs.commit();
    if (!options.quiet) {
        std::cout << "passplan run: " << shown_expression << " on " << plan.target << " ("
                  << (on_device ? "the GL device " + device["renderer"].get<std::string>() : std::string(name_of(plan.rounding)))
                  << ", " << info(plan.framebuffer).name << "): " << summary.passes << " passes, " << summary.copies
                  << " copies, " << size.width << "x" << size.height << " in " << execute_ms << " ms; ";
        if (metrics)
            std::cout << "error max " << metrics->max_lsb << " LSB, rms " << metrics->rms_lsb << " LSB";
        else
            std::cout << "error not measured (the plan has no expression)";
        if (!options.output.empty()) std::cout << "; wrote " << options.output;
        if (!options.report.empty()) std::cout << ", " << options.report;
        std::cout << "\n";
    }
}

} // namespace

void add_run_command(CLI::App& app) {
    auto options = std::make_shared<RunCommandOptions>();
    CLI::App* command = app.add_subcommand("run", "Execute a plan on the exact 8-bit pipeline and measure its error");
    command->add_option("expression", options->expression, "The expression or program to compile and run");
    command->add_option("-f,--file", options->file, "Read the program from FILE");
    command->add_option("--plan", options->plan_file, "Run a plan FILE.json (from passplan compile --format json)");
    command->add_option("-t,--target", options->target, target_option_help())->capture_default_str();
    command->add_option("-b,--bind", options->bindings, "NAME=SPEC: a texture (or color) from a file or gradient:x, gradient:y, const:r,g,b[,a], #rrggbb[aa], checker:N, noise:SEED");
    command->add_option("-s,--size", options->size, "Framebuffer size WxH")->capture_default_str();
    command->add_option("-o,--output", options->output, "Write the image to FILE (.png, .tga, .ppm, ...)");
    command->add_option("--rounding", options->rounding, "Rounding model: exact, llvmpipe, truncate, swrast, softpipe (default: the target's)");
    command->add_option("--framebuffer", options->framebuffer, "Framebuffer format: rgba8888, rgb888, rgb565, rgba4444, rgba5551, l8, a8, rgba16, float32");
    command->add_option("--dither", options->dither, "Force dithering on or off in every pass")->check(CLI::IsMember({"on", "off"}));
    command->add_option("--report", options->report, "Write a report: FILE.json, FILE.html, or text");
    command->add_option("--tile-size", options->tile_size, "Tile side in pixels (results are the same for every size)")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    add_backend_option(command, options->backend);
    add_threads_option(command);
    command->add_flag("-v,--verbose", options->verbose, "Log each compiler pass with its result and time");
    command->add_flag("-q,--quiet", options->quiet, "Print nothing on success");
    command->final_callback([options] { run(*options); });
}

} // namespace passplan::cli
