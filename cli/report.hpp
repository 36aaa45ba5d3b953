#pragma once
// Reports: one JSON document per command, written as JSON (FILE.json), a self-contained
// HTML page (FILE.html) or aligned text (anything else). Field names are the contract other
// tools read (docs/cli.md); the text and HTML forms show the same fields.

#include <nlohmann/json.hpp>

#include <string>

namespace passplan::cli {

enum class ReportFormat { Json, Html, Text };

// By the file name's extension.
ReportFormat report_format_for(const std::string& path);

// `title` heads the text and HTML forms.
std::string render_report(const nlohmann::ordered_json& report, ReportFormat format, const std::string& title);

// A double for a report: finite values as they are, others (infinite PSNR) as null.
nlohmann::ordered_json report_number(double value);

} // namespace passplan::cli
