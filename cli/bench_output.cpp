#include "cli/bench_output.hpp"

#include "support/diagnostic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

namespace passplan::cli {

namespace {

bool looks_numeric(const std::string& cell) {
    return !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-' || cell[0] == '.');
}

bool ends_with(const std::string& text, const std::string& suffix) {
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string csv_cell(const std::string& cell) {
    if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
    std::string quoted = "\"";
    for (char c : cell) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    return quoted + "\"";
}

// Display width: UTF-8 continuation bytes take no column.
std::size_t display_width(const std::string& text) {
    return std::size_t(std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

} // namespace

std::string render_aligned(const Table& table) {
    std::vector<std::size_t> widths(table.header.size(), 0);
    for (std::size_t c = 0; c < table.header.size(); ++c) widths[c] = display_width(table.header[c]);
    for (const auto& row : table.rows)
        for (std::size_t c = 0; c < row.size() && c < widths.size(); ++c) widths[c] = std::max(widths[c], display_width(row[c]));
    // A column of numbers is right-aligned; one name that starts with a digit ("2AB") among
    // names does not make its column numeric.
    std::vector<bool> numeric(table.header.size(), true);
    for (const auto& row : table.rows)
        for (std::size_t c = 0; c < row.size() && c < numeric.size(); ++c)
            if (!row[c].empty() && !looks_numeric(row[c])) numeric[c] = false;
    auto line = [&](const std::vector<std::string>& cells, bool header) {
        std::string out;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            const std::string padding(widths[c] - display_width(cells[c]), ' ');
            const bool right = !header && c < numeric.size() && numeric[c] && looks_numeric(cells[c]);
            std::string cell = right ? padding + cells[c] : cells[c] + (c + 1 < cells.size() ? padding : "");
            out += (c ? "  " : "") + cell;
        }
        return out + "\n";
    };
    std::string out = line(table.header, true);
    for (const auto& row : table.rows) out += line(row, false);
    return out;
}

std::string render_csv(const Table& table) {
    auto line = [](const std::vector<std::string>& cells) {
        std::string out;
        for (std::size_t c = 0; c < cells.size(); ++c) out += (c ? "," : "") + csv_cell(cells[c]);
        return out + "\n";
    };
    std::string out = line(table.header);
    for (const auto& row : table.rows) out += line(row);
    return out;
}

TableReportKind table_report_kind(const std::string& path) {
    if (ends_with(path, ".csv")) return TableReportKind::Csv;
    if (ends_with(path, ".json")) return TableReportKind::Json;
    return TableReportKind::Text;
}

std::string plot_path_for(const std::string& plot, const std::string& report, const std::string& fallback) {
    if (!plot.empty()) return plot;
    if (!report.empty()) return std::filesystem::path(report).replace_extension(".svg").string();
    return fallback;
}

std::vector<std::string> split_list(const std::string& text, const std::string& flag) {
    std::vector<std::string> items;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text.find(',', start);
        std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const auto first = item.find_first_not_of(' ');
        const auto last = item.find_last_not_of(' ');
        item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
        if (item.empty()) throw InputError(flag + " has an empty item in '" + text + "'");
        items.push_back(item);
        if (comma == std::string::npos) return items;
        start = comma + 1;
    }
}

std::string fixed(double value, int decimals) { return fmt::format("{:.{}f}", value, decimals); }

ProgressLine::ProgressLine(bool quiet) : quiet_(quiet), terminal_(isatty(fileno(stderr)) != 0) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(std::size_t index, std::size_t count, const std::string& what) {
    if (quiet_ || count == 0) return;
    const std::string text = fmt::format("[{}/{}] {}", index + 1, count, what);
    if (terminal_) {
        const std::size_t width = display_width(text);
        std::cerr << '\r' << text << std::string(last_width_ > width ? last_width_ - width : 0, ' ') << std::flush;
        last_width_ = width;
        open_ = true;
        return;
    }
    // Not a terminal (a log, a pipe): no carriage returns, about twenty lines at most.
    const bool step = index == 0 || index + 1 == count || (index * 20) / count != ((index + 1) * 20) / count;
    if (step) std::cerr << text << '\n' << std::flush;
}

void ProgressLine::finish() {
    if (open_) std::cerr << '\n' << std::flush;
    open_ = false;
}

} // namespace passplan::cli
