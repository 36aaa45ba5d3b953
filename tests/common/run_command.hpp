#pragma once
// Runs bin/passplan (or any command) in a shell and captures what it printed.

#include <string>

namespace passplan::testing {

struct CommandResult {
    int exit_status = -1;
    std::string out; // standard output
    std::string err; // standard error
};

// Runs `arguments` (already shell-quoted where needed) after the passplan executable.
CommandResult run_passplan(const std::string& arguments);

// Quotes one argument for /bin/sh.
std::string shell_quote(const std::string& argument);

// A fresh empty folder under the build tree for a test's files.
std::string scratch_directory(const std::string& name);

} // namespace passplan::testing
