#pragma once
// The passplan subcommands. Each one adds itself to the application with its flags and a
// callback; the callbacks throw passplan::InputError for bad input (exit status 2).

#include <CLI/CLI.hpp>

namespace passplan::cli {

void add_parse_command(CLI::App& app);
void add_compile_command(CLI::App& app);
void add_run_command(CLI::App& app);

} // namespace passplan::cli
