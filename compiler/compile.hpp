#pragma once
// The compiler's table of contents: source text to plan, one pass after another.
//
//   parse → lower → simplify → schedule (RGB, alpha) → assemble → equal forms
//
// Equal forms: the e-graph of the simplified expression (compiler/egraph.hpp,
// compiler/equality_rules.hpp) is saturated, its forms extracted, scheduled and assembled
// in turn, and the cheapest plan kept (docs/planning.md).
//
// With `verbose`, each pass is logged with its result and the time it took (the CLI's
// --verbose, or PASSPLAN_DEBUG=1 in the environment).

#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "compiler/plan_meaning.hpp"
#include "compiler/schedule.hpp"
#include "compiler/target.hpp"

#include <ostream>
#include <string_view>

namespace passplan::compiler {

struct CompileOptions {
    ScheduleOptions schedule;
    std::ostream* log = nullptr; // where --verbose writes; null: silent
};

struct Compiled {
    ir::Graph graph;     // the simplified IR the plan computes
    plan::Plan plan;
    PlanMeaning meaning; // each step's exact value in `graph` (bound_facts_for reads it)
};

// Compiles `source` (named `where` in diagnostics: a file name or "<expr>") for `target`.
// Bad programs and expressions the target cannot compute are InputErrors with a caret.
Compiled compile(std::string_view source, std::string_view where, const Target& target,
                 const CompileOptions& options = {});

// Parses and lowers a program without scheduling it (the graph a plan's `expression` denotes).
ir::Graph lower_source(std::string_view source, std::string_view where);

// The same from an already lowered graph (tests, generated expressions).
Compiled compile_graph(ir::Graph graph, const Target& target, const CompileOptions& options = {});

} // namespace passplan::compiler
