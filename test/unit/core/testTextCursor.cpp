#include "core/TextCursor.hpp"

#include <gtest/gtest.h>
#include <string>

using namespace pd;

TEST(TextCursor, refusesNonFiniteReals)
{
    const std::string text = "1.5 nan inf";
    TextCursor in("t.txt", text.data(), text.data() + text.size());
    EXPECT_EQ(in.real("x"), 1.5);
    EXPECT_THROW(in.real("y"), InputError);
}

TEST(TextCursor, countsAreCheckedAgainstTheBytesLeft)
{
    const std::string text = "3\n1 2 3\n";
    TextCursor in("t.txt", text.data(), text.data() + text.size());
    const long n = in.integer<long>("count");
    EXPECT_NO_THROW(in.checkCount(n, 2, "values")); // 7 bytes left, 2 each
    EXPECT_THROW(in.checkCount(4, 2, "values"), InputError);
    try
    {
        in.checkCount(1000000000000, 8, "nodes");
        FAIL();
    }
    catch (const InputError& e)
    {
        EXPECT_EQ(e.line(), 1);
        EXPECT_NE(std::string(e.what()).find("declares 1000000000000 nodes"), std::string::npos);
    }
}

TEST(TextCursor, emptyBufferIsSafe)
{
    TextCursor in("empty.txt", nullptr, nullptr);
    EXPECT_TRUE(in.atEnd());
    in.skipSpaceAndComments();
    EXPECT_EQ(in.token(), "");
    EXPECT_THROW(in.checkCount(1, 1, "items"), InputError);
}
