#pragma once
// The texts of the built-in bench suites (bench/suite/*.json), compiled into the executable
// by a file CMake generates at configure time, so `passplan bench` needs no data files.

#include <span>
#include <string_view>

namespace passplan::analysis {

struct BuiltinSuiteText {
    std::string_view name; // the file name without ".json": "default"
    std::string_view json; // the file's contents
};

// Sorted by name.
std::span<const BuiltinSuiteText> builtin_bench_suites();

} // namespace passplan::analysis
