#include "io/TextCursor.hpp"

#include <cstdio>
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

// A regular file is mapped: the bytes are the file's; an empty file is an empty buffer.
TEST(TextCursor, fileBytesMapsRegularFiles)
{
    const std::string path = ::testing::TempDir() + "fileBytes.txt";
    const std::string content = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fwrite(content.data(), 1, content.size(), f);
        std::fclose(f);
    }
    FileBytes bytes = readFileBytes(path);
    ASSERT_EQ(bytes.size(), content.size());
    EXPECT_EQ(std::string(bytes.data(), bytes.size()), content);
    FileBytes moved = std::move(bytes);
    EXPECT_EQ(bytes.size(), 0u);
    EXPECT_EQ(std::string(moved.data(), moved.size()), content);
    std::fclose(std::fopen(path.c_str(), "wb"));
    EXPECT_EQ(readFileBytes(path).size(), 0u);
    EXPECT_THROW(readFileBytes(::testing::TempDir()), InputError);
    std::remove(path.c_str());
}
