#pragma once
// Identifiers as the language's words and emitted C spell them: [A-Za-z_][A-Za-z0-9_]*, in
// ASCII whatever the locale, so that the grammar and the back ends agree on what a name is.

#include <string_view>

namespace passplan {

constexpr bool is_identifier_character(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

constexpr bool is_identifier(std::string_view text) {
    if (text.empty() || (text.front() >= '0' && text.front() <= '9')) return false;
    for (char c : text)
        if (!is_identifier_character(c)) return false;
    return true;
}

} // namespace passplan
