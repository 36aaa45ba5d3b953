#pragma once
// A strict little XML well-formedness check for the SVG files the tests read: balanced and
// properly nested elements, quoted attributes, only the predefined and numeric entities.
// It returns the first problem (empty when the document is well formed) and counts the
// elements by name, so tests can check e.g. how many <circle> points a plot holds.

#include <cctype>
#include <map>
#include <string>
#include <vector>

namespace passplan::testing {

struct XmlCheck {
    std::string problem;                 // empty: well formed
    std::map<std::string, int> elements; // how many of each element
};

inline XmlCheck check_xml(const std::string& text) {
    XmlCheck check;
    std::vector<std::string> open;
    std::size_t i = 0;
    bool root_seen = false;
    auto fail = [&](const std::string& what) {
        check.problem = what + " at byte " + std::to_string(i);
        return check;
    };
    auto name_at = [&](std::size_t& at) {
        std::size_t start = at;
        while (at < text.size() && (std::isalnum(static_cast<unsigned char>(text[at])) || text[at] == '-' ||
                                    text[at] == '_' || text[at] == ':' || text[at] == '.'))
            ++at;
        return text.substr(start, at - start);
    };
    auto entity_ok = [&](std::size_t at) {
        std::size_t end = text.find(';', at);
        if (end == std::string::npos) return false;
        std::string entity = text.substr(at + 1, end - at - 1);
        if (entity == "lt" || entity == "gt" || entity == "amp" || entity == "quot" || entity == "apos") return true;
        if (entity.size() > 1 && entity[0] == '#') {
            for (std::size_t k = 1; k < entity.size(); ++k)
                if (!std::isdigit(static_cast<unsigned char>(entity[k]))) return false;
            return true;
        }
        return false;
    };
    while (i < text.size()) {
        if (text[i] != '<') {
            if (text[i] == '&' && !entity_ok(i)) return fail("bad entity");
            if (open.empty() && !std::isspace(static_cast<unsigned char>(text[i]))) return fail("text outside the root");
            ++i;
            continue;
        }
        if (text.compare(i, 5, "<?xml") == 0) {
            std::size_t end = text.find("?>", i);
            if (end == std::string::npos || i != 0) return fail("bad XML declaration");
            i = end + 2;
            continue;
        }
        if (text.compare(i, 4, "<!--") == 0) {
            std::size_t end = text.find("-->", i);
            if (end == std::string::npos) return fail("unterminated comment");
            i = end + 3;
            continue;
        }
        if (text.compare(i, 2, "</") == 0) {
            std::size_t at = i + 2;
            std::string name = name_at(at);
            if (at >= text.size() || text[at] != '>') return fail("bad end tag");
            if (open.empty() || open.back() != name) return fail("end tag </" + name + "> does not match");
            open.pop_back();
            i = at + 1;
            continue;
        }
        std::size_t at = i + 1;
        std::string name = name_at(at);
        if (name.empty()) return fail("bad start tag");
        if (open.empty()) {
            if (root_seen) return fail("second root element");
            root_seen = true;
        }
        while (true) {
            while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
            if (at >= text.size()) return fail("unterminated tag");
            if (text[at] == '>' || text.compare(at, 2, "/>") == 0) break;
            std::string attribute = name_at(at);
            if (attribute.empty() || at >= text.size() || text[at] != '=') return fail("bad attribute in <" + name + ">");
            ++at;
            if (at >= text.size() || text[at] != '"') return fail("unquoted attribute in <" + name + ">");
            std::size_t end = text.find('"', at + 1);
            if (end == std::string::npos) return fail("unterminated attribute");
            for (std::size_t k = at + 1; k < end; ++k) {
                if (text[k] == '<') return fail("'<' in an attribute");
                if (text[k] == '&' && !entity_ok(k)) return fail("bad entity in an attribute");
            }
            at = end + 1;
        }
        ++check.elements[name];
        if (text[at] == '>') {
            open.push_back(name);
            i = at + 1;
        } else {
            i = at + 2;
        }
    }
    if (!open.empty()) return fail("unclosed <" + open.back() + ">");
    if (!root_seen) return fail("no root element");
    return check;
}

} // namespace passplan::testing
