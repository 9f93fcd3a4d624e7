// The applications' memory policy at start-up (linked into polyDual and checkPolyMesh only:
// not into the library, the unit tests or the fuzzers, whose sanitizers check the stock
// allocator). See startUp.hpp.
//
// Big flat arrays (faces, addressing, geometry: tens to hundreds of MB) are first touched
// right after allocation, and with 4 KB pages each touch is a page fault: profiling a large
// run showed much of the CPU time in the kernel's fault path and page zeroing.
// Allocations of 4 MB and more are therefore advised into transparent huge pages (2 MB),
// which cuts those faults by orders of magnitude (bench/MEASUREMENTS.md); the machine's THP mode is
// "madvise", so nothing else uses them. The replacement operator new keeps malloc/free semantics
// (operator delete is the default one, which calls free). Sanitizer builds keep the stock
// allocator, whose new/delete bookkeeping they check. Once the programs re-execute with glibc's
// huge-page tunable (applyRuntimeSettings, below), glibc advises the whole heap itself; the
// advice here remains for runs without it.
//
// glibc's mmap threshold is fixed at 16 MB: by default it rises to the size of the largest
// mmap'd block freed so far, after which blocks of tens of MB come from the heap and stay
// resident once freed (the stages free and allocate arrays of many sizes). Blocks below the
// threshold come from the heap and are reused there without the kernel zeroing fresh pages
// again; blocks above it are mapped and unmapped. 16 MB was the best balance of time and peak
// memory among the thresholds tried (bench/MEASUREMENTS.md).
#include "common/startUp.hpp"

#include "core/Threads.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <malloc.h>
#include <new>
#include <omp.h>
#include <string>
#include <sys/mman.h>
#include <unistd.h>

// Sanitizer builds keep the stock allocator and do not re-execute: GCC defines
// __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__, clang answers __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PD_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define PD_SANITIZED 1
#endif
#endif

namespace pd
{

namespace
{
const bool fixedMmapThreshold = [] { return mallopt(M_MMAP_THRESHOLD, 16 << 20) == 1; }();
} // namespace

namespace
{

// A regular file of at least this many bytes among the arguments, or a case or polyMesh
// directory whose faces file is (the input of polyDual or checkPolyMesh).
[[maybe_unused]] bool namesInputOf(char** argv, std::uintmax_t bytes)
{
    std::error_code ignored;
    for (char** a = argv + 1; *a; ++a)
    {
        const std::filesystem::path path(*a);
        for (const std::filesystem::path& candidate :
             {path, path / "faces", path / "faces.gz", path / "constant/polyMesh/faces",
              path / "constant/polyMesh/faces.gz"})
            if (std::filesystem::is_regular_file(candidate, ignored) &&
                std::filesystem::file_size(candidate, ignored) >= bytes)
                return true;
    }
    return false;
}

// Returns false for a tiny input (run as it started), true otherwise.
bool reexecWithRuntimeSettings(char** argv)
{
#ifndef PD_SANITIZED
    // A second start costs about 2 ms, most of a 300-tet part's run, and below this size
    // (about 2000 tets of .msh) neither setting does anything: the run takes one thread.
    constexpr std::uintmax_t tinyInputBytes = 128 << 10;
    if (!namesInputOf(argv, tinyInputBytes)) return false;
    bool changed = false;
    // glibc's huge-page tunable, appended to the user's other tunables.
    const char* given = std::getenv("GLIBC_TUNABLES");
    const std::string tunables = given ? given : "";
    if (!given || !std::strstr(given, "glibc.malloc.hugetlb"))
    {
        const std::string value =
            (tunables.empty() ? "" : tunables + ":") + "glibc.malloc.hugetlb=1";
        changed |= setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0;
    }
    // Passive waits, unless the user chose a policy or libgomp's spin count.
    const bool waitPolicy = !std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT") &&
                            setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0;
    changed |= waitPolicy;
    if (!changed) return true; // all set (or the exec happened)
    execv("/proc/self/exe", argv);
    // Still here: the exec failed; restore the environment and go on.
    if (given)
        setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
    else
        unsetenv("GLIBC_TUNABLES");
    if (waitPolicy) unsetenv("OMP_WAIT_POLICY");
#else
    (void)argv;
#endif
    return true;
}

} // namespace

void applyRuntimeSettings(char** argv)
{
    const bool tinyInput = !reexecWithRuntimeSettings(argv);
    capThreadsToUsableCores();
    if (tinyInput && !std::getenv("OMP_NUM_THREADS")) omp_set_num_threads(1);
}

} // namespace pd

#ifndef PD_SANITIZED
void* operator new(std::size_t size)
{
    void* p = std::malloc(size == 0 ? 1 : size);
    if (!p) throw std::bad_alloc();
    constexpr std::uintptr_t hugePage = std::uintptr_t{1} << 21;
    if (size >= 2 * hugePage)
    {
        const auto begin = (reinterpret_cast<std::uintptr_t>(p) + hugePage - 1) & ~(hugePage - 1);
        const auto end = (reinterpret_cast<std::uintptr_t>(p) + size) & ~(hugePage - 1);
        if (end > begin)
            madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE); // advice only
    }
    return p;
}
#endif
