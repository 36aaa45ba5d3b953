// Compile time of the pass planner: hand-sized expressions (exhaustive search),
// 1,000-operation ones (the greedy list scheduler) and let-chains 1…64 deep, whose values
// are shared (a tree would double with every line), for the built-in targets.

#include "compiler/compile.hpp"
#include "compiler/ir.hpp"
#include "tests/common/let_chains.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

namespace {

using passplan::compiler::builtin_target;
using passplan::ir::Graph;
using passplan::ir::NodeId;
using passplan::ir::Op;

// Large expressions are built as graphs: the language limits how deep a text may nest.

// A sum of `terms` products of two of 64 textures: 2·terms − 1 operations.
Graph long_sum(int terms) {
    Graph graph;
    auto texture = [&](int i) { return graph.texture("T" + std::to_string(i % 64)); };
    NodeId sum = graph.binary(Op::Multiply, texture(0), texture(1));
    for (int i = 1; i < terms; ++i) sum = graph.binary(Op::Add, sum, graph.binary(Op::Multiply, texture(2 * i), texture(2 * i + 1)));
    graph.output = {sum, sum};
    return graph;
}

// A random tree of + and × over eight textures with `operations` operations (a fixed
// SplitMix64 stream, so every run compiles the same expression).
Graph random_tree(int operations, std::uint64_t seed) {
    auto next = [&seed] {
        std::uint64_t z = (seed += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    };
    Graph graph;
    auto build = [&](auto& self, int count) -> NodeId {
        if (count == 0) return graph.texture(std::string(1, char('A' + next() % 8)));
        int left = int(next() % std::uint64_t(count));
        Op op = next() % 2 ? Op::Add : Op::Multiply;
        NodeId a = self(self, left);
        NodeId b = self(self, count - 1 - left);
        return graph.binary(op, a, b);
    };
    NodeId root = build(build, operations);
    graph.output = {root, root};
    return graph;
}

void compile_graph(benchmark::State& state, const Graph& graph, const char* target_name, int temporaries = 0) {
    auto target = builtin_target(target_name);
    if (temporaries > 0) target.temporaries.max_temporaries = temporaries;
    std::size_t passes = 0;
    for (auto _ : state) {
        auto compiled = passplan::compiler::compile_graph(graph, target);
        passes = passplan::plan::summarize(compiled.plan).passes;
        benchmark::DoNotOptimize(compiled.plan.steps.data());
    }
    state.counters["operations"] = double(passplan::compiler::operation_count(graph, graph.output.rgb));
    state.counters["passes"] = double(passes);
}

void compile_text(benchmark::State& state, const char* expression, const char* target_name) {
    auto target = builtin_target(target_name);
    for (auto _ : state) {
        auto compiled = passplan::compiler::compile(expression, "<bench>", target);
        benchmark::DoNotOptimize(compiled.plan.steps.data());
    }
}

void compile_program(benchmark::State& state, const std::string& program, const char* target_name) {
    auto target = builtin_target(target_name);
    std::size_t passes = 0;
    for (auto _ : state) {
        auto compiled = passplan::compiler::compile(program, "<bench>", target);
        passes = passplan::plan::summarize(compiled.plan).passes;
        benchmark::DoNotOptimize(compiled.plan.steps.data());
    }
    state.counters["passes"] = double(passes);
}

void BM_AbPlusCd(benchmark::State& state) { compile_text(state, "AB + CD", "gles11"); }
void BM_SquaringChain(benchmark::State& state) { compile_program(state, passplan::test_support::squaring_chain("A + B", int(state.range(0))), "gles11"); }
void BM_ProductSumChain(benchmark::State& state) {
    compile_program(state, passplan::test_support::product_sum_chain(int(state.range(0))), "gles11");
}
void BM_HandSized(benchmark::State& state) { compile_text(state, "(AB + CD)(EF + GH)", "gles11"); }
void BM_LongSum1000(benchmark::State& state) { compile_graph(state, long_sum(500), "gles11"); }
// A random tree needs about log2(size) temporaries at once (its Strahler number), more than
// the built-ins' four: the benchmark allows 16.
void BM_RandomTree1000(benchmark::State& state) { compile_graph(state, random_tree(1000, 1), "gles11-ext", 16); }

BENCHMARK(BM_AbPlusCd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HandSized)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LongSum1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RandomTree1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SquaringChain)->RangeMultiplier(2)->Range(1, 64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProductSumChain)->RangeMultiplier(2)->Range(1, 64)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
