#pragma once
// A lower bound on the passes any plan of an expression needs on a target, independent of
// the search: every texture the value reads is read by some pass, and a pass reads at most
// `texture_units` of them, so no plan has fewer than ⌈textures ÷ units⌉ passes (and none
// fewer than one). A plan that meets it with no copy is minimal.

#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "compiler/target.hpp"

#include <string>

namespace passplan::compiler {

struct PassLowerBound {
    int passes = 1;
    int textures = 0; // distinct textures the outputs read
    int units = 1;
};

PassLowerBound pass_lower_bound(const ir::Graph& graph, const Target& target);

// Whether `plan` meets the bound: as many passes and no copy.
bool meets(const plan::Plan& plan, const PassLowerBound& bound);

// "minimal (meets the lower bound: 2 passes for 4 textures on 2 units)", or the gap:
// "5 passes, 1 copy: 1 pass and 1 copy above the lower bound (4 passes for 8 textures on 2 units)".
std::string describe_against(const plan::Plan& plan, const PassLowerBound& bound);

} // namespace passplan::compiler
