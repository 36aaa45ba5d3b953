#pragma once
// The Pareto fronts of a bench run: run time (median) against measured max error, both to be
// small, of each entry and framebuffer format. Different expressions compute different
// things, and errors of different formats are in different LSB, so neither is compared.

#include "analysis/bench_suite.hpp"

#include <cstddef>
#include <vector>

namespace passplan::analysis {

// One front per (entry, format) group, in the order the groups first appear; each lists
// the indices into `points` of the plans no other plan of the group beats on both.
std::vector<std::vector<std::size_t>> bench_fronts(const std::vector<BenchPoint>& points);

} // namespace passplan::analysis
