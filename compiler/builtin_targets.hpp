#pragma once
// The texts of the built-in targets (compiler/targets/*.json), compiled into the library by
// a file CMake generates at configure time, so the binary needs no data files at run time.
// target.cpp parses them; nothing else should need this header.

#include <span>
#include <string_view>

namespace passplan::compiler {

struct BuiltinTargetText {
    std::string_view name; // the file name without ".json"
    std::string_view json; // the file's contents
};

// In no particular order; builtin_target_names() sorts.
std::span<const BuiltinTargetText> builtin_target_texts();

} // namespace passplan::compiler
