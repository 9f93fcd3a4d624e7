// Memory: the peak resident size for the summaries (declared in core/Stopwatch.hpp). The
// allocation policy (huge pages, mmap threshold) is the applications' (applications/common).
#include "core/Stopwatch.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sys/resource.h>

namespace pd
{

std::size_t peakResidentBytes()
{
    // The high-water mark of this program's own memory (VmHWM). getrusage's ru_maxrss is not:
    // Linux carries it across exec, so a polyDual started from a large process (a Python
    // script with numpy) reported that process's size as its peak.
    if (std::FILE* status = std::fopen("/proc/self/status", "r"))
    {
        char line[256];
        long kilobytes = -1;
        while (kilobytes < 0 && std::fgets(line, sizeof line, status))
            if (std::strncmp(line, "VmHWM:", 6) == 0)
                kilobytes = std::strtol(line + 6, nullptr, 10);
        std::fclose(status);
        if (kilobytes >= 0) return static_cast<std::size_t>(kilobytes) * 1024;
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

} // namespace pd
