// The README's table of targets is what the command above it prints: each cell is the passes
// (and copies) and the static bound of one entry of the built-in `targets` suite on one
// built-in target, read from the command's CSV report.
#include "support/input_file.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace passplan::cli {
namespace {

using passplan::testing::run_passplan;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

const std::string readme = std::string(PASSPLAN_SOURCE_DIR) + "/README.md";
const std::string begin_marker = "<!-- the table of targets: `passplan bench --suite targets`, above -->\n";
const std::string end_marker = "<!-- end of the table of targets -->\n";
const char* const targets[] = {"gl11", "gl13", "gl14", "gles11", "gles11-ext", "mesa-gles11", "m3g"};

// The cells of one CSV line (the report quotes cells with commas).
std::vector<std::string> csv_cells(const std::string& line) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (c == '"') {
            if (quoted && i + 1 < line.size() && line[i + 1] == '"') cells.back() += line[++i];
            else quoted = !quoted;
        } else if (c == ',' && !quoted) {
            cells.emplace_back();
        } else {
            cells.back() += c;
        }
    }
    return cells;
}

// The markdown table the README must hold, from the bench report.
std::string table_from(const std::string& csv) {
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    const std::vector<std::string> header = csv_cells(line);
    auto column = [&](const std::string& name) {
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == name) return i;
        ADD_FAILURE() << "no column " << name;
        return std::size_t(0);
    };
    const std::size_t entry = column("entry"), target = column("target"), passes = column("passes"),
                      copies = column("copies"), bound = column("bound_lsb");
    std::vector<std::string> entries;
    std::map<std::pair<std::string, std::string>, std::string> cells;
    while (std::getline(lines, line)) {
        const std::vector<std::string> cell = csv_cells(line);
        if (entries.empty() || entries.back() != cell[entry]) entries.push_back(cell[entry]);
        char text[64];
        std::snprintf(text, sizeof text, "%.3f", std::stod(cell[bound]));
        const std::string copy_text = cell[copies] == "0" ? "" : " + " + cell[copies] + (cell[copies] == "1" ? " copy" : " copies");
        cells[{cell[entry], cell[target]}] = cell[passes] + copy_text + " · " + text;
    }
    std::string table = "| expression |";
    for (const char* name : targets) table += std::string(" `") + name + "` |";
    table += "\n| --- |";
    for (std::size_t i = 0; i < std::size(targets); ++i) table += " --- |";
    table += "\n";
    for (const auto& name : entries) {
        table += "| `" + name + "` |";
        for (const char* target_name : targets) {
            auto found = cells.find({name, target_name});
            table += " " + (found == cells.end() ? std::string("—") : found->second) + " |";
        }
        table += "\n";
    }
    return table;
}

TEST(Readme, TheTableOfTargetsIsWhatItsCommandReports) {
    const std::string folder = scratch_directory("readme-table");
    const auto result = run_passplan(
        "bench --suite targets --targets gl11,gl13,gl14,gles11,gles11-ext,mesa-gles11,m3g --rounding exact "
        "--formats rgba8888 --dither off --repeat 1 -q --report " + shell_quote(folder + "/targets.csv") +
        " --plot " + shell_quote(folder + "/targets.svg"));
    ASSERT_EQ(result.exit_status, 0) << result.err;
    const std::string expected = table_from(read_file(folder + "/targets.csv"));
    const std::string text = read_file(readme);
    const std::size_t begin = text.find(begin_marker), end = text.find(end_marker);
    ASSERT_NE(begin, std::string::npos) << "README.md has no table of targets";
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(text.substr(begin + begin_marker.size(), end - begin - begin_marker.size()), expected)
        << "the README's table should be:\n" << expected;
}

} // namespace
} // namespace passplan::cli
