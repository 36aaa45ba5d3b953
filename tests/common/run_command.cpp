#include "tests/common/run_command.hpp"

#include "support/input_file.hpp"

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

namespace passplan::testing {

std::string shell_quote(const std::string& argument) {
    std::string quoted = "'";
    for (char c : argument) {
        if (c == '\'') quoted += "'\\''";
        else quoted += c;
    }
    return quoted + "'";
}

std::string scratch_directory(const std::string& name) {
    auto path = std::filesystem::path(PASSPLAN_BINARY_DIR) / "test-scratch" /
                (name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path.string();
}

std::set<std::string> files_in(const std::string& folder) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) names.insert(entry.path().filename().string());
    return names;
}

CommandResult run_shell(const std::string& script) {
    static int counter = 0;
    std::string directory = scratch_directory("shell" + std::to_string(counter++));
    std::string out_path = directory + "/stdout", err_path = directory + "/stderr";
    std::string command = "PASSPLAN=" + shell_quote(PASSPLAN_EXECUTABLE) + "; export PASSPLAN; { " + script + "\n} >" +
                          shell_quote(out_path) + " 2>" + shell_quote(err_path);
    int status = std::system(command.c_str());
    CommandResult result;
    result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_file(out_path);
    result.err = read_file(err_path);
    std::filesystem::remove_all(directory);
    return result;
}

CommandResult run_passplan(const std::string& arguments) { return run_shell("\"$PASSPLAN\" " + arguments + " </dev/null"); }

} // namespace passplan::testing
