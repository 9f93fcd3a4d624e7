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
// huge-page tunable (reexecWithRuntimeSettings, below), glibc advises the whole heap itself; the
// advice here remains for runs without it.
//
// glibc's mmap threshold is fixed at 16 MB: by default it rises to the size of the largest
// mmap'd block freed so far, after which blocks of tens of MB come from the heap and stay
// resident once freed (the stages free and allocate arrays of many sizes). Blocks below the
// threshold come from the heap and are reused there without the kernel zeroing fresh pages
// again; blocks above it are mapped and unmapped. 16 MB was the best balance of time and peak
// memory among the thresholds tried (bench/MEASUREMENTS.md).
#include "common/startUp.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <malloc.h>
#include <new>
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

// OpenMP's wait policy, set before libgomp reads its environment. glibc runs an executable's
// .preinit_array before the constructors of any shared library (libgomp's reads OMP_* there),
// so no re-execution is needed for it.
void passiveWaitsUnlessChosen(int, char**, char**)
{
#ifndef PD_SANITIZED
    if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT"))
        setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
#endif
}

[[gnu::section(".preinit_array"),
  gnu::used]] void (*const setPassiveWaits)(int, char**, char**) = &passiveWaitsUnlessChosen;

// A regular file of at least this many bytes among the arguments, or a case whose polyMesh
// faces file is (the input of polyDual or checkPolyMesh).
bool namesBigInput(char** argv, std::uintmax_t bytes)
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

} // namespace

void reexecWithRuntimeSettings(char** argv)
{
#ifndef PD_SANITIZED
    // The huge-page heap saves a few ms from about 20k tets on (5 ms of 105 at 40k tets, 2 MB
    // of .msh); the re-execution costs about 2 ms of loading the program twice, which was most
    // of a 300-tet part's time. So small inputs run as they start.
    constexpr std::uintmax_t bigInputBytes = 1 << 20;
    const char* given = std::getenv("GLIBC_TUNABLES");
    if ((given && std::strstr(given, "glibc.malloc.hugetlb")) ||
        !namesBigInput(argv, bigInputBytes))
        return;
    // glibc's huge-page tunable, appended to the user's other tunables.
    const std::string tunables = given ? given : "";
    const std::string value = (tunables.empty() ? "" : tunables + ":") + "glibc.malloc.hugetlb=1";
    if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
    execv("/proc/self/exe", argv);
    // Still here: the exec failed; restore the environment and go on.
    if (given)
        setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
    else
        unsetenv("GLIBC_TUNABLES");
#else
    (void)argv;
#endif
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
