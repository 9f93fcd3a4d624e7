#pragma once
// Stage timing and peak memory for the tools' stage lines and summaries.
#include <chrono>
#include <string>
#include <vector>

namespace pd
{

// Peak resident set size of this program in bytes (VmHWM: not counting the process it was
// started from, as getrusage would).
std::size_t peakResidentBytes();

// Records named stages with their wall time; prints a "stage ... done" line as each ends
// when `verbose` is set.
class StageTimer
{
  public:
    explicit StageTimer(bool verbose = true) : verbose_(verbose) {}
    void start(const std::string& name);
    void stop();
    double total() const;
    struct Stage
    {
        std::string name;
        double seconds;
    };
    const std::vector<Stage>& stages() const { return stages_; }

  private:
    using clock = std::chrono::steady_clock;
    bool verbose_;
    bool running_ = false;
    std::string current_;
    clock::time_point begin_;
    std::vector<Stage> stages_;
};

} // namespace pd
