// utf8_character_length against RFC 3629's definition, written out independently: decode
// by the lead byte's bit pattern, then refuse overlong forms, surrogates and code points past
// U+10FFFF. Every sequence of up to three bytes is checked, and four-byte ones over every
// lead, second and third byte.

#include "support/utf8.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace passplan {
namespace {

std::size_t reference_length(const std::string& bytes) {
    const unsigned lead = static_cast<unsigned char>(bytes[0]);
    std::size_t length = 0;
    unsigned code = 0;
    if ((lead & 0x80) == 0) return 1;
    if ((lead & 0xE0) == 0xC0) length = 2, code = lead & 0x1F;
    else if ((lead & 0xF0) == 0xE0) length = 3, code = lead & 0x0F;
    else if ((lead & 0xF8) == 0xF0) length = 4, code = lead & 0x07;
    else return 0;
    if (bytes.size() < length) return 0;
    for (std::size_t k = 1; k < length; ++k) {
        const unsigned byte = static_cast<unsigned char>(bytes[k]);
        if ((byte & 0xC0) != 0x80) return 0;
        code = code << 6 | (byte & 0x3F);
    }
    static constexpr std::array<unsigned, 5> smallest = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) return 0;
    return length;
}

TEST(Utf8, EverySequenceOfUpToThreeBytes) {
    std::size_t mismatches = 0;
    for (unsigned a = 0; a < 256; ++a) {
        const std::string one(1, char(a));
        mismatches += utf8_character_length(one, 0) != reference_length(one);
        for (unsigned b = 0; b < 256; ++b) {
            const std::string two{char(a), char(b)};
            mismatches += utf8_character_length(two, 0) != reference_length(two);
            for (unsigned c = 0; c < 256; ++c) {
                const std::string three{char(a), char(b), char(c)};
                mismatches += utf8_character_length(three, 0) != reference_length(three);
            }
        }
    }
    EXPECT_EQ(mismatches, 0u);
}

TEST(Utf8, FourByteSequences) {
    std::size_t mismatches = 0, valid = 0;
    for (unsigned a = 0xF0; a < 0x100; ++a)
        for (unsigned b = 0; b < 256; ++b)
            for (unsigned c = 0x70; c < 0xD0; ++c)
                for (unsigned d : {0x00u, 0x7Fu, 0x80u, 0x9Au, 0xBFu, 0xC0u, 0xFFu}) {
                    const std::string four{char(a), char(b), char(c), char(d)};
                    const std::size_t length = utf8_character_length(four, 0);
                    mismatches += length != reference_length(four);
                    valid += length == 4;
                }
    EXPECT_EQ(mismatches, 0u);
    // U+10000..U+10FFFF is 256 valid (lead, second byte) pairs × 64 × 64; the loop meets
    // every third byte and 3 of the 64 last ones.
    EXPECT_EQ(valid, 256u * 64 * 3);
}

TEST(Utf8, TheEndOfTheTextCutsASequence) {
    EXPECT_EQ(utf8_character_length("", 0), 0u);
    EXPECT_EQ(utf8_character_length("a\xc3", 1), 0u);
    EXPECT_EQ(utf8_character_length("a\xc3\xa9", 1), 2u);
}

} // namespace
} // namespace passplan
