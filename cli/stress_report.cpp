#include "cli/stress_report.hpp"

#include <fmt/format.h>

namespace passplan::cli {

namespace {

const std::vector<std::string> csv_header{"case",          "passes",           "max_lsb",
                                          "mean_lsb",      "bound_lsb",        "stuck_pixels",
                                          "drift_lsb",     "dithered_mean_lsb", "dithered_max_lsb",
                                          "dithered_bound_lsb", "dithered_stuck_pixels", "dithered_drift_lsb",
                                          "within_bound"};

std::string number(double value) { return fmt::format("{}", value); }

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

} // namespace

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

nlohmann::ordered_json stress_report_json(const analysis::StressResult& result, const analysis::StressOptions& options,
                                          std::uint64_t seed, double wall_ms, const std::string& plot_path) {
    nlohmann::ordered_json report;
    report["command"] = "stress";
    report["rounding"] = std::string(name_of(options.rounding));
    report["format"] = std::string(info(options.format).name);
    report["max_passes"] = options.max_passes;
    report["seed"] = seed;
    report["stuck_window"] = options.stuck_window;
    report["pass_counts"] = analysis::stress_pass_counts(options.max_passes);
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
    return report;
}

} // namespace passplan::cli
