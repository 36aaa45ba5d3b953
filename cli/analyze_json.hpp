#pragma once
// The `passplan analyze` report as one JSON document (its fields are listed in docs/cli.md),
// built from an analysis::AnalysisResult; the text and HTML forms are rendered from it
// (cli/analyze_report.hpp).

#include "analysis/analyze.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace passplan::cli {

// `report_path`: where the report goes (its heat map goes beside it), empty for none;
// `pareto`: list the non-dominated candidates.
nlohmann::ordered_json analyze_report_json(const analysis::AnalyzeRequest& request, const analysis::AnalysisResult& result,
                                           const std::string& report_path, bool pareto);

// "a.html" → "a.heat.png", "out/r" → "out/r.heat.png".
std::string heat_map_path(const std::string& report);

} // namespace passplan::cli
