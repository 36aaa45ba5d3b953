#pragma once
// Plans as versioned JSON, the contract that other tools read (docs/plan-format.md has every
// field, its type and default).
//
// The writer is canonical: every field is written, in a fixed order, absent optional values as
// null, so the same plan always gives the same bytes and files diff well. The loader is
// forgiving only where GL is: any field but "version" and a step's "kind" may be omitted and
// then takes the value of a default-constructed plan::Plan / Pass / ... (GL's initial state).
// Everything else that is wrong is an InputError located at the offending value: unknown or
// misspelt fields, wrong types, unknown GL names (the accepted ones are listed), out-of-range
// numbers, and plans that cannot run (a texture read before the copy that writes it, a
// crossbar unit outside the pass, a copy that needs alpha from a framebuffer without it).
//
// For every plan the loader accepts, load_plan(plan_to_json(p), ...) == p.

#include "compiler/plan.hpp"

#include <string>

namespace passplan::plan {

// Pretty-printed JSON, two-space indent, ending in a newline.
std::string plan_to_json(const Plan& plan);

// Parses and validates a plan; `where` names the text in diagnostics (usually its file name).
Plan load_plan(const std::string& text, const std::string& where);

// Reads `path` and loads it; diagnostics name `path`.
Plan load_plan_file(const std::string& path);

} // namespace passplan::plan
