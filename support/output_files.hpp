#pragma once
// A command's output files appear together and whole, or none of them does.
//
// Outputs are collected in memory and written by commit():
//  - a regular file, or a name that does not exist yet, is written to a temporary file in
//    the same folder, flushed to disk and, once every output is written, renamed over its
//    destination; a failure leaves every destination as it was and no temporary behind;
//  - a character device or a FIFO (/dev/null, /dev/stdout, a pipe) is written in place,
//    never replaced;
//  - a directory, a block device, a socket, a file this process read as an input
//    (support/input_file.hpp), a missing folder and two outputs naming one file are refused
//    before anything is written.
// Symbolic links are followed: the file they name is replaced, the link stays. Temporaries
// are removed on every way out, SIGINT, SIGTERM, SIGHUP, SIGQUIT and SIGPIPE included.

#include <string>
#include <string_view>
#include <vector>

namespace passplan {

class OutputFiles {
public:
    // Refuses `path` as a destination (InputError) for any of the reasons above that can be
    // known now; commands call it before their work, so that they fail early.
    static void check_destination(const std::string& path);

    // Adds an output; nothing is written before commit().
    void add(std::string path, std::string content);

    // Writes every output, all or nothing. Throws InputError "<path>: cannot write: <why>".
    void commit();

private:
    struct Output {
        std::string path;
        std::string content;
    };
    std::vector<Output> outputs_;
};

// One output, committed at once.
void write_file_atomically(const std::string& path, std::string_view content);

// Flushes standard output; a failed write (a full disk, a closed pipe) is an InputError.
void flush_standard_output();

} // namespace passplan
