#include "compiler/simplify.hpp"

#include "compiler/rewrite_rules.hpp"

#include <stdexcept>

namespace passplan::compiler {

using namespace passplan::ir;

namespace {

// Every rule makes the graph strictly smaller or closer to canonical, so a handful of
// rounds suffices; the bound only turns a bug into an error instead of a hang.
constexpr int max_rounds = 64;

Graph empty_like(const Graph& graph) {
    Graph result;
    result.source_name = graph.source_name;
    result.source_text = graph.source_text;
    return result;
}

// Rebuilds the live nodes of `graph` through `build(node, location)`, operands remapped.
template <class Build> void rebuild(const Graph& graph, Graph& into, Build build) {
    std::vector<NodeId> new_id(graph.size(), 0);
    for (NodeId id : live_nodes(graph)) {
        Node node = graph[id];
        for (int k = 0; k < arity(node.op); ++k) node.operands[std::size_t(k)] = new_id[node.operands[std::size_t(k)]];
        new_id[id] = build(std::move(node), graph.location(id));
    }
    if (graph.size() > 0) into.output = {new_id[graph.output.rgb], new_id[graph.output.alpha]};
}

} // namespace

Graph without_dead_nodes(const Graph& graph) {
    Graph result = empty_like(graph);
    rebuild(graph, result, [&](Node node, std::optional<SourceLocation> where) {
        return result.add(std::move(node), where);
    });
    return result;
}

Graph simplify(const Graph& graph, SimplifyLog* log) {
    Graph current = without_dead_nodes(graph);
    for (int round = 1; round <= max_rounds; ++round) {
        Graph next = empty_like(current);
        Rewriter rewriter(next, log ? &log->rules_applied : nullptr);
        rebuild(current, next, [&](Node node, std::optional<SourceLocation> where) {
            rewriter.set_location(where);
            return rewriter.make(std::move(node));
        });
        if (log) log->rounds = round;
        current = without_dead_nodes(next);
        if (!rewriter.changed()) return current;
    }
    throw std::logic_error("simplify: the rewrite rules did not reach a fixed point");
}

} // namespace passplan::compiler
