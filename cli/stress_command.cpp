// passplan stress: numerical stability of long pass chains. Every chain of the suite is
// measured after N = 1, 2, 5, …, max passes against its own real arithmetic and the static
// bound; the table shows the error's growth, stuck pixels, drift and what dithering does.
// Exit status 1 (after the report and the plot are written) when a bound is violated.

#include "analysis/stress_chains.hpp"
#include "cli/bench_output.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/stress_report.hpp"
#include "support/diagnostic.hpp"
#include "support/output_files.hpp"
#include "support/svg_plot.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <memory>

namespace passplan::cli {

namespace {

struct StressCommandOptions {
    std::string max_passes = "1000";
    std::string report;
    std::string plot;
    bool quick = false;
    std::string seed = "1";
    std::string rounding = "exact";
    std::string format = "rgba8888";
    double bound_scale = 1.0; // hidden: tests inject a violation with a bound too small
    bool quiet = false;
};

constexpr const char* quick_max_passes = "100";

void run(const StressCommandOptions& given, const CLI::App& command) {
    StressCommandOptions options = given;
    if (options.quick && !command.count("--max-passes")) options.max_passes = quick_max_passes;
    const int max_passes = int(whole_number_option(options.max_passes, "--max-passes", 1, max_stress_passes));
    const std::uint64_t seed = whole_number_option(options.seed, "--seed", 0, UINT64_MAX);
    if (!(options.bound_scale > 0)) throw InputError("--scale-bound must be positive");
    const RoundingModel model = rounding_option(options.rounding);

    const PixelFormat format = framebuffer_format_option(options.format);
    if (info(format).is_float || info(format).bits[0] == 0)
        throw InputError("passplan stress measures colour codes: framebuffer format '" + options.format +
                         "' has none (use rgba8888, rgb888, rgb565, rgba4444, rgba5551, l8 or rgba16)");

    analysis::StressOptions stress_options;
    stress_options.max_passes = max_passes;
    stress_options.rounding = model;
    stress_options.format = format;
    stress_options.bound_scale = options.bound_scale;
    const std::vector<analysis::StressCase> cases =
        options.quick ? analysis::quick_stress_cases() : analysis::default_stress_cases(seed);
    const std::string plot_path = plot_path_for(options.plot, options.report, "passplan-stress.svg");
    OutputFiles::check_destination(plot_path);
    if (!options.report.empty()) OutputFiles::check_destination(options.report);

    const auto started = std::chrono::steady_clock::now();
    analysis::StressResult result;
    {
        ProgressLine progress(options.quiet);
        result = analysis::run_stress(cases, stress_options,
                                     [&](std::size_t index, std::size_t count, const analysis::StressCase& stress_case) {
                                         progress.update(index, count, stress_case.name);
                                     });
    }
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    const std::string text = text_tables(result, stress_options, wall_ms);

    OutputFiles outputs;
    outputs.add(plot_path, render_svg(growth_plot(result, stress_options)));
    if (!options.report.empty()) {
        switch (table_report_kind(options.report)) {
        case TableReportKind::Csv: outputs.add(options.report, render_csv(csv_table(result))); break;
        case TableReportKind::Text: outputs.add(options.report, text); break;
        case TableReportKind::Json:
            outputs.add(options.report,
                        stress_report_json(result, stress_options, seed, wall_ms, plot_path).dump(2) + "\n");
            break;
        }
    }
    outputs.commit();
    std::cout << text << "plot: " << plot_path << "\n";
    if (!options.report.empty()) std::cout << "report: " << options.report << "\n";
    if (!result.violations.empty()) {
        constexpr std::size_t listed = 10; // the report has them all
        for (std::size_t i = 0; i < result.violations.size() && i < listed; ++i) {
            const auto& violation = result.violations[i];
            std::cerr << fmt::format("passplan stress: bound violated: {} at N={}{}: measured {:.6f} LSB > bound {:.6f} LSB\n",
                                     violation.case_name, violation.passes, violation.dithered ? " (dithered)" : "",
                                     violation.measured_lsb, violation.bound_lsb);
        }
        if (result.violations.size() > listed)
            std::cerr << fmt::format("passplan stress: and {} more bound violations (see the report)\n",
                                     result.violations.size() - listed);
        std::cout.flush();
        throw ExitStatus{1};
    }
}

} // namespace

void add_stress_command(CLI::App& app) {
    auto options = std::make_shared<StressCommandOptions>();
    CLI::App* command = app.add_subcommand("stress", "Numerical stability of long pass chains against the bound");
    command->add_option("--max-passes", options->max_passes, "Longest chain N (measured at 1, 2, 5, 10, ... and N)")
        ->capture_default_str();
    command->add_option("--report", options->report, "Write the table to FILE: .csv, .json, else text");
    command->add_option("--plot", options->plot,
                        "Write the plot (SVG) to FILE (default: the report's name with .svg, else ./passplan-stress.svg)");
    command->add_flag("--quick", options->quick, "Feedback, equal mix and modulation only, N up to 100");
    command->add_option("--seed", options->seed, "Seed of the random chains")->capture_default_str();
    command->add_option("--rounding", options->rounding, "Rounding model: exact, llvmpipe, truncate, swrast, softpipe")
        ->capture_default_str();
    command->add_option("--format", options->format, "Framebuffer format of every chain (integer formats)")
        ->capture_default_str();
    // For tests: multiplies every bound, so that a value below 1 makes a violation to catch.
    command->add_option("--scale-bound", options->bound_scale)->group("");
    add_threads_option(command);
    command->add_flag("-q,--quiet", options->quiet, "No progress line");
    command->final_callback([options, command] { run(*options, *command); });
}

} // namespace passplan::cli
