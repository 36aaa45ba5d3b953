// Placeholder registration of `passplan analyze`; replaced by the command's implementation.
#include "cli/commands.hpp"
#include "support/diagnostic.hpp"

namespace passplan::cli {

void add_analyze_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("analyze", "Bound and measure the precision of a compiled expression");
    command->allow_extras();
    command->callback([] { throw InputError("passplan analyze is not available in this build"); });
}

} // namespace passplan::cli
