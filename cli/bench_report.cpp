#include "cli/bench_report.hpp"

#include "cli/report.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace passplan::cli {

namespace {

std::string dither_name(bool dither) { return dither ? "on" : "off"; }

} // namespace

std::string key_text(const analysis::BenchKey& key) {
    return fmt::format("{} {} {} {} dither {}", key.entry, key.target, name_of(key.rounding), info(key.format).name,
                       dither_name(key.dither));
}

// The device's time and the emulator's against it, or why the device cannot run the plan.
std::string device_ms_text(const analysis::BenchPoint& point) {
    return point.device_median_ms ? fixed(*point.device_median_ms, 3) : "-";
}
std::string device_ratio_text(const analysis::BenchPoint& point) {
    if (!point.device_median_ms || *point.device_median_ms <= 0) return "-";
    return fixed(point.median_ms / *point.device_median_ms, 2);
}

bool timed_on_device(const std::vector<analysis::BenchPoint>& points) {
    return std::any_of(points.begin(), points.end(),
                       [](const auto& point) { return point.device_median_ms || !point.device_refusal.empty(); });
}

std::string device_summary(const std::vector<analysis::BenchPoint>& points) {
    std::vector<double> ratios;
    for (const auto& point : points)
        if (point.device_median_ms && *point.device_median_ms > 0) ratios.push_back(point.median_ms / *point.device_median_ms);
    std::string text;
    if (!ratios.empty())
        text += fmt::format("emulator/device time: median {:.2f} over {} points (below 1: the emulator is faster)\n",
                            analysis::median_of(ratios), ratios.size());
    for (const auto& point : points)
        if (!point.device_refusal.empty()) text += fmt::format("not on the device: {}: {}\n", key_text(point.key), point.device_refusal);
    return text;
}

Table point_table(const std::vector<analysis::BenchPoint>& points, const std::set<std::size_t>& front) {
    Table table;
    table.header = {"entry", "target", "rounding", "format", "dither", "passes", "ms", "Mpix/s", "Mpix/s min..max",
                    "max LSB", "rms LSB", "bound LSB", "front"};
    const bool device = timed_on_device(points);
    if (device) {
        table.header.push_back("device ms");
        table.header.push_back("emulator/device");
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& point = points[i];
        table.rows.push_back({point.key.entry, point.key.target, std::string(name_of(point.key.rounding)),
                              std::string(info(point.key.format).name), dither_name(point.key.dither),
                              std::to_string(point.passes), fixed(point.median_ms, 3), fixed(point.median_mpix_per_s, 1),
                              fixed(point.min_mpix_per_s, 1) + ".." + fixed(point.max_mpix_per_s, 1),
                              fixed(point.error.max_lsb), fixed(point.error.rms_lsb), fixed(point.bound_lsb),
                              front.contains(i) ? "*" : ""});
        if (device) {
            table.rows.back().push_back(device_ms_text(point));
            table.rows.back().push_back(device_ratio_text(point));
        }
    }
    return table;
}

namespace {

const std::vector<std::string> csv_header{
    "entry",         "expression",    "target",           "rounding",        "format",
    "dither",        "passes",        "copies",           "stages",          "median_ms",
    "min_ms",        "max_ms",        "median_mpix_per_s", "min_mpix_per_s", "max_mpix_per_s",
    "max_lsb",       "mean_lsb",      "rms_lsb",          "rounding_max_lsb", "saturation_max_lsb",
    "bound_lsb",     "within_bound",  "pareto",           "sync_points"};

} // namespace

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
                              point.within_bound ? "true" : "false", front.contains(i) ? "true" : "false",
                              std::to_string(plan::sync_points_of(point.copies))});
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
        entry["sync_points"] = plan::sync_points_of(point.copies);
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
        if (point.device_median_ms || !point.device_refusal.empty()) {
            entry["device_median_ms"] = point.device_median_ms ? nlohmann::ordered_json(*point.device_median_ms) : nullptr;
            entry["emulator_over_device"] = point.device_median_ms && *point.device_median_ms > 0
                                                ? nlohmann::ordered_json(point.median_ms / *point.device_median_ms)
                                                : nullptr;
            if (!point.device_refusal.empty()) entry["device_refusal"] = point.device_refusal;
        }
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

} // namespace passplan::cli
