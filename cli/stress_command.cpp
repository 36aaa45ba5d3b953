// Placeholder registration of `passplan stress`; replaced by the command's implementation.
#include "cli/commands.hpp"
#include "support/diagnostic.hpp"

namespace passplan::cli {

void add_stress_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("stress", "Numerical stability of long pass chains against the bound");
    command->allow_extras();
    command->callback([] { throw InputError("passplan stress is not available in this build"); });
}

} // namespace passplan::cli
