#include "cli/command_support.hpp"

#include "support/atomic_file.hpp"
#include "support/diagnostic.hpp"

#include <cstdlib>
#include <iostream>

namespace passplan::cli {

ProgramSource read_program_source(const std::string& expression, const std::string& file) {
    if (!expression.empty() && !file.empty())
        throw InputError("give either an expression or -f FILE, not both");
    if (!file.empty()) return ProgramSource{read_file(file), file};
    if (expression.empty()) throw InputError("no expression given (pass one, or -f FILE)");
    return ProgramSource{expression, "<expr>"};
}

void write_output(const std::string& path, std::string_view content) {
    if (path.empty() || path == "-") {
        std::cout << content;
        std::cout.flush();
        return;
    }
    write_file_atomically(path, content);
}

bool verbose_requested(bool flag) {
    if (flag) return true;
    const char* debug = std::getenv("PASSPLAN_DEBUG");
    return debug && std::string_view(debug) == "1";
}

} // namespace passplan::cli
