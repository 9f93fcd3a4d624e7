// Thread count from the cores the process may use: affinity and cgroup CPU quota. See
// Threads.hpp.
#include "core/Threads.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <omp.h>
#include <sched.h>
#include <sstream>
#include <vector>

namespace pd
{

int coresOfQuota(long long quota, long long period)
{
    if (quota <= 0 || period <= 0) return 0;
    return static_cast<int>(std::max<long long>(1, quota / period));
}

int coresOfCpuMax(const std::string& text)
{
    std::istringstream in(text);
    std::string quota;
    long long period = 0;
    if (!(in >> quota >> period) || quota == "max") return 0;
    char* end = nullptr;
    const long long q = std::strtoll(quota.c_str(), &end, 10);
    if (end == quota.c_str() || *end != '\0') return 0;
    return coresOfQuota(q, period);
}

namespace
{

// The first line of a file, empty if it cannot be read.
std::string firstLine(const std::string& path)
{
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line;
}

struct CgroupMount
{
    std::string root, point; // the mount's root inside the hierarchy, and where it is mounted
};

// The cgroup v2 mount (version 2) or the v1 mount holding the cpu controller (version 1).
bool findCgroupMount(const std::string& root, int version, CgroupMount& mount)
{
    std::ifstream in(root + "/proc/self/mountinfo");
    std::string line;
    while (std::getline(in, line))
    {
        // id parent major:minor root mount-point options [optional...] - fstype source super
        std::istringstream words(line);
        std::string id, parent, device, mountRoot, point, options, word;
        if (!(words >> id >> parent >> device >> mountRoot >> point >> options)) continue;
        while (words >> word && word != "-") continue;
        std::string type, source, super;
        if (!(words >> type >> source >> super)) continue;
        bool match = version == 2 ? type == "cgroup2" : false;
        if (version == 1 && type == "cgroup")
        {
            std::istringstream controllers(super);
            std::string c;
            while (std::getline(controllers, c, ','))
                if (c == "cpu") match = true;
        }
        if (match)
        {
            mount = {mountRoot, point};
            return true;
        }
    }
    return false;
}

// This process's cgroup path in the v2 hierarchy (version 2) or the v1 cpu one (version 1).
bool findCgroupPath(const std::string& root, int version, std::string& path)
{
    std::ifstream in(root + "/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line))
    {
        // hierarchy-id:controllers:path
        const auto a = line.find(':');
        const auto b = a == std::string::npos ? a : line.find(':', a + 1);
        if (b == std::string::npos) continue;
        const std::string controllers = line.substr(a + 1, b - a - 1);
        bool match = version == 2 ? line.compare(0, a, "0") == 0 && controllers.empty() : false;
        if (version == 1)
        {
            std::istringstream names(controllers);
            std::string c;
            while (std::getline(names, c, ','))
                if (c == "cpu") match = true;
        }
        if (match)
        {
            path = line.substr(b + 1);
            return true;
        }
    }
    return false;
}

// The directories of the process's cgroup and of its ancestors up to the mount point.
std::vector<std::string> cgroupDirectories(const std::string& root, int version)
{
    CgroupMount mount;
    std::string path;
    if (!findCgroupMount(root, version, mount) || !findCgroupPath(root, version, path)) return {};
    mount.point = root + mount.point;
    // A mount of a sub-tree (a container's): the path is relative to its root.
    if (mount.root != "/" && path.compare(0, mount.root.size(), mount.root) == 0)
        path.erase(0, mount.root.size());
    else if (mount.root != "/")
        path.clear(); // a path outside the mount: only the mount's own limits are known
    std::vector<std::string> dirs;
    while (true)
    {
        while (path.size() > 1 && path.back() == '/') path.pop_back();
        dirs.push_back(mount.point + (path == "/" ? "" : path));
        const auto slash = path.rfind('/');
        if (path.empty() || path == "/" || slash == std::string::npos) break;
        path.erase(slash == 0 ? 1 : slash);
    }
    return dirs;
}

// The smaller of two core counts where 0 means no limit.
int tighter(int a, int b)
{
    return a == 0 ? b : b == 0 ? a : std::min(a, b);
}

} // namespace

int cgroupQuotaCores(const std::string& root)
{
    int cores = 0;
    for (const std::string& dir : cgroupDirectories(root, 2))
        cores = tighter(cores, coresOfCpuMax(firstLine(dir + "/cpu.max")));
    for (const std::string& dir : cgroupDirectories(root, 1))
    {
        const std::string quota = firstLine(dir + "/cpu.cfs_quota_us");
        const std::string period = firstLine(dir + "/cpu.cfs_period_us");
        if (!quota.empty() && !period.empty())
            cores =
                tighter(cores, coresOfQuota(std::atoll(quota.c_str()), std::atoll(period.c_str())));
    }
    return cores;
}

int usableCores()
{
    int cores = 0;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
    if (cores <= 0) cores = omp_get_num_procs();
    return std::max(1, tighter(cores, cgroupQuotaCores()));
}

int capThreadsToUsableCores()
{
    const char* given = std::getenv("OMP_NUM_THREADS");
    if (!given || !*given) omp_set_num_threads(usableCores());
    return omp_get_max_threads();
}

} // namespace pd
