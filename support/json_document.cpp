#include "support/json_document.hpp"

#include "support/input_file.hpp"
#include "support/utf8.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace passplan {

std::string json_pointer_child(const std::string& pointer, const std::string& key) {
    std::string escaped;
    for (char c : key) {
        if (c == '~') escaped += "~0";
        else if (c == '/') escaped += "~1";
        else escaped += c;
    }
    return pointer + "/" + escaped;
}

std::string json_pointer_child(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
}

// Recursive descent over RFC 8259 JSON. Depth is limited so that hostile input cannot
// overflow the stack.
class JsonReader {
public:
    JsonReader(JsonDocument& document) : document_(document), text_(document.text_) {}

    nlohmann::json read_document() {
        skip_space();
        nlohmann::json value = read_value("", 0);
        skip_space();
        if (position_ != text_.size()) fail_here("unexpected text after the JSON value");
        return value;
    }

private:
    static constexpr int max_depth = 256;

    JsonDocument& document_;
    const std::string& text_;
    std::size_t position_ = 0;

    [[noreturn]] void fail_at(std::size_t offset, const std::string& message) const {
        throw InputError(make_diagnostic(document_.where_, text_, locate(text_, offset), message));
    }
    [[noreturn]] void fail_here(const std::string& message) const { fail_at(position_, message); }

    bool at_end() const { return position_ >= text_.size(); }
    char peek() const { return at_end() ? '\0' : text_[position_]; }

    void skip_space() {
        while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r'))
            ++position_;
    }

    void expect(char c, const char* what) {
        if (peek() != c) {
            if (at_end()) fail_here(std::string("unexpected end of file, expected ") + what);
            fail_here(std::string("expected ") + what);
        }
        ++position_;
    }

    nlohmann::json read_value(const std::string& pointer, int depth) {
        if (depth > max_depth) fail_here("JSON nested deeper than 256 levels");
        document_.offsets_[pointer] = position_;
        char c = peek();
        if (c == '{') return read_object(pointer, depth);
        if (c == '[') return read_array(pointer, depth);
        if (c == '"') return read_string();
        if (c == '-' || (c >= '0' && c <= '9')) return read_number();
        if (text_.compare(position_, 4, "true") == 0) { position_ += 4; return true; }
        if (text_.compare(position_, 5, "false") == 0) { position_ += 5; return false; }
        if (text_.compare(position_, 4, "null") == 0) { position_ += 4; return nullptr; }
        if (at_end()) fail_here("unexpected end of file, expected a value");
        fail_here("expected a value");
    }

    nlohmann::json read_object(const std::string& pointer, int depth) {
        nlohmann::json object = nlohmann::json::object();
        ++position_; // '{'
        skip_space();
        if (peek() == '}') { ++position_; return object; }
        while (true) {
            skip_space();
            std::size_t key_offset = position_;
            if (peek() != '"') fail_here("expected a member name in double quotes");
            std::string key = read_string();
            if (object.contains(key)) fail_at(key_offset, "duplicate member '" + key + "'");
            skip_space();
            expect(':', "':' after the member name");
            skip_space();
            object[key] = read_value(json_pointer_child(pointer, key), depth + 1);
            skip_space();
            if (peek() == ',') { ++position_; continue; }
            expect('}', "',' or '}'");
            return object;
        }
    }

    nlohmann::json read_array(const std::string& pointer, int depth) {
        nlohmann::json array = nlohmann::json::array();
        ++position_; // '['
        skip_space();
        if (peek() == ']') { ++position_; return array; }
        while (true) {
            skip_space();
            array.push_back(read_value(json_pointer_child(pointer, array.size()), depth + 1));
            skip_space();
            if (peek() == ',') { ++position_; continue; }
            expect(']', "',' or ']'");
            return array;
        }
    }

    static void append_utf8(std::string& out, unsigned code) {
        if (code < 0x80) {
            out += char(code);
        } else if (code < 0x800) {
            out += char(0xC0 | (code >> 6));
            out += char(0x80 | (code & 0x3F));
        } else if (code < 0x10000) {
            out += char(0xE0 | (code >> 12));
            out += char(0x80 | ((code >> 6) & 0x3F));
            out += char(0x80 | (code & 0x3F));
        } else {
            out += char(0xF0 | (code >> 18));
            out += char(0x80 | ((code >> 12) & 0x3F));
            out += char(0x80 | ((code >> 6) & 0x3F));
            out += char(0x80 | (code & 0x3F));
        }
    }

    // Copies one UTF-8 encoded character, checked as RFC 3629 says.
    void copy_utf8_character(std::string& out) {
        const std::size_t length = utf8_character_length(text_, position_);
        if (length == 0) {
            static constexpr char digits[] = "0123456789abcdef";
            const unsigned lead = static_cast<unsigned char>(text_[position_]);
            fail_here(std::string("invalid UTF-8 in a string (byte 0x") + digits[lead >> 4] + digits[lead & 15] + ")");
        }
        out.append(text_, position_, length);
        position_ += length;
    }

    unsigned read_hex4() {
        unsigned code = 0;
        for (int i = 0; i < 4; ++i) {
            char c = peek();
            unsigned digit;
            if (c >= '0' && c <= '9') digit = unsigned(c - '0');
            else if (c >= 'a' && c <= 'f') digit = unsigned(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') digit = unsigned(c - 'A' + 10);
            else fail_here("expected four hex digits after \\u");
            code = code * 16 + digit;
            ++position_;
        }
        return code;
    }

    std::string read_string() {
        ++position_; // '"'
        std::string out;
        while (true) {
            if (at_end()) fail_here("unterminated string");
            char c = text_[position_];
            if (c == '"') { ++position_; return out; }
            if (static_cast<unsigned char>(c) < 0x20) fail_here("control character in a string");
            if (static_cast<unsigned char>(c) >= 0x80) {
                copy_utf8_character(out);
                continue;
            }
            if (c != '\\') { out += c; ++position_; continue; }
            ++position_;
            char escape = peek();
            ++position_;
            switch (escape) {
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            case '/': out += '/'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                const std::size_t escape_offset = position_ - 2;
                unsigned code = read_hex4();
                if (code >= 0xDC00 && code < 0xE000)
                    fail_at(escape_offset, "a lone UTF-16 low surrogate (" + text_.substr(escape_offset, 6) + ") in a string");
                if (code >= 0xD800 && code < 0xDC00) {
                    if (text_.compare(position_, 2, "\\u") != 0)
                        fail_at(escape_offset, "a UTF-16 high surrogate (" + text_.substr(escape_offset, 6) +
                                                   ") not followed by a low one in a string");
                    position_ += 2;
                    unsigned low = read_hex4();
                    if (low < 0xDC00 || low >= 0xE000)
                        fail_at(escape_offset, "a UTF-16 high surrogate (" + text_.substr(escape_offset, 6) +
                                                   ") not followed by a low one in a string");
                    code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
                }
                if (code == 0) fail_at(escape_offset, "a NUL character (\\u0000) in a string");
                append_utf8(out, code);
                break;
            }
            default: fail_at(position_ - 1, "unknown escape in a string");
            }
        }
    }

    nlohmann::json read_number() {
        std::size_t start = position_;
        bool is_integer = true;
        if (peek() == '-') ++position_;
        if (!(peek() >= '0' && peek() <= '9')) fail_here("expected a digit");
        while (peek() >= '0' && peek() <= '9') ++position_;
        if (peek() == '.') {
            is_integer = false;
            ++position_;
            if (!(peek() >= '0' && peek() <= '9')) fail_here("expected a digit after '.'");
            while (peek() >= '0' && peek() <= '9') ++position_;
        }
        if (peek() == 'e' || peek() == 'E') {
            is_integer = false;
            ++position_;
            if (peek() == '+' || peek() == '-') ++position_;
            if (!(peek() >= '0' && peek() <= '9')) fail_here("expected a digit in the exponent");
            while (peek() >= '0' && peek() <= '9') ++position_;
        }
        std::string number = text_.substr(start, position_ - start);
        if (is_integer) {
            // An integer stays an integer: beyond 64 bits it is out of range, never a double.
            std::int64_t signed_value = 0;
            auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), signed_value);
            if (error == std::errc() && end == number.data() + number.size()) return signed_value;
            std::uint64_t unsigned_value = 0;
            auto [u_end, u_error] = std::from_chars(number.data(), number.data() + number.size(), unsigned_value);
            if (u_error == std::errc() && u_end == number.data() + number.size()) return unsigned_value;
            fail_at(start, "integer " + (number.size() > 24 ? number.substr(0, 20) + "…" : number) +
                               " out of range (integers have at most 64 bits)");
        }
        double value = std::strtod(number.c_str(), nullptr);
        if (!std::isfinite(value)) fail_at(start, "number out of range");
        return value;
    }
};

JsonDocument::JsonDocument(std::string text, std::string where)
    : text_(std::move(text)), where_(std::move(where)) {
    JsonReader reader(*this);
    root_ = reader.read_document();
}

SourceLocation JsonDocument::location_of(const std::string& pointer) const {
    std::string key = pointer;
    while (true) {
        auto found = offsets_.find(key);
        if (found != offsets_.end()) return locate(text_, found->second);
        if (key.empty()) return locate(text_, 0);
        key = key.substr(0, key.rfind('/'));
    }
}

SourceLocation JsonDocument::member_name_location(const std::string& pointer) const {
    const SourceLocation value = location_of(pointer);
    // Back over white space, the ':', white space and the quoted name.
    std::size_t i = value.offset;
    auto skip_space_back = [&] {
        while (i > 0 && std::string_view(" \t\r\n").find(text_[i - 1]) != std::string_view::npos) --i;
    };
    skip_space_back();
    if (i == 0 || text_[i - 1] != ':') return value;
    --i;
    skip_space_back();
    if (i == 0 || text_[i - 1] != '"') return value;
    --i; // at the closing quote
    while (i > 0) {
        --i;
        if (text_[i] != '"') continue;
        std::size_t backslashes = 0;
        while (backslashes < i && text_[i - 1 - backslashes] == '\\') ++backslashes;
        if (backslashes % 2 == 0) return locate(text_, i);
    }
    return value;
}

void JsonDocument::fail(const std::string& pointer, const std::string& message) const {
    throw InputError(make_diagnostic(where_, text_, location_of(pointer), message));
}

std::string json_type_phrase(const nlohmann::json& value) {
    switch (value.type()) {
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return "an integer";
    default: return "a fractional number";
    }
}

JsonDocument read_json_file(const std::string& path) { return JsonDocument(read_file(path), path); }

} // namespace passplan
