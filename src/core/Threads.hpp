#pragma once
// Threads that never make a run slower than one thread (issue 22). Three rules, besides the
// passive waits the applications ask OpenMP for at start-up (common/startUp.hpp):
//  - no parallel region for a loop below a grain size: `#pragma omp parallel for if
//    (pd::worthThreads(n))`, where a region's start and barrier cost more than the loop;
//  - no more threads than the cores the process may use: its affinity mask and its cgroup's
//    CPU quota (capThreadsToUsableCores, at start-up; an explicit OMP_NUM_THREADS wins);
//  - the dual of a small mesh on one thread (dual/buildPartitionedDual.cpp, ThreadsForCells).
// None of them changes the output: it is byte-identical for any thread count.
#include <cstdint>
#include <string>

namespace pd
{

// Loops of fewer items than this run on the calling thread: starting and joining a parallel
// region costs thousands of the lightest loop items, and more on a busy machine; from this
// many items on even the lightest loops win their region back (bench/region_cost.cpp, figures
// in bench/MEASUREMENTS.md).
inline constexpr std::int64_t parallelGrain = 16384;
inline bool worthThreads(std::int64_t nItems)
{
    return nItems >= parallelGrain;
}

// The CPUs a cgroup CPU quota allows: quota / period rounded down (a thread count the quota
// runs at full speed), at least 1; 0 when there is no limit (quota < 0) or the figures are not
// usable. cgroup v2 writes "max 100000" or "150000 100000" into cpu.max (coresOfCpuMax); v1
// writes cpu.cfs_quota_us (-1: no limit) and cpu.cfs_period_us.
int coresOfQuota(long long quota, long long period);
int coresOfCpuMax(const std::string& text);

// The CPU quota of the cgroup this process runs in, as coresOfQuota: the smallest along its
// cgroup's path (v2 cpu.max, else v1 cpu.cfs_quota_us), found through /proc/self/cgroup and
// /proc/self/mountinfo; 0 when there is none or it cannot be read. `root` is prefixed to every
// path read (a fake tree for the unit test; "" for the real one).
int cgroupQuotaCores(const std::string& root = "");

// The cores this process may use: the CPUs in its affinity mask, capped by its cgroup's CPU
// quota; at least 1.
int usableCores();

// Sets OpenMP's thread count to usableCores() unless OMP_NUM_THREADS is set (the user's
// choice wins, even above the cores); returns the threads a parallel region now gets.
int capThreadsToUsableCores();

} // namespace pd
