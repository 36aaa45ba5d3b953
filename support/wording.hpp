#pragma once
// The wording of diagnostics about names: lists of what is accepted, and the closest name
// to a misspelt one.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace passplan {

// "a, b or c".
std::string or_list(const std::vector<std::string>& names);

// Levenshtein distance (insertions, deletions, substitutions), for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);

} // namespace passplan
