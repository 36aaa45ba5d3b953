// passplan stress: numerical stability of long pass chains. Every chain of the suite is
// measured after N = 1, 2, 5, …, max passes against its own real arithmetic and the static
// bound; the table shows the error's growth, stuck pixels, drift and what dithering does.
// Exit status 1 (after the report and the plot are written) when a bound is violated.

#include "cli/bench_output.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "analysis/stress_chains.hpp"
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
    int max_passes = 1000;
    std::string report;
    std::string plot;
    bool quick = false;
    std::uint64_t seed = 1;
    std::string rounding = "exact";
    std::string format = "rgba8888";
    double bound_scale = 1.0; // hidden: tests inject a violation with a bound too small
    bool quiet = false;
};

constexpr int quick_max_passes = 100;

const std::vector<std::string> csv_header{"case",          "passes",           "max_lsb",
                                          "mean_lsb",      "bound_lsb",        "stuck_pixels",
                                          "drift_lsb",     "dithered_mean_lsb", "dithered_max_lsb",
                                          "dithered_bound_lsb", "dithered_stuck_pixels", "dithered_drift_lsb",
                                          "within_bound"};

std::string number(double value) { return fmt::format("{}", value); }

Table csv_table(const analysis::StressResult& result) {
    Table table;
    table.header = csv_header;
    for (const auto& stress_case : result.cases)
        for (const auto& row : stress_case.rows)
            table.rows.push_back({stress_case.name, std::to_string(row.passes), number(row.max_lsb), number(row.mean_lsb),
                                  number(row.bound_lsb), std::to_string(row.stuck_pixels), number(row.drift_lsb),
                                  number(row.dithered_mean_lsb), number(row.dithered_max_lsb),
                                  number(row.dithered_bound_lsb), std::to_string(row.dithered_stuck_pixels),
                                  number(row.dithered_drift_lsb), row.within_bound ? "true" : "false"});
    return table;
}

nlohmann::ordered_json row_json(const analysis::StressRow& row) {
    nlohmann::ordered_json json;
    json["passes"] = row.passes;
    json["max_lsb"] = row.max_lsb;
    json["mean_lsb"] = row.mean_lsb;
    json["bound_lsb"] = row.bound_lsb;
    json["stuck_pixels"] = row.stuck_pixels;
    json["drift_lsb"] = row.drift_lsb;
    json["dithered_mean_lsb"] = row.dithered_mean_lsb;
    json["dithered_max_lsb"] = row.dithered_max_lsb;
    json["dithered_bound_lsb"] = row.dithered_bound_lsb;
    json["dithered_stuck_pixels"] = row.dithered_stuck_pixels;
    json["dithered_drift_lsb"] = row.dithered_drift_lsb;
    json["within_bound"] = row.within_bound;
    return json;
}

// Where dithering trades a smaller mean for a larger maximum, at the longest chain.
std::string dither_note(const analysis::StressCaseResult& stress_case) {
    const analysis::StressRow& last = stress_case.rows.back();
    std::string verdict;
    if (last.dithered_mean_lsb < last.mean_lsb && last.dithered_max_lsb > last.max_lsb)
        verdict = "smaller mean, larger max";
    else if (last.dithered_mean_lsb < last.mean_lsb) verdict = "smaller mean";
    else if (last.dithered_max_lsb > last.max_lsb) verdict = "larger max";
    else if (last.dithered_mean_lsb == last.mean_lsb && last.dithered_max_lsb == last.max_lsb) verdict = "no change";
    else verdict = "no gain";
    return fmt::format("dithering at N={}: mean {:.3f} -> {:.3f} LSB, max {:.3f} -> {:.3f} LSB, drift {:.3f} -> {:.3f} "
                       "LSB ({})",
                       last.passes, last.mean_lsb, last.dithered_mean_lsb, last.max_lsb, last.dithered_max_lsb,
                       last.drift_lsb, last.dithered_drift_lsb, verdict);
}

std::string text_tables(const analysis::StressResult& result, const analysis::StressOptions& options, double wall_ms) {
    std::string text =
        fmt::format("passplan stress: {} chains, N up to {}, rounding {}, framebuffer {}, stuck window {} passes\n",
                    result.cases.size(), options.max_passes, name_of(options.rounding), info(options.format).name,
                    options.stuck_window);
    for (const auto& stress_case : result.cases) {
        text += fmt::format("\n{} ({}x{}): {}\n", stress_case.name, stress_case.width, stress_case.height,
                            stress_case.description);
        Table table;
        table.header = {"N", "max LSB", "mean LSB", "bound LSB", "stuck px", "drift LSB", "dith mean", "dith max",
                        "ok"};
        for (const auto& row : stress_case.rows)
            table.rows.push_back({std::to_string(row.passes), fixed(row.max_lsb), fixed(row.mean_lsb),
                                  fixed(row.bound_lsb), std::to_string(row.stuck_pixels), fixed(row.drift_lsb),
                                  fixed(row.dithered_mean_lsb), fixed(row.dithered_max_lsb),
                                  row.within_bound ? "yes" : "NO"});
        text += render_aligned(table);
        text += dither_note(stress_case) + "\n";
    }
    text += fmt::format("\n{} bound violations; {:.2f} s\n", result.violations.size(), wall_ms / 1000);
    return text;
}

Plot growth_plot(const analysis::StressResult& result, const analysis::StressOptions& options) {
    Plot plot;
    plot.title = fmt::format("passplan stress: error against passes ({}, {})", name_of(options.rounding),
                             info(options.format).name);
    plot.x = {"passes N", true};
    plot.y = {"max error (LSB); dashed: the bound", true};
    for (std::size_t i = 0; i < result.cases.size(); ++i) {
        const auto& stress_case = result.cases[i];
        PlotLine measured, bound;
        measured.style = bound.style = i;
        bound.dashed = true;
        measured.tooltip = stress_case.name + ": measured max error";
        bound.tooltip = stress_case.name + ": static bound";
        for (const auto& row : stress_case.rows) {
            measured.points.emplace_back(row.passes, row.max_lsb);
            bound.points.emplace_back(row.passes, row.bound_lsb);
            plot.points.push_back({double(row.passes), row.max_lsb,
                                   fmt::format("{} N={}: max {:.3f} LSB (bound {:.3f}), mean {:.3f}, drift {:.3f}, "
                                               "{} stuck pixels; dithered mean {:.3f}, max {:.3f}",
                                               stress_case.name, row.passes, row.max_lsb, row.bound_lsb, row.mean_lsb,
                                               row.drift_lsb, row.stuck_pixels, row.dithered_mean_lsb,
                                               row.dithered_max_lsb),
                                   i});
        }
        plot.lines.push_back(std::move(bound));
        plot.lines.push_back(std::move(measured));
        plot.legend.push_back({stress_case.name, i, true, false});
    }
    plot.legend.push_back({"bound (dashed)", 7, true, true});
    return plot;
}

void run(const StressCommandOptions& given, const CLI::App& command) {
    StressCommandOptions options = given;
    if (options.quick && !command.count("--max-passes")) options.max_passes = quick_max_passes;
    if (options.max_passes < 1) throw InputError("--max-passes must be at least 1");
    if (!(options.bound_scale > 0)) throw InputError("--scale-bound must be positive");
    const RoundingModel model = rounding_option(options.rounding);

    const PixelFormat format = framebuffer_format_option(options.format);
    if (info(format).is_float || info(format).bits[0] == 0)
        throw InputError("passplan stress measures colour codes: framebuffer format '" + options.format +
                         "' has none (use rgba8888, rgb888, rgb565, rgba4444, rgba5551, l8 or rgba16)");

    analysis::StressOptions stress_options;
    stress_options.max_passes = options.max_passes;
    stress_options.rounding = model;
    stress_options.format = format;
    stress_options.bound_scale = options.bound_scale;
    const std::vector<analysis::StressCase> cases =
        options.quick ? analysis::quick_stress_cases() : analysis::default_stress_cases(options.seed);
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
        case TableReportKind::Json: {
            nlohmann::ordered_json report;
            report["command"] = "stress";
            report["rounding"] = std::string(name_of(stress_options.rounding));
            report["format"] = std::string(info(stress_options.format).name);
            report["max_passes"] = stress_options.max_passes;
            report["seed"] = options.seed;
            report["stuck_window"] = stress_options.stuck_window;
            report["pass_counts"] = analysis::stress_pass_counts(stress_options.max_passes);
            report["wall_ms"] = wall_ms;
            nlohmann::ordered_json cases_json = nlohmann::ordered_json::array();
            for (const auto& stress_case : result.cases) {
                nlohmann::ordered_json entry;
                entry["name"] = stress_case.name;
                entry["description"] = stress_case.description;
                entry["width"] = stress_case.width;
                entry["height"] = stress_case.height;
                nlohmann::ordered_json rows = nlohmann::ordered_json::array();
                for (const auto& row : stress_case.rows) rows.push_back(row_json(row));
                entry["rows"] = rows;
                cases_json.push_back(entry);
            }
            report["cases"] = cases_json;
            nlohmann::ordered_json violations = nlohmann::ordered_json::array();
            for (const auto& violation : result.violations)
                violations.push_back({{"case", violation.case_name},
                                      {"passes", violation.passes},
                                      {"dithered", violation.dithered},
                                      {"measured_lsb", violation.measured_lsb},
                                      {"bound_lsb", violation.bound_lsb}});
            report["violations"] = violations;
            report["plot"] = plot_path;
            outputs.add(options.report, report.dump(2) + "\n");
            break;
        }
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
    command->add_option("--rounding", options->rounding, "Rounding model: exact, llvmpipe, truncate, swrast")
        ->capture_default_str();
    command->add_option("--format", options->format, "Framebuffer format of every chain (integer formats)")
        ->capture_default_str();
    // For tests: multiplies every bound, so that a value below 1 makes a violation to catch.
    command->add_option("--scale-bound", options->bound_scale)->group("");
    command->add_flag("-q,--quiet", options->quiet, "No progress line");
    command->final_callback([options, command] { run(*options, *command); });
}

} // namespace passplan::cli
