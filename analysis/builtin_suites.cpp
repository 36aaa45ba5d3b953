#include "analysis/builtin_suites.hpp"

#include "support/diagnostic.hpp"
#include "support/input_file.hpp"

namespace passplan::analysis {

namespace {

// A name with a slash or ending in .json is a file; anything else names a built-in suite.
bool is_file_name(const std::string& name) {
    return name.find('/') != std::string::npos ||
           (name.size() >= 5 && name.compare(name.size() - 5, 5, ".json") == 0);
}

} // namespace

BenchSuite load_bench_suite(const std::string& name) {
    if (is_file_name(name)) return parse_bench_suite(read_file(name), name);
    std::string names;
    for (const auto& builtin : builtin_bench_suites()) {
        if (builtin.name == name) return parse_bench_suite(std::string(builtin.json), name + ".json (built in)");
        names += (names.empty() ? "" : ", ") + std::string(builtin.name);
    }
    throw InputError("unknown bench suite '" + name + "' (built-in suites: " + names + "; or give a FILE.json)");
}

} // namespace passplan::analysis
