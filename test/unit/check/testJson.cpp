// checkPolyMesh -json's string escaping: every character RFC 8259 requires escaped is escaped,
// valid UTF-8 passes through, bytes that are not UTF-8 become U+FFFD (JSON text is UTF-8).
#include "check/meshCheckReport.hpp"

#include <gtest/gtest.h>

using pd::check::jsonString;

TEST(JsonString, PlainNamesAreQuotedAsTheyAre)
{
    EXPECT_EQ(jsonString("inlet"), "\"inlet\"");
    EXPECT_EQ(jsonString(""), "\"\"");
    EXPECT_EQ(jsonString("a/b {c} [d]"), "\"a/b {c} [d]\"");
}

TEST(JsonString, QuotesBackslashesAndControlCharactersAreEscaped)
{
    EXPECT_EQ(jsonString("a\"b"), "\"a\\\"b\"");
    EXPECT_EQ(jsonString("a\\b"), "\"a\\\\b\"");
    EXPECT_EQ(jsonString("a\nb\tc"), "\"a\\nb\\tc\"");
    EXPECT_EQ(jsonString(std::string("a\0b", 3)), "\"a\\u0000b\"");
    EXPECT_EQ(jsonString("\x01\x1b\x1f\r\b\f"), "\"\\u0001\\u001b\\u001f\\u000d\\u0008\\u000c\"");
    EXPECT_EQ(jsonString("\x7f"), "\"\x7f\""); // DEL needs no escape
    for (int c = 0; c < 0x20; ++c)
    {
        const std::string out = jsonString(std::string(1, static_cast<char>(c)));
        for (char k : out) EXPECT_GE(static_cast<unsigned char>(k), 0x20) << "character " << c;
    }
}

TEST(JsonString, Utf8PassesAndOtherBytesBecomeTheReplacementCharacter)
{
    EXPECT_EQ(jsonString("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
              "\"\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
    EXPECT_EQ(jsonString("a\xff"
                         "b"),
              "\"a\\ufffdb\"");                                         // never a UTF-8 byte
    EXPECT_EQ(jsonString("a\xc3"), "\"a\\ufffd\"");                     // cut short
    EXPECT_EQ(jsonString("\xc0\xaf"), "\"\\ufffd\\ufffd\"");            // overlong '/'
    EXPECT_EQ(jsonString("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\""); // a surrogate
    EXPECT_EQ(jsonString("\x80"), "\"\\ufffd\"");                       // stray continuation byte
}
