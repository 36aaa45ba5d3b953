// is_identifier: [A-Za-z_][A-Za-z0-9_]*, in ASCII, checked over every byte.

#include "support/identifier.hpp"

#include <gtest/gtest.h>

#include <string>

namespace passplan {
namespace {

TEST(Identifier, EveryByteIsClassifiedAsAsciiWords) {
    int accepted = 0;
    for (int c = 0; c < 256; ++c) {
        const char byte = char(c);
        const bool expected = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
        EXPECT_EQ(is_identifier_character(byte), expected) << c;
        accepted += is_identifier_character(byte) ? 1 : 0;
    }
    EXPECT_EQ(accepted, 63);
}

TEST(Identifier, NamesStartWithALetterOrUnderscore) {
    EXPECT_TRUE(is_identifier("A"));
    EXPECT_TRUE(is_identifier("_t0"));
    EXPECT_TRUE(is_identifier("lightmap_2"));
    EXPECT_FALSE(is_identifier(""));
    EXPECT_FALSE(is_identifier("2x"));
    EXPECT_FALSE(is_identifier("a-b"));
    EXPECT_FALSE(is_identifier("a b"));
    EXPECT_FALSE(is_identifier(std::string("a\0b", 3)));
    EXPECT_FALSE(is_identifier("\xc3\xa9t\xc3\xa9")); // UTF-8 letters are not ASCII words
}

} // namespace
} // namespace passplan
