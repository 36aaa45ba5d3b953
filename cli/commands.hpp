#pragma once
// The passplan subcommands. Each one adds itself to the application with its flags and a
// callback; the callbacks throw passplan::InputError for bad input (exit status 2).

#include <CLI/CLI.hpp>

namespace passplan::cli {

void add_parse_command(CLI::App& app);
void add_compile_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_analyze_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_stress_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_target_command(CLI::App& app);

// Thrown by a command that ran to the end but whose result is a failure the caller must see
// in the exit status (`stress` finding a bound violated: 1). Its report is already written.
struct ExitStatus {
    int status = 1;
};

} // namespace passplan::cli
