#pragma once
// What the commands share: reading a program from the command line or a file, resolving
// the target, writing results to standard output or atomically to a file.

#include "compiler/target.hpp"

#include <string>
#include <string_view>

namespace passplan::cli {

struct ProgramSource {
    std::string text;
    std::string where; // the file name, or "<expr>"
};

// Exactly one of `expression` and `file` must be given (InputError otherwise).
ProgramSource read_program_source(const std::string& expression, const std::string& file);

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

// --verbose, or PASSPLAN_DEBUG=1 in the environment.
bool verbose_requested(bool flag);

// The option text shared by every command that takes --target.
inline constexpr const char* target_option_help =
    "Built-in target (gl11, gl13, gl14, gles11, gles11-ext) or a target FILE.json";

} // namespace passplan::cli
