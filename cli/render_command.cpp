// Placeholder registration of `passplan render`; replaced by the command's implementation.
#include "cli/commands.hpp"
#include "support/diagnostic.hpp"

namespace passplan::cli {

void add_render_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("render", "Render a scene file through the 8-bit pipeline");
    command->allow_extras();
    command->callback([] { throw InputError("passplan render is not available in this build"); });
}

} // namespace passplan::cli
