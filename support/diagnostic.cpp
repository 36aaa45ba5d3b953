#include "support/diagnostic.hpp"

#include <algorithm>

namespace passplan {

SourceLocation locate(std::string_view source, std::size_t offset, std::size_t length) {
    offset = std::min(offset, source.size());
    SourceLocation location;
    location.offset = offset;
    location.length = std::max<std::size_t>(length, 1);
    for (std::size_t i = 0; i < offset; ++i) {
        if (source[i] == '\n') {
            ++location.line;
            location.column = 1;
        } else {
            ++location.column;
        }
    }
    return location;
}

static std::string_view line_at(std::string_view source, std::size_t offset) {
    offset = std::min(offset, source.size());
    std::size_t begin = 0;
    if (offset > 0) {
        std::size_t newline = source.rfind('\n', offset - 1);
        if (newline != std::string_view::npos) begin = newline + 1;
    }
    std::size_t end = source.find('\n', begin);
    if (end == std::string_view::npos) end = source.size();
    std::string_view line = source.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
}

Diagnostic make_diagnostic(std::string where, std::string_view source, SourceLocation location,
                           std::string message) {
    Diagnostic diagnostic;
    diagnostic.where = std::move(where);
    diagnostic.location = location;
    diagnostic.message = std::move(message);
    diagnostic.source_line = std::string(line_at(source, location.offset));
    return diagnostic;
}

std::string Diagnostic::render() const {
    std::string text = where.empty() ? std::string("passplan") : where;
    if (location) {
        text += ':' + std::to_string(location->line) + ':' + std::to_string(location->column);
    }
    text += ": error: " + message + '\n';
    if (location) {
        text += source_line + '\n';
        // Keep tabs so the caret lines up under the same column in a terminal.
        std::string pad;
        for (int i = 1; i < location->column && std::size_t(i - 1) < source_line.size(); ++i) {
            pad += source_line[std::size_t(i - 1)] == '\t' ? '\t' : ' ';
        }
        for (int i = int(source_line.size()) + 1; i < location->column; ++i) pad += ' ';
        text += pad + "^\n";
    }
    return text;
}

InputError::InputError(Diagnostic diagnostic)
    : std::runtime_error(diagnostic.render()), diagnostic_(std::move(diagnostic)) {}

InputError::InputError(std::string message)
    : InputError(Diagnostic{"", std::nullopt, std::move(message), ""}) {}

} // namespace passplan
