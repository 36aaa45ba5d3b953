// Every input a fuzz target once failed on (tests/fuzz/regressions/<target>/*) goes through
// the same check as the fuzzer (tests/fuzz/fuzz_checks.hpp) and must pass it now.

#include "tests/fuzz/fuzz_checks.hpp"

#include "support/input_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace passplan::fuzz {

// Test names and messages show the check's name, not its bytes (found by argument lookup).
void PrintTo(const NamedCheck& check, std::ostream* out) { *out << check.name; }

namespace {

const std::filesystem::path regressions = std::filesystem::path(PASSPLAN_SOURCE_DIR) / "tests/fuzz/regressions";

std::vector<std::filesystem::path> files_in(const std::filesystem::path& directory) {
    std::vector<std::filesystem::path> files;
    if (!std::filesystem::is_directory(directory)) return files;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// A saved input in a folder no check reads would never be replayed.
TEST(FuzzRegressions, EveryFolderNamesAFuzzTarget) {
    if (!std::filesystem::is_directory(regressions)) return;
    for (const auto& entry : std::filesystem::directory_iterator(regressions)) {
        if (!entry.is_directory()) continue;
        const std::string name = entry.path().filename().string();
        const auto& checks = all_checks();
        EXPECT_TRUE(std::any_of(checks.begin(), checks.end(), [&](const NamedCheck& check) { return check.name == name; }))
            << entry.path() << " names no fuzz target";
    }
}

class FuzzRegression : public testing::TestWithParam<NamedCheck> {};

TEST_P(FuzzRegression, SavedInputsPass) {
    const NamedCheck& check = GetParam();
    for (const auto& file : files_in(regressions / std::string(check.name))) {
        const std::string input = read_file(file.string());
        try {
            const Finding finding = check.check(input);
            EXPECT_FALSE(finding) << file << ": " << *finding;
        } catch (const std::exception& error) {
            ADD_FAILURE() << file << ": an exception escaped the check: " << error.what();
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression, testing::ValuesIn(all_checks()),
                         [](const testing::TestParamInfo<NamedCheck>& info) { return std::string(info.param.name); });

} // namespace
} // namespace passplan::fuzz
