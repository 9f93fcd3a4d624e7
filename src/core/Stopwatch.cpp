#include "core/Stopwatch.hpp"

#include <cstdio>
#include <unistd.h>

#include <fmt/core.h>

namespace pd
{

void StageTimer::start(const std::string& name)
{
    if (running_) stop();
    current_ = name;
    running_ = true;
    begin_ = clock::now();
    if (verbose_ && isatty(STDOUT_FILENO))
    {
        fmt::print("  {} ...\r", name);
        std::fflush(stdout);
    }
}

void StageTimer::stop()
{
    if (!running_) return;
    const double s = std::chrono::duration<double>(clock::now() - begin_).count();
    stages_.push_back({current_, s});
    running_ = false;
    // Peak memory so far: shows which stage sets the process's peak.
    if (verbose_)
        fmt::print("  {:<28s} {:8.3f} s   peak {:6.0f} MB\n", current_, s,
                   peakResidentBytes() / 1048576.0);
}

double StageTimer::total() const
{
    double t = 0;
    for (const auto& s : stages_) t += s.seconds;
    return t;
}

} // namespace pd
