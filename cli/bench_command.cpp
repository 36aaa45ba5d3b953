// Placeholder registration of `passplan bench`; replaced by the command's implementation.
#include "cli/commands.hpp"
#include "support/diagnostic.hpp"

namespace passplan::cli {

void add_bench_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("bench", "Run time against error over a suite of expressions");
    command->allow_extras();
    command->callback([] { throw InputError("passplan bench is not available in this build"); });
}

} // namespace passplan::cli
