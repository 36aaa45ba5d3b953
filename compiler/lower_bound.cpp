#include "compiler/lower_bound.hpp"

#include <algorithm>
#include <set>

namespace passplan::compiler {

PassLowerBound pass_lower_bound(const ir::Graph& graph, const Target& target) {
    std::set<std::string> textures;
    for (ir::NodeId id : ir::live_nodes(graph))
        if (graph[id].op == ir::Op::Texture) textures.insert(graph[id].name);
    PassLowerBound bound;
    bound.textures = int(textures.size());
    bound.units = std::max(1, target.texture_units);
    bound.passes = std::max(1, (bound.textures + bound.units - 1) / bound.units);
    return bound;
}

bool meets(const plan::Plan& plan, const PassLowerBound& bound) {
    const auto summary = plan::summarize(plan);
    return summary.copies == 0 && summary.passes <= bound.passes;
}

namespace {

std::string count(int n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

} // namespace

std::string describe_against(const plan::Plan& plan, const PassLowerBound& bound) {
    const std::string lower = count(bound.passes, "pass", "passes") + " for " +
                              count(bound.textures, "texture", "textures") + " on " + count(bound.units, "unit", "units");
    if (meets(plan, bound)) return "minimal (meets the lower bound: " + lower + ")";
    const auto summary = plan::summarize(plan);
    std::string text = count(summary.passes, "pass", "passes");
    if (summary.copies > 0) text += ", " + count(summary.copies, "copy", "copies");
    text += ": ";
    const int extra = summary.passes - bound.passes;
    if (extra > 0) text += count(extra, "pass", "passes");
    if (summary.copies > 0) text += std::string(extra > 0 ? " and " : "") + count(summary.copies, "copy", "copies");
    return text + " above the lower bound (" + lower + ")";
}

} // namespace passplan::compiler
