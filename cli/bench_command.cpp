// passplan bench: run time against error over a suite of expressions × targets × rounding
// models × framebuffer formats × dithering. Prints a table, writes it as CSV, JSON or text
// with --report, and plots run time against error (SVG) with the Pareto front.

#include "analysis/bench_fronts.hpp"
#include "analysis/bench_suite.hpp"
#include "analysis/builtin_suites.hpp"
#include "cli/bench_output.hpp"
#include "cli/bench_report.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "cli/report.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "support/svg_plot.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <set>

namespace passplan::cli {

namespace {

struct BenchCommandOptions {
    std::string suite = "default";
    std::string report;
    std::string plot;
    std::string size = "256x256";
    std::string repeat = "3";
    std::string targets = "gles11,gles11-ext";
    std::string roundings = "exact,llvmpipe,truncate,swrast";
    std::string formats = "rgba8888,rgb565";
    std::string dither = "off,on";
    std::string backend = "emulator";
    bool quick = false;
    bool quiet = false;
};

// What --quick changes, unless the flag is given as well.
struct QuickDefaults {
    const char* size = "64x64";
    const char* repeat = "1";
    const char* targets = "gles11";
    const char* roundings = "exact,truncate";
    const char* formats = "rgba8888";
    const char* dither = "off";
    std::size_t entries = 3; // the first entries of the suite
};

analysis::BenchConfig parse_config(const BenchCommandOptions& options) {
    analysis::BenchConfig config;
    config.repeat = int(whole_number_option(options.repeat, "--repeat", 1, max_bench_repeats));
    config.size = runtime::parse_size(options.size);
    config.targets = split_list(options.targets, "--targets");
    config.roundings.clear();
    for (const std::string& name : split_list(options.roundings, "--rounding"))
        config.roundings.push_back(rounding_option(name));
    config.formats.clear();
    for (const std::string& name : split_list(options.formats, "--formats"))
        config.formats.push_back(framebuffer_format_option(name));
    config.dither.clear();
    for (const std::string& name : split_list(options.dither, "--dither")) {
        if (name != "off" && name != "on") throw InputError("unknown dither setting '" + name + "' (use off, on)");
        config.dither.push_back(name == "on");
    }
    if (options.backend == "gl")
        config.device_run_ms = [](const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                                  bool dither) { return run_on_gl(plan, bindings, size, dither).execute_ms; };
    return config;
}

void run(const BenchCommandOptions& given, const CLI::App& command) {
    BenchCommandOptions options = given;
    const QuickDefaults quick;
    if (options.quick) {
        if (!command.count("--size")) options.size = quick.size;
        if (!command.count("--repeat")) options.repeat = quick.repeat;
        if (!command.count("--targets")) options.targets = quick.targets;
        if (!command.count("--rounding")) options.roundings = quick.roundings;
        if (!command.count("--formats")) options.formats = quick.formats;
        if (!command.count("--dither")) options.dither = quick.dither;
    }
    const analysis::BenchConfig config = parse_config(options);
    analysis::BenchSuite suite = analysis::load_bench_suite(options.suite);
    if (options.quick && suite.entries.size() > quick.entries) suite.entries.resize(quick.entries);
    const std::string plot_path = plot_path_for(options.plot, options.report, "passplan-bench.svg");
    OutputFiles::check_destination(plot_path);
    if (!options.report.empty()) OutputFiles::check_destination(options.report);

    analysis::BenchResult result;
    {
        ProgressLine progress(options.quiet);
        result = analysis::run_bench(suite, config, [&](std::size_t index, std::size_t count, const analysis::BenchKey& key) {
            progress.update(index, count, key_text(key));
        });
    }
    const std::vector<std::vector<std::size_t>> fronts = analysis::bench_fronts(result.points);
    std::set<std::size_t> on_front;
    for (const auto& front : fronts) on_front.insert(front.begin(), front.end());

    const Table table = point_table(result.points, on_front);
    std::string text = fmt::format("passplan bench: {} ({} entries), {}x{}, median of {} runs\n", suite.where,
                                   suite.entries.size(), config.size.width, config.size.height, config.repeat);
    text += render_aligned(table);
    if (config.device_run_ms) text += device_summary(result.points);
    for (const auto& skip : result.skipped)
        text += fmt::format("skipped: {} on {} ({}): {}\n", skip.entry, skip.target, info(skip.format).name, skip.reason);
    std::size_t over_bound = 0;
    for (const auto& point : result.points) over_bound += point.within_bound ? 0 : 1;
    text += fmt::format("{} points in {:.2f} s; {} on a Pareto front (*: no other plan of the entry into the same "
                        "format is faster and more exact); {} over their bound\n",
                        result.points.size(), result.wall_ms / 1000, on_front.size(), over_bound);

    // Files first, so that a failure to write one leaves the terminal without a claim.
    OutputFiles outputs;
    outputs.add(plot_path, render_svg(time_against_error(result, fronts, config)));
    if (!options.report.empty()) {
        switch (table_report_kind(options.report)) {
        case TableReportKind::Csv: outputs.add(options.report, render_csv(csv_table(result.points, on_front))); break;
        case TableReportKind::Json:
            outputs.add(options.report, json_report(suite, config, result, on_front, plot_path).dump(2) + "\n");
            break;
        case TableReportKind::Text: outputs.add(options.report, text); break;
        }
    }
    outputs.commit();
    std::cout << text << "plot: " << plot_path << "\n";
    if (!options.report.empty()) std::cout << "report: " << options.report << "\n";
}

} // namespace

void add_bench_command(CLI::App& app) {
    auto options = std::make_shared<BenchCommandOptions>();
    CLI::App* command = app.add_subcommand("bench", "Run time against error over a suite of expressions");
    command->add_option("--suite", options->suite, "A built-in suite (default) or a suite FILE.json")->capture_default_str();
    command->add_option("--report", options->report, "Write the table to FILE: .csv, .json, else text");
    command->add_option("--plot", options->plot,
                        "Write the plot (SVG) to FILE (default: the report's name with .svg, else ./passplan-bench.svg)");
    command->add_option("-s,--size", options->size, "Framebuffer size WxH")->capture_default_str();
    command->add_option("--repeat", options->repeat, "Timed runs per point (median and min..max reported)")
        ->capture_default_str();
    command->add_option("--targets", options->targets, "Comma-separated targets (built-in names or FILE.json)")
        ->capture_default_str();
    command->add_option("--rounding", options->roundings, "Comma-separated rounding models")->capture_default_str();
    command->add_option("--formats", options->formats, "Comma-separated framebuffer formats")->capture_default_str();
    command->add_option("--dither", options->dither, "off, on, or off,on")->capture_default_str();
    command->add_flag("--quick", options->quick,
                      "A tiny subset: the first 3 entries, 64x64, 1 run, gles11, exact and truncate, rgba8888, no dithering "
                      "(flags given as well win)");
    add_backend_option(command, options->backend);
    add_threads_option(command);
    command->add_flag("-q,--quiet", options->quiet, "No progress line");
    command->final_callback([options, command] { run(*options, *command); });
}

} // namespace passplan::cli
