#pragma once
// What the commands share: reading a program from the command line or a file, resolving
// the target, writing results to standard output or atomically to a file.

#include "compiler/compile.hpp"
#include "compiler/plan.hpp"
#include "compiler/target.hpp"
#include "runtime/binding_spec.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace passplan::cli {

struct ProgramSource {
    std::string text;
    std::string where; // the file name, or "<expr>"
};

// Exactly one of `expression` and `file` must be given (InputError otherwise).
ProgramSource read_program_source(const std::string& expression, const std::string& file);

// What `run` and `check` execute: the plan FILE.json of --plan (its graph lowered from its
// expression, empty without one), or the program of EXPR or -f FILE compiled for `target`.
// Giving --plan with a program is an InputError.
compiler::Compiled plan_from_arguments(const std::string& expression, const std::string& file,
                                       const std::string& plan_file, const compiler::Target& target,
                                       const compiler::CompileOptions& options = {});

// Every input of `plan` bound, or an InputError with the flag that binds it:
// "no binding for texture 'C' (use --bind C=SPEC)".
void require_bindings(const runtime::Bindings& bindings, const plan::Plan& plan);

// Writes `content` to `path` atomically, or to standard output when `path` is empty or "-".
void write_output(const std::string& path, std::string_view content);

// The values of --framebuffer and --rounding (and of their lists); an unknown name is an
// InputError listing the known ones. `context` follows the quoted name in the message
// (" in --formats").
PixelFormat framebuffer_format_option(const std::string& name, std::string_view context = "");
RoundingModel rounding_option(const std::string& name);

// `target` as a command's --framebuffer and --rounding say (empty: as it is).
void apply_framebuffer_and_rounding(compiler::Target& target, const std::string& framebuffer,
                                    const std::string& rounding);

// The value of a count or seed flag: decimal digits only, within [min, max]; anything else
// is an InputError "--samples must be a whole number from 1 to 100000000 (got '-1')".
std::uint64_t whole_number_option(const std::string& text, std::string_view flag, std::uint64_t min, std::uint64_t max);

// The limits on counts (docs/cli.md, "Limits").
inline constexpr std::uint64_t max_search_samples = 100'000'000;
inline constexpr std::uint64_t max_bench_repeats = 1000;
inline constexpr std::uint64_t max_stress_passes = 100'000;

// --threads N on a command that executes: the threads that run tiles (default: one per
// core; the bytes are the same for every count). Checked like a count, it sets the
// process's default thread count (support/thread_pool.hpp).
void add_threads_option(CLI::App* command);

// --verbose, or PASSPLAN_DEBUG=1 in the environment.
bool verbose_requested(bool flag);

// The option text shared by every command that takes --target.
std::string target_option_help();

} // namespace passplan::cli
