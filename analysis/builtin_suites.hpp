#pragma once
// The texts of the built-in bench suites (bench/suite/*.json), compiled into the executable
// by a file CMake generates at configure time, so `passplan bench` needs no data files.

#include "analysis/bench_suite.hpp"

#include <span>
#include <string>
#include <string_view>

namespace passplan::analysis {

struct BuiltinSuiteText {
    std::string_view name; // the file name without ".json": "default"
    std::string_view json; // the file's contents
};

// Sorted by name.
std::span<const BuiltinSuiteText> builtin_bench_suites();

// A built-in suite by name ("default"), or a suite FILE.json (a name with a slash or ending
// in .json). An unknown name is an InputError listing the built-in suites.
BenchSuite load_bench_suite(const std::string& name);

} // namespace passplan::analysis
