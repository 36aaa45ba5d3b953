#include "compiler/emit_support.hpp"

#include "support/identifier.hpp"

#include <cstdio>
#include <cstdlib>

namespace passplan::plan {

std::string IdentifierNames::add(const std::string& text) {
    std::string name;
    for (char c : text) name += is_identifier_character(c) ? c : '_';
    if (!is_identifier(name)) name = "t_" + name; // only a leading digit (or nothing) is left to fix
    if (reserved_(name)) name += "_";
    std::string unique = name;
    for (int suffix = 2; used_.count(unique); ++suffix) unique = name + "_" + std::to_string(suffix);
    used_.insert(unique);
    return unique;
}

std::string comment_text(std::string text, SourceLanguage language) {
    const bool java = language == SourceLanguage::Java;
    for (char& c : text) {
        const auto byte = static_cast<unsigned char>(c);
        // Control characters (a NUL above all) become spaces: the comment stays one line of text.
        if (byte < 0x20 || byte == 0x7F) c = ' ';
        else if (java && byte > 0x7F) c = '?';
    }
    std::string safe;
    for (std::size_t i = 0; i < text.size(); ++i) {
        safe += text[i];
        const char next = i + 1 < text.size() ? text[i + 1] : '\0';
        if ((text[i] == '*' && next == '/') || (!java && text[i] == '?' && next == '?')) safe += ' ';
        if (java && text[i] == '\\') safe += '\\';
    }
    return safe;
}

std::string float_literal(double value) {
    char text[40];
    for (int precision = 1; precision <= 9; ++precision) {
        std::snprintf(text, sizeof text, "%.*g", precision, value);
        if (float(std::strtod(text, nullptr)) == float(value)) break;
    }
    std::string literal = text;
    if (literal.find_first_of(".e") == std::string::npos) literal += ".0";
    return literal + "f";
}

std::string counted(int count, const char* singular, const char* plural) {
    return std::to_string(count) + " " + (count == 1 ? singular : plural);
}

} // namespace passplan::plan
