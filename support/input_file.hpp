#pragma once
// Reading a command's input files. An input is a regular file, or "-" for standard input;
// anything else (a FIFO, a directory, a device such as /dev/zero) is refused before it is
// opened, so that no read blocks or runs without end. Every input read is remembered, so
// that an output naming one of them can be refused (support/output_files.hpp).

#include <cstddef>
#include <string>

namespace passplan {

// The most bytes a text input (a program, a plan, a target, a scene, a suite) may have.
inline constexpr std::size_t max_input_bytes = std::size_t(64) << 20;

// Reads a whole input: a regular file, or standard input when `path` is "-" (which can be
// read once). Throws InputError "<path>: no such file", "<path>: is a directory",
// "<path>: is not a regular file (a FIFO)", "<path>: cannot read: <reason>" or
// "<path>: larger than the N MiB an input may have".
std::string read_file(const std::string& path, std::size_t max_bytes = max_input_bytes);

// Checks that `path` names a regular file and remembers it as an input, for readers that
// open the file themselves (image libraries). Throws InputError as read_file does.
void check_input_file(const std::string& path);

// Whether the file `device`/`inode` was read as an input by this process.
bool is_input_file(unsigned long long device, unsigned long long inode);

} // namespace passplan
