#pragma once
// What `passplan bench` and `passplan stress` share: a table printed aligned or as CSV,
// the report's kind by its file name, where the plot goes, comma-separated flag lists, and
// the progress line on standard error.

#include <cstddef>
#include <string>
#include <vector>

namespace passplan::cli {

// Rows of cells under a header; every row has the header's number of cells.
struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
};

// Columns padded to their widest cell, two spaces apart; columns of numbers (cells that
// start with a digit, '-' or '.') right-aligned. Each line ends in a newline.
std::string render_aligned(const Table& table);
// RFC 4180: cells with a comma, quote or newline in double quotes, quotes doubled; CRLF is
// not used (lines end in '\n').
std::string render_csv(const Table& table);

enum class TableReportKind { Csv, Json, Text };
// .csv → Csv, .json → Json, anything else Text.
TableReportKind table_report_kind(const std::string& path);

// The plot's path: `plot` when given; else the report's path with its extension replaced by
// .svg; else `fallback` in the current directory.
std::string plot_path_for(const std::string& plot, const std::string& report, const std::string& fallback);

// "a,b,c" → {"a", "b", "c"}, spaces around items dropped; an empty item is an InputError
// naming `flag`.
std::vector<std::string> split_list(const std::string& text, const std::string& flag);

// A number for a table cell: fixed with `decimals` places.
std::string fixed(double value, int decimals = 3);

// One progress line on standard error: rewritten in place with a carriage return when
// standard error is a terminal; otherwise a plain line for the first and last item and
// whenever another 5 % of the items are done. Silent when `quiet`.
class ProgressLine {
public:
    explicit ProgressLine(bool quiet);
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    // Item `index` (from 0) of `count` starts: "[index+1/count] what".
    void update(std::size_t index, std::size_t count, const std::string& what);
    // Ends the line on a terminal (called by the destructor too).
    void finish();

private:
    bool quiet_;
    bool terminal_;
    bool open_ = false;
    std::size_t last_width_ = 0;
};

} // namespace passplan::cli
