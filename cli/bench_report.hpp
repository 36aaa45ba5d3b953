#pragma once
// The forms of a `passplan bench` result: the aligned table, the CSV table, the JSON report
// (fields in docs/cli.md) and the plot of run time against error with the Pareto fronts.

#include "analysis/bench_suite.hpp"
#include "cli/bench_output.hpp"
#include "support/svg_plot.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace passplan::cli {

// "AB gles11 exact rgba8888 dither off": a point's key, for the progress line and tooltips.
std::string key_text(const analysis::BenchKey& key);

// `front`: the indices of the points on a Pareto front.
// With --backend gl: the median ratio of emulator to device time, and the points the device
// could not run.
std::string device_summary(const std::vector<analysis::BenchPoint>& points);

Table point_table(const std::vector<analysis::BenchPoint>& points, const std::set<std::size_t>& front);
Table csv_table(const std::vector<analysis::BenchPoint>& points, const std::set<std::size_t>& front);
nlohmann::ordered_json json_report(const analysis::BenchSuite& suite, const analysis::BenchConfig& config,
                                   const analysis::BenchResult& result, const std::set<std::size_t>& front,
                                   const std::string& plot_path);
Plot time_against_error(const analysis::BenchResult& result, const std::vector<std::vector<std::size_t>>& fronts,
                        const analysis::BenchConfig& config);

} // namespace passplan::cli
