#include "support/diagnostic.hpp"

#include "support/utf8.hpp"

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

namespace {

// Lines longer than this are shown as a window around the caret.
constexpr std::size_t max_shown_line = 160;

} // namespace

std::string Diagnostic::render() const {
    std::string text = where.empty() ? std::string("passplan") : where;
    if (location) {
        text += ':' + std::to_string(location->line) + ':' + std::to_string(location->column);
    }
    text += ": error: " + message + '\n';
    if (location) {
        // The line as a terminal shows it: control characters and bytes that are not UTF-8
        // become '?', and the caret sits under the character at the column's byte, tabs kept.
        const std::string_view line = source_line;
        const std::size_t caret = std::size_t(std::max(location->column, 1) - 1);
        std::size_t begin = 0, end = line.size();
        if (line.size() > max_shown_line) {
            begin = caret > max_shown_line / 2 ? std::min(caret, line.size()) - max_shown_line / 2 : 0;
            end = std::min(line.size(), begin + max_shown_line);
        }
        std::string shown = begin > 0 ? "…" : "", pad = begin > 0 ? " " : "";
        for (std::size_t i = begin; i < end;) {
            const std::size_t length = utf8_character_length(line, i);
            const unsigned char c = static_cast<unsigned char>(line[i]);
            if (length == 0 || (length == 1 && ((c < 0x20 && c != '\t') || c == 0x7F))) {
                shown += '?';
            } else {
                shown.append(line, i, length);
            }
            if (i < caret) pad += c == '\t' ? '\t' : ' ';
            i += length == 0 ? 1 : length;
        }
        if (end < line.size()) shown += "…";
        for (std::size_t i = line.size(); i < caret; ++i) pad += ' ';
        text += shown + '\n' + pad + "^\n";
    }
    return text;
}

InputError::InputError(Diagnostic diagnostic)
    : std::runtime_error(diagnostic.render()), diagnostic_(std::move(diagnostic)) {}

InputError::InputError(std::string message)
    : InputError(Diagnostic{"", std::nullopt, std::move(message), ""}) {}

} // namespace passplan
