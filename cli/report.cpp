#include "cli/report.hpp"

#include "support/markup.hpp"

#include <cmath>
#include <sstream>

namespace passplan::cli {

ReportFormat report_format_for(const std::string& path) {
    auto ends_with = [&](const char* suffix) {
        std::string s = suffix;
        return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
    };
    if (ends_with(".json")) return ReportFormat::Json;
    if (ends_with(".html") || ends_with(".htm")) return ReportFormat::Html;
    return ReportFormat::Text;
}

nlohmann::ordered_json report_number(double value) {
    if (!std::isfinite(value)) return nullptr;
    return value;
}

namespace {

std::string scalar_text(const nlohmann::ordered_json& value) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_null()) return "-";
    return value.dump();
}

bool is_flat_array(const nlohmann::ordered_json& value) {
    if (!value.is_array()) return false;
    for (const auto& item : value)
        if (item.is_structured()) return false;
    return true;
}

void text_lines(const nlohmann::ordered_json& value, const std::string& prefix, std::ostringstream& out) {
    if (value.is_object()) {
        for (const auto& [key, item] : value.items()) text_lines(item, prefix.empty() ? key : prefix + "." + key, out);
    } else if (value.is_array() && !is_flat_array(value)) {
        for (std::size_t i = 0; i < value.size(); ++i) text_lines(value[i], prefix + "[" + std::to_string(i) + "]", out);
    } else if (value.is_array()) {
        std::string joined;
        for (const auto& item : value) joined += (joined.empty() ? "" : ", ") + scalar_text(item);
        out << prefix << ": [" << joined << "]\n";
    } else {
        out << prefix << ": " << scalar_text(value) << "\n";
    }
}

void html_value(const nlohmann::ordered_json& value, std::ostringstream& out) {
    if (value.is_object()) {
        out << "<table>";
        for (const auto& [key, item] : value.items()) {
            out << "<tr><th>" << escape_markup(key) << "</th><td>";
            html_value(item, out);
            out << "</td></tr>";
        }
        out << "</table>";
    } else if (value.is_array() && !value.empty() && value[0].is_object()) {
        // An array of records is a table with one row per record.
        out << "<table class=\"rows\"><tr>";
        for (const auto& [key, item] : value[0].items()) {
            (void)item;
            out << "<th>" << escape_markup(key) << "</th>";
        }
        out << "</tr>";
        for (const auto& record : value) {
            out << "<tr>";
            for (const auto& [key, item] : value[0].items()) {
                (void)item;
                out << "<td>";
                if (record.contains(key)) html_value(record[key], out);
                out << "</td>";
            }
            out << "</tr>";
        }
        out << "</table>";
    } else if (value.is_array()) {
        std::string joined;
        for (const auto& item : value) joined += (joined.empty() ? "" : ", ") + scalar_text(item);
        out << escape_markup(joined);
    } else {
        out << escape_markup(scalar_text(value));
    }
}

} // namespace

std::string render_report(const nlohmann::ordered_json& report, ReportFormat format, const std::string& title) {
    if (format == ReportFormat::Json) return report.dump(2) + "\n";
    std::ostringstream out;
    if (format == ReportFormat::Text) {
        out << title << "\n";
        text_lines(report, "", out);
        return out.str();
    }
    out << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << escape_markup(title) << "</title>\n"
        << "<style>body{font:14px/1.4 system-ui,sans-serif;margin:2em;color:#222}"
           "table{border-collapse:collapse;margin:2px 0}th,td{border:1px solid #ccc;padding:2px 6px;"
           "text-align:left;vertical-align:top}th{background:#f4f4f4;font-weight:600}"
           "img{image-rendering:pixelated;border:1px solid #ccc}</style></head><body>\n"
        << "<h1>" << escape_markup(title) << "</h1>\n";
    html_value(report, out);
    out << "\n</body></html>\n";
    return out.str();
}

} // namespace passplan::cli
