// applications/common/startUp.cpp's replacement operator new and delete, linked here as into
// the applications: blocks of 16 MB and more come from its own mappings, 64 bytes past a 2 MB
// boundary; smaller ones from malloc; delete tells them apart.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PD_TEST_SANITIZED 1
#endif

namespace
{

constexpr std::size_t megabyte = std::size_t{1} << 20;
constexpr std::uintptr_t hugePage = std::uintptr_t{1} << 21;

[[maybe_unused]] std::uintptr_t offsetInHugePage(const void* p)
{
    return reinterpret_cast<std::uintptr_t>(p) & (hugePage - 1);
}

// The kB of this process's mappings that hold `p` in smaps' AnonHugePages (0 when none).
[[maybe_unused]] long anonHugeKilobytesAt(const void* p)
{
    std::ifstream smaps("/proc/self/smaps");
    const auto at = reinterpret_cast<std::uintptr_t>(p);
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line))
    {
        std::uintptr_t begin = 0, end = 0;
        if (std::sscanf(line.c_str(), "%lx-%lx ", &begin, &end) == 2) // a mapping's first line
            inside = begin <= at && at < end;
        else if (inside && line.rfind("AnonHugePages:", 0) == 0)
            return std::stol(line.substr(14));
    }
    return 0;
}

} // namespace

TEST(operatorNew, bigBlocksAreMappedAtAHugePageBoundary)
{
#ifdef PD_TEST_SANITIZED
    GTEST_SKIP() << "sanitizer builds keep the stock allocator";
#else
    for (std::size_t size : {16 * megabyte, 16 * megabyte + 1, 37 * megabyte + 12345})
    {
        auto* p = static_cast<unsigned char*>(::operator new(size));
        EXPECT_EQ(offsetInHugePage(p), 64u) << size;
        std::memset(p, 0xab, size); // all of it is writable
        EXPECT_EQ(p[size - 1], 0xab);
        ::operator delete(p, size);
    }
#endif
}

TEST(operatorNew, smallBlocksComeFromMallocAndAllFreeAlike)
{
    // Small, medium and big blocks, freed in another order, by sized and unsized delete.
    std::vector<std::pair<void*, std::size_t>> blocks;
    for (std::size_t size : {std::size_t{1}, std::size_t{64}, 3 * megabyte, 20 * megabyte,
                             std::size_t{0}, 15 * megabyte, 40 * megabyte})
    {
        void* p = ::operator new(size);
        ASSERT_NE(p, nullptr);
        std::memset(p, 1, size);
        blocks.emplace_back(p, size);
    }
#ifndef PD_TEST_SANITIZED
    EXPECT_NE(offsetInHugePage(blocks[2].first), 64u); // 3 MB: malloc's
    EXPECT_EQ(offsetInHugePage(blocks[3].first), 64u); // 20 MB: mapped
#endif
    for (std::size_t i = 0; i < blocks.size(); i += 2)
        ::operator delete(blocks[i].first, blocks[i].second);
    for (std::size_t i = 1; i < blocks.size(); i += 2) ::operator delete(blocks[i].first);
}

TEST(operatorNew, containersGrowShrinkAndMoveAcrossTheThreshold)
{
    std::vector<double> values;
    for (int i = 0; i < 5'000'000; ++i) values.push_back(i); // 40 MB, through every size
    EXPECT_EQ(values[4'999'999], 4'999'999.0);
    std::vector<double> moved = std::move(values);
    moved.resize(1000);
    moved.shrink_to_fit(); // a big block freed, a small one taken
    EXPECT_EQ(moved[999], 999.0);
    auto array = std::make_unique<int[]>(8 * megabyte); // 32 MB through new[] and delete[]
    array[8 * megabyte - 1] = 7;
    EXPECT_EQ(array[8 * megabyte - 1], 7);
    void* nothrow = ::operator new(24 * megabyte, std::nothrow);
    ASSERT_NE(nothrow, nullptr);
    ::operator delete(nothrow, std::nothrow);
}

TEST(operatorNew, bigBlocksAreInHugePages)
{
#ifdef PD_TEST_SANITIZED
    GTEST_SKIP() << "sanitizer builds keep the stock allocator";
#else
    std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string setting;
    std::getline(mode, setting);
    if (setting.find("[never]") != std::string::npos) GTEST_SKIP() << "THP off: " << setting;
    const std::size_t size = 32 * megabyte;
    auto* p = static_cast<char*>(::operator new(size));
    std::memset(p, 1, size);
    // Whole 2 MB pages from the block's first byte to its last (the advice may be refused
    // under memory pressure: then at least most of it).
    EXPECT_GE(anonHugeKilobytesAt(p), static_cast<long>(size / 1024 / 2));
    ::operator delete(p, size);
#endif
}
