#pragma once
// The forms of a `passplan stress` result: the text tables, the CSV table, the JSON report
// (fields in docs/cli.md) and the plot of error growth against the number of passes.

#include "analysis/stress_chains.hpp"
#include "cli/bench_output.hpp"
#include "support/svg_plot.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace passplan::cli {

std::string text_tables(const analysis::StressResult& result, const analysis::StressOptions& options, double wall_ms);
Table csv_table(const analysis::StressResult& result);
nlohmann::ordered_json stress_report_json(const analysis::StressResult& result, const analysis::StressOptions& options,
                                          std::uint64_t seed, double wall_ms, const std::string& plot_path);
Plot growth_plot(const analysis::StressResult& result, const analysis::StressOptions& options);

} // namespace passplan::cli
