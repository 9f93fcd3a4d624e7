#pragma once
// Sub-stage timers for profiling: with POLYDUAL_PROFILE set in the environment, each scope
// prints its name, wall time and process CPU time (cpu/wall near the core count = parallel,
// near 1 = serial) to stderr when it ends (nested scopes indented). Costs one
// branch per scope otherwise; meant for the few dozen big passes, not for inner loops.
#include <chrono>

namespace pd
{

bool profilingEnabled();

class ProfileScope
{
  public:
    explicit ProfileScope(const char* name);
    ~ProfileScope();
    ProfileScope(const ProfileScope&) = delete;
    ProfileScope& operator=(const ProfileScope&) = delete;

  private:
    const char* name_;
    std::chrono::steady_clock::time_point begin_;
    double cpuBegin_ = 0;
};

} // namespace pd

#define PD_PROFILE_CONCAT2(a, b) a##b
#define PD_PROFILE_CONCAT(a, b) PD_PROFILE_CONCAT2(a, b)
#define PD_PROFILE(name) const ::pd::ProfileScope PD_PROFILE_CONCAT(pdProfileScope, __LINE__)(name)
