#include "core/Profile.hpp"

#include "core/Stopwatch.hpp"

#include <cstdio>
#include <cstdlib>
#include <sys/resource.h>

namespace pd
{

namespace
{
int depth = 0; // scopes are opened on the main thread only

double cpuSeconds()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
} // namespace

bool profilingEnabled()
{
    static const bool enabled = std::getenv("POLYDUAL_PROFILE") != nullptr;
    return enabled;
}

ProfileScope::ProfileScope(const char* name) : name_(name)
{
    if (!profilingEnabled()) return;
    ++depth;
    begin_ = std::chrono::steady_clock::now();
    cpuBegin_ = cpuSeconds();
}

ProfileScope::~ProfileScope()
{
    if (!profilingEnabled()) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
    --depth;
    std::fprintf(stderr, "  [profile] %*s%-32s %8.3f s  cpu %7.3f s  peak %6.0f MB\n", 2 * depth,
                 "", name_, s, cpuSeconds() - cpuBegin_,
                 static_cast<double>(peakResidentBytes()) / 1048576.0);
}

} // namespace pd
