#pragma once
// The wording of diagnostics and summaries: lists of what is accepted, the closest name to a
// misspelt one, counts with their noun.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace passplan {

// "a, b or c".
std::string or_list(const std::vector<std::string>& names);

// "1 pass", "2 passes".
std::string counted(int count, std::string_view singular, std::string_view plural);

// Levenshtein distance (insertions, deletions, substitutions), for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);

} // namespace passplan
