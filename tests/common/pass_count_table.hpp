#pragma once
// The pass-count table: expressions on the built-in targets with the fewest passes and copies
// each allows, solved by hand. The planner must find these counts (tests/compiler), and the
// GL device must compute every plan as the emulator's model of it does (tests/gl).

#include <vector>

namespace passplan::test_support {

struct PassCountRow {
    const char* target;
    const char* expression;
    int passes;
    int copies;
};

extern const std::vector<PassCountRow> pass_count_rows;

// Every expression of the table on every GL ES target (gles11, gles11-ext, mesa-gles11, and
// m3g, whose classic modes and presets are GL ES 1.1's) that
// compiles it: passes and copies are the table's on a row's own target, −1 elsewhere.
std::vector<PassCountRow> es_pass_count_rows();

} // namespace passplan::test_support
