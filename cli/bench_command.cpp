// passplan bench: run time against error over a suite of expressions × targets × rounding
// models × framebuffer formats × dithering. Prints a table, writes it as CSV, JSON or text
// with --report, and plots run time against error (SVG) with the Pareto front.

#include "analysis/builtin_suites.hpp"
#include "cli/bench_output.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "analysis/bench_suite.hpp"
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
    int repeat = 3;
    std::string targets = "gles11,gles11-ext";
    std::string roundings = "exact,llvmpipe,truncate,swrast";
    std::string formats = "rgba8888,rgb565";
    std::string dither = "off,on";
    bool quick = false;
    bool quiet = false;
};

// What --quick changes, unless the flag is given as well.
struct QuickDefaults {
    const char* size = "64x64";
    int repeat = 1;
    const char* targets = "gles11";
    const char* roundings = "exact,truncate";
    const char* formats = "rgba8888";
    const char* dither = "off";
    std::size_t entries = 3; // the first entries of the suite
};

bool is_file_name(const std::string& name) {
    return name.find('/') != std::string::npos ||
           (name.size() >= 5 && name.compare(name.size() - 5, 5, ".json") == 0);
}

analysis::BenchSuite load_suite(const std::string& name) {
    if (is_file_name(name)) return analysis::parse_bench_suite(read_file(name), name);
    std::string names;
    for (const auto& builtin : analysis::builtin_bench_suites()) {
        if (builtin.name == name) return analysis::parse_bench_suite(std::string(builtin.json), name + ".json (built in)");
        names += (names.empty() ? "" : ", ") + std::string(builtin.name);
    }
    throw InputError("unknown bench suite '" + name + "' (built-in suites: " + names + "; or give a FILE.json)");
}

analysis::BenchConfig parse_config(const BenchCommandOptions& options) {
    analysis::BenchConfig config;
    if (options.repeat < 1) throw InputError("--repeat must be at least 1");
    config.repeat = options.repeat;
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
    return config;
}

std::string dither_name(bool dither) { return dither ? "on" : "off"; }

std::string key_text(const analysis::BenchKey& key) {
    return fmt::format("{} {} {} {} dither {}", key.entry, key.target, name_of(key.rounding), info(key.format).name,
                       dither_name(key.dither));
}

// The Pareto front of run time (median) against measured max error, both to be small, of
// each entry and framebuffer format: the plans no other plan of the group beats on both.
// Different expressions compute different things, and errors of different formats are in
// different LSB, so neither is compared.
std::vector<std::vector<std::size_t>> fronts_of(const std::vector<analysis::BenchPoint>& points) {
    std::vector<std::vector<std::size_t>> fronts;
    std::vector<std::pair<std::string, PixelFormat>> groups;
    std::vector<std::vector<std::size_t>> members;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::pair<std::string, PixelFormat> group{points[i].key.entry, points[i].key.format};
        auto found = std::find(groups.begin(), groups.end(), group);
        if (found == groups.end()) {
            groups.push_back(group);
            members.emplace_back();
            found = groups.end() - 1;
        }
        members[std::size_t(found - groups.begin())].push_back(i);
    }
    for (const auto& group : members) {
        std::vector<std::pair<double, double>> coordinates;
        for (std::size_t index : group) coordinates.emplace_back(points[index].median_ms, points[index].error.max_lsb);
        std::vector<std::size_t> front;
        for (std::size_t k : pareto_front(coordinates)) front.push_back(group[k]);
        fronts.push_back(std::move(front));
    }
    return fronts;
}

Table point_table(const std::vector<analysis::BenchPoint>& points, const std::set<std::size_t>& front) {
    Table table;
    table.header = {"entry", "target", "rounding", "format", "dither", "passes", "ms", "Mpix/s", "Mpix/s min..max",
                    "max LSB", "rms LSB", "bound LSB", "front"};
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& point = points[i];
        table.rows.push_back({point.key.entry, point.key.target, std::string(name_of(point.key.rounding)),
                              std::string(info(point.key.format).name), dither_name(point.key.dither),
                              std::to_string(point.passes), fixed(point.median_ms, 3), fixed(point.median_mpix_per_s, 1),
                              fixed(point.min_mpix_per_s, 1) + ".." + fixed(point.max_mpix_per_s, 1),
                              fixed(point.error.max_lsb), fixed(point.error.rms_lsb), fixed(point.bound_lsb),
                              front.contains(i) ? "*" : ""});
    }
    return table;
}

const std::vector<std::string> csv_header{
    "entry",         "expression",    "target",           "rounding",        "format",
    "dither",        "passes",        "copies",           "stages",          "median_ms",
    "min_ms",        "max_ms",        "median_mpix_per_s", "min_mpix_per_s", "max_mpix_per_s",
    "max_lsb",       "mean_lsb",      "rms_lsb",          "rounding_max_lsb", "saturation_max_lsb",
    "bound_lsb",     "within_bound",  "pareto"};

Table csv_table(const std::vector<analysis::BenchPoint>& points, const std::set<std::size_t>& front) {
    Table table;
    table.header = csv_header;
    auto number = [](double value) { return fmt::format("{}", value); };
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& point = points[i];
        table.rows.push_back({point.key.entry, point.expression, point.key.target, std::string(name_of(point.key.rounding)),
                              std::string(info(point.key.format).name), dither_name(point.key.dither),
                              std::to_string(point.passes), std::to_string(point.copies), std::to_string(point.stages),
                              number(point.median_ms), number(point.min_ms), number(point.max_ms),
                              number(point.median_mpix_per_s), number(point.min_mpix_per_s),
                              number(point.max_mpix_per_s), number(point.error.max_lsb), number(point.error.mean_lsb),
                              number(point.error.rms_lsb), number(point.error.rounding_max_lsb),
                              number(point.error.saturation_max_lsb), number(point.bound_lsb),
                              point.within_bound ? "true" : "false", front.contains(i) ? "true" : "false"});
    }
    return table;
}

nlohmann::ordered_json json_report(const analysis::BenchSuite& suite, const analysis::BenchConfig& config,
                                   const analysis::BenchResult& result, const std::set<std::size_t>& front,
                                   const std::string& plot_path) {
    nlohmann::ordered_json report;
    report["command"] = "bench";
    report["suite"] = suite.where;
    report["width"] = config.size.width;
    report["height"] = config.size.height;
    report["repeat"] = config.repeat;
    report["targets"] = config.targets;
    nlohmann::ordered_json roundings = nlohmann::ordered_json::array(), formats = nlohmann::ordered_json::array(),
                           dithers = nlohmann::ordered_json::array();
    for (RoundingModel model : config.roundings) roundings.push_back(std::string(name_of(model)));
    for (PixelFormat format : config.formats) formats.push_back(std::string(info(format).name));
    for (bool dither : config.dither) dithers.push_back(dither_name(dither));
    report["roundings"] = roundings;
    report["formats"] = formats;
    report["dither"] = dithers;
    report["wall_ms"] = result.wall_ms;
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < result.points.size(); ++i) {
        const auto& point = result.points[i];
        nlohmann::ordered_json entry;
        entry["entry"] = point.key.entry;
        entry["expression"] = point.expression;
        entry["target"] = point.key.target;
        entry["rounding"] = std::string(name_of(point.key.rounding));
        entry["format"] = std::string(info(point.key.format).name);
        entry["dither"] = dither_name(point.key.dither);
        entry["passes"] = point.passes;
        entry["copies"] = point.copies;
        entry["stages"] = point.stages;
        entry["median_ms"] = point.median_ms;
        entry["min_ms"] = point.min_ms;
        entry["max_ms"] = point.max_ms;
        entry["run_ms"] = point.run_ms;
        entry["median_mpix_per_s"] = point.median_mpix_per_s;
        entry["min_mpix_per_s"] = point.min_mpix_per_s;
        entry["max_mpix_per_s"] = point.max_mpix_per_s;
        entry["max_lsb"] = point.error.max_lsb;
        entry["mean_lsb"] = point.error.mean_lsb;
        entry["rms_lsb"] = point.error.rms_lsb;
        entry["psnr_db"] = point.error.psnr_db ? report_number(*point.error.psnr_db) : nullptr;
        entry["rounding_max_lsb"] = point.error.rounding_max_lsb;
        entry["saturation_max_lsb"] = point.error.saturation_max_lsb;
        entry["saturated_pixels"] = point.error.saturated_pixels;
        entry["bound_lsb"] = point.bound_lsb;
        entry["within_bound"] = point.within_bound;
        entry["pareto"] = front.contains(i);
        points.push_back(entry);
    }
    report["points"] = points;
    nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
    for (const auto& skip : result.skipped)
        skipped.push_back({{"entry", skip.entry}, {"target", skip.target}, {"format", std::string(info(skip.format).name)},
                           {"reason", skip.reason}});
    report["skipped"] = skipped;
    report["plot"] = plot_path;
    return report;
}

Plot time_against_error(const analysis::BenchResult& result, const std::vector<std::vector<std::size_t>>& fronts,
                        const analysis::BenchConfig& config) {
    Plot plot;
    plot.title = fmt::format("passplan bench: run time against error ({}x{}, median of {})", config.size.width,
                             config.size.height, config.repeat);
    plot.x = {"median run time (ms)", true};
    plot.y = {"max error against the exact value (LSB)", true};
    // One colour per rounding model, in the order they were asked for; grey (style 7) is the fronts'.
    constexpr std::size_t front_style = 7;
    auto style_of = [&](RoundingModel model) {
        const auto index =
            std::size_t(std::find(config.roundings.begin(), config.roundings.end(), model) - config.roundings.begin());
        return index < front_style ? index : index + 1;
    };
    for (const auto& front : fronts) {
        PlotLine line;
        line.style = front_style;
        const analysis::BenchKey& key = result.points[front.front()].key;
        line.tooltip = "Pareto front of " + key.entry + " into " + std::string(info(key.format).name) +
                       ": no other such plan is both faster and more exact";
        for (std::size_t index : front) line.points.emplace_back(result.points[index].median_ms, result.points[index].error.max_lsb);
        plot.lines.push_back(std::move(line));
    }
    for (const auto& point : result.points) {
        plot.points.push_back({point.median_ms, point.error.max_lsb,
                               fmt::format("{}: {:.3f} ms ({:.1f} Mpix/s), max {:.3f} LSB, rms {:.3f} LSB, bound {:.3f} "
                                           "LSB, {} passes",
                                           key_text(point.key), point.median_ms, point.median_mpix_per_s,
                                           point.error.max_lsb, point.error.rms_lsb, point.bound_lsb, point.passes),
                               style_of(point.key.rounding)});
    }
    for (RoundingModel model : config.roundings) plot.legend.push_back({std::string(name_of(model)), style_of(model), false, false});
    plot.legend.push_back({"Pareto front (entry, format)", front_style, true, false});
    return plot;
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
    analysis::BenchSuite suite = load_suite(options.suite);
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
    const std::vector<std::vector<std::size_t>> fronts = fronts_of(result.points);
    std::set<std::size_t> on_front;
    for (const auto& front : fronts) on_front.insert(front.begin(), front.end());

    const Table table = point_table(result.points, on_front);
    std::string text = fmt::format("passplan bench: {} ({} entries), {}x{}, median of {} runs\n", suite.where,
                                   suite.entries.size(), config.size.width, config.size.height, config.repeat);
    text += render_aligned(table);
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
    command->add_flag("-q,--quiet", options->quiet, "No progress line");
    command->final_callback([options, command] { run(*options, *command); });
}

} // namespace passplan::cli
