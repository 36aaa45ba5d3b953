#pragma once
// Located diagnostics in the one format every passplan tool prints:
//
//   <where>:<line>:<col>: error: <what>
//   <the source line>
//       ^
//
// `where` is a file name, or "<expr>" for an expression given on the command line.
// Lines and columns count from 1; columns count bytes.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace passplan {

// A place in a source text: 1-based line and column, plus the byte offset and the length
// of the construct it points at (a caret is drawn under its first byte).
struct SourceLocation {
    int line = 1;
    int column = 1;
    std::size_t offset = 0;
    std::size_t length = 1;

    friend bool operator==(const SourceLocation&, const SourceLocation&) = default;
};

// Computes line and column of `offset` in `source`.
SourceLocation locate(std::string_view source, std::size_t offset, std::size_t length = 1);

struct Diagnostic {
    std::string where;                      // file name, "<expr>", or a JSON file's name
    std::optional<SourceLocation> location; // absent for errors about a whole input
    std::string message;                    // what is wrong, without a trailing period
    std::string source_line;                // the line the location points into

    // The full text: header line, then the source line and a caret when located.
    std::string render() const;
};

// Builds a located diagnostic, taking the source line from `source`.
Diagnostic make_diagnostic(std::string where, std::string_view source, SourceLocation location,
                           std::string message);

// Bad input or usage: the command prints the diagnostic and exits with status 2.
class InputError : public std::runtime_error {
public:
    explicit InputError(Diagnostic diagnostic);
    explicit InputError(std::string message); // not tied to a place in a text

    const Diagnostic& diagnostic() const { return diagnostic_; }

private:
    Diagnostic diagnostic_;
};

} // namespace passplan
