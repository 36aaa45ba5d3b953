#pragma once
// Runs bin/passplan (or any command) in a shell and captures what it printed.

#include <set>
#include <string>

namespace passplan::testing {

struct CommandResult {
    int exit_status = -1;
    std::string out; // standard output
    std::string err; // standard error
};

// Runs `arguments` (already shell-quoted where needed) after the passplan executable, with
// standard input from /dev/null.
CommandResult run_passplan(const std::string& arguments);

// Runs a /bin/sh script in which $PASSPLAN is the passplan executable; what the script
// prints is captured.
CommandResult run_shell(const std::string& script);

// Quotes one argument for /bin/sh.
std::string shell_quote(const std::string& argument);

// A fresh empty folder under the build tree for a test's files.
std::string scratch_directory(const std::string& name);

// The names of the files in `folder`, hidden ones (temporaries) included.
std::set<std::string> files_in(const std::string& folder);

} // namespace passplan::testing
