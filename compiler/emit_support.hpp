#pragma once
// What the source emitters (emit_c.cpp for GL ES 1.1 C, emit_m3g.cpp for M3G Java) spell
// alike: names made into identifiers, text made safe inside a /* */ comment, float literals
// that read back as the same float, counts in words.

#include <functional>
#include <set>
#include <string>

namespace passplan::plan {

// Input and temporary names become identifiers of the emitted source: anything that is not
// [A-Za-z0-9_] is spelt '_', a leading digit gets a "t_" prefix, a reserved word (as the
// language's `reserved` says) a trailing '_', and collisions a number.
class IdentifierNames {
public:
    explicit IdentifierNames(std::function<bool(const std::string&)> reserved) : reserved_(std::move(reserved)) {}
    std::string add(const std::string& name);

private:
    std::function<bool(const std::string&)> reserved_;
    std::set<std::string> used_;
};

enum class SourceLanguage { C, Java };

// Text that goes inside a /* */ comment, on one line: control characters become spaces, and
// no early "*/" can appear, nor a trigraph in C. In Java every byte above 0x7F becomes '?' (the
// source reads the same in any encoding) and backslashes are doubled, so that none starts a
// Unicode escape (javac reads \u002a/ as the end of the comment).
std::string comment_text(std::string text, SourceLanguage language = SourceLanguage::C);

// The shortest decimal that reads back as float(value), with C's and Java's "f" suffix.
std::string float_literal(double value);

// "1 pass", "2 passes".
std::string counted(int count, const char* singular, const char* plural);

} // namespace passplan::plan
