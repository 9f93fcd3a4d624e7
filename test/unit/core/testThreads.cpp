#include "core/Threads.hpp"

#include <gtest/gtest.h>
#include <sched.h>

using namespace pd;

// A cgroup CPU quota in whole cores, rounded down and at least one; no limit is 0.
TEST(Threads, coresOfQuota)
{
    EXPECT_EQ(coresOfQuota(-1, 100000), 0); // v1: no limit
    EXPECT_EQ(coresOfQuota(200000, 100000), 2);
    EXPECT_EQ(coresOfQuota(150000, 100000), 1);
    EXPECT_EQ(coresOfQuota(50000, 100000), 1);
    EXPECT_EQ(coresOfQuota(400000, 0), 0);
}

TEST(Threads, coresOfCpuMax)
{
    EXPECT_EQ(coresOfCpuMax("max 100000"), 0);
    EXPECT_EQ(coresOfCpuMax("max"), 0);
    EXPECT_EQ(coresOfCpuMax(""), 0);
    EXPECT_EQ(coresOfCpuMax("300000 100000"), 3);
    EXPECT_EQ(coresOfCpuMax("250000 100000\n"), 2);
    EXPECT_EQ(coresOfCpuMax("10000 100000"), 1);
    EXPECT_EQ(coresOfCpuMax("12x 100000"), 0);
}

// The usable cores never exceed the affinity mask, nor the quota when there is one.
TEST(Threads, usableCoresWithinAffinityAndQuota)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
    const int cores = usableCores();
    EXPECT_GE(cores, 1);
    EXPECT_LE(cores, CPU_COUNT(&set));
    if (const int quota = cgroupQuotaCores(); quota > 0) EXPECT_LE(cores, quota);
}

TEST(Threads, grain)
{
    EXPECT_FALSE(worthThreads(0));
    EXPECT_FALSE(worthThreads(parallelGrain - 1));
    EXPECT_TRUE(worthThreads(parallelGrain));
}
