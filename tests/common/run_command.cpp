#include "tests/common/run_command.hpp"

#include "support/atomic_file.hpp"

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

CommandResult run_passplan(const std::string& arguments) {
    static int counter = 0;
    std::string directory = scratch_directory("run" + std::to_string(counter++));
    std::string out_path = directory + "/stdout", err_path = directory + "/stderr";
    std::string command = shell_quote(PASSPLAN_EXECUTABLE) + " " + arguments + " >" +
                          shell_quote(out_path) + " 2>" + shell_quote(err_path) + " </dev/null";
    int status = std::system(command.c_str());
    CommandResult result;
    result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_file(out_path);
    result.err = read_file(err_path);
    std::filesystem::remove_all(directory);
    return result;
}

} // namespace passplan::testing
