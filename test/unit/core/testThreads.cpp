#include "core/Threads.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sched.h>
#include <string>
#include <unistd.h>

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
    if (const int quota = cgroupQuotaCores(); quota > 0)
    {
        EXPECT_LE(cores, quota);
    }
}

TEST(Threads, grain)
{
    EXPECT_FALSE(worthThreads(0));
    EXPECT_FALSE(worthThreads(parallelGrain - 1));
    EXPECT_TRUE(worthThreads(parallelGrain));
}

namespace
{

void writeFile(const std::filesystem::path& path, const std::string& text)
{
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
}

// A fake /proc and /sys under a temporary directory (cgroupQuotaCores reads it through its
// root argument).
struct FakeRoot
{
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                ("pd_threads_" + std::to_string(::getpid()) + "_" +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
    FakeRoot() { std::filesystem::remove_all(dir); }
    ~FakeRoot() { std::filesystem::remove_all(dir); }
    std::string root() const { return dir.string(); }
};

} // namespace

// cgroup v2: the tightest cpu.max along the process's cgroup and its ancestors.
TEST(Threads, cgroupV2QuotaAlongThePath)
{
    FakeRoot fake;
    writeFile(fake.dir / "proc/self/cgroup", "0::/jobs/job7\n");
    writeFile(fake.dir / "proc/self/mountinfo",
              "22 1 0:21 / /proc rw,nosuid - proc proc rw\n"
              "30 22 0:26 / /sys/fs/cgroup rw,nosuid shared:4 - cgroup2 cgroup2 rw,nsdelegate\n");
    EXPECT_EQ(cgroupQuotaCores(fake.root()), 0); // no cpu.max files: no limit
    writeFile(fake.dir / "sys/fs/cgroup/jobs/job7/cpu.max", "max 100000\n");
    writeFile(fake.dir / "sys/fs/cgroup/jobs/cpu.max", "300000 100000\n");
    EXPECT_EQ(cgroupQuotaCores(fake.root()), 3);
    writeFile(fake.dir / "sys/fs/cgroup/jobs/job7/cpu.max", "150000 100000\n");
    EXPECT_EQ(cgroupQuotaCores(fake.root()), 1);
}

// A container's view: the cgroup2 mount's root is the container's own cgroup.
TEST(Threads, cgroupV2InAContainer)
{
    FakeRoot fake;
    writeFile(fake.dir / "proc/self/cgroup", "0::/\n");
    writeFile(fake.dir / "proc/self/mountinfo",
              "30 22 0:26 /docker/abc /sys/fs/cgroup ro,nosuid - cgroup2 cgroup2 rw\n");
    writeFile(fake.dir / "sys/fs/cgroup/cpu.max", "200000 100000\n");
    EXPECT_EQ(cgroupQuotaCores(fake.root()), 2);
}

// cgroup v1: cpu.cfs_quota_us / cpu.cfs_period_us of the hierarchy holding the cpu controller.
TEST(Threads, cgroupV1Quota)
{
    FakeRoot fake;
    writeFile(fake.dir / "proc/self/cgroup", "4:memory:/x\n3:cpu,cpuacct:/batch\n0::/\n");
    writeFile(fake.dir / "proc/self/mountinfo",
              "31 25 0:27 / /sys/fs/cgroup/cpu,cpuacct rw - cgroup cgroup rw,cpu,cpuacct\n"
              "32 25 0:28 / /sys/fs/cgroup/memory rw - cgroup cgroup rw,memory\n");
    writeFile(fake.dir / "sys/fs/cgroup/cpu,cpuacct/cpu.cfs_quota_us", "-1\n");
    writeFile(fake.dir / "sys/fs/cgroup/cpu,cpuacct/cpu.cfs_period_us", "100000\n");
    EXPECT_EQ(cgroupQuotaCores(fake.root()), 0);
    writeFile(fake.dir / "sys/fs/cgroup/cpu,cpuacct/batch/cpu.cfs_quota_us", "100000\n");
    writeFile(fake.dir / "sys/fs/cgroup/cpu,cpuacct/batch/cpu.cfs_period_us", "100000\n");
    EXPECT_EQ(cgroupQuotaCores(fake.root()), 1);
}
