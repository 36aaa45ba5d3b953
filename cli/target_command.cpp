// passplan target --from-gl: the target the GL device offers, as a target file.

#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "support/diagnostic.hpp"

#include <memory>

namespace passplan::cli {

namespace {

struct TargetCommandOptions {
    bool from_gl = false;
    std::string output;
};

void run_target(const TargetCommandOptions& options) {
    if (!options.from_gl) throw InputError("target: give --from-gl (the device is the only source of a target this command reads)");
    const std::string text = device_target_text();
    device_target(); // the loader accepts what is written
    write_output(options.output, text);
}

} // namespace

void add_target_command(CLI::App& app) {
    auto options = std::make_shared<TargetCommandOptions>();
    CLI::App* command = app.add_subcommand("target", "Write the target the GL device offers, as a target file");
    command->add_flag("--from-gl", options->from_gl, "Query the GL ES 1.1 device through EGL (as --backend gl opens it)");
    command->add_option("-o,--output", options->output, "Write to FILE (atomically) instead of standard output");
    command->final_callback([options] { run_target(*options); });
}

} // namespace passplan::cli
