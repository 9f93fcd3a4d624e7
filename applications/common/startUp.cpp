// The applications' memory policy at start-up (linked into polyDual and checkPolyMesh only:
// not into the library, the unit tests or the fuzzers, whose sanitizers check the stock
// allocator). See startUp.hpp.
//
// Big flat arrays (faces, addressing, geometry: tens to hundreds of MB) are first touched
// right after allocation, and with 4 KB pages each touch is a page fault: profiling a large
// run showed much of the CPU time in the kernel's fault path and page zeroing.
// Allocations of 4 MB and more are therefore advised into transparent huge pages (2 MB),
// which cuts those faults by orders of magnitude (bench/MEASUREMENTS.md); the machine's THP mode is
// "madvise", so nothing else uses them. Below 16 MB the replacement operator new is malloc and
// its delete free. Blocks of 16 MB and more are mapped by operator new itself, in 2 MB pages
// from a 2 MB boundary, and unmapped by its delete (mapBigBlock, below). Sanitizer builds
// keep the stock allocator, whose new/delete bookkeeping they check. Once the programs
// re-execute with glibc's huge-page tunable (applyRuntimeSettings, below), glibc advises the
// whole heap itself; the advice here remains for runs without it.
//
// glibc's mmap threshold is fixed at 16 MB: by default it rises to the size of the largest
// mmap'd block freed so far, after which blocks of tens of MB come from the heap and stay
// resident once freed (the stages free and allocate arrays of many sizes). Blocks below the
// threshold come from the heap and are reused there without the kernel zeroing fresh pages
// again; blocks above it are mapped and unmapped. 16 MB was the best balance of time and peak
// memory among the thresholds tried (bench/MEASUREMENTS.md).
//
// A 4 KB page fault is dear on this VM: about 9 us (2.2 ms a MB, the page-table update is a
// hypervisor call), against 0.05 ms a MB in 2 MB pages. The heap's padding and the big blocks'
// own mapping leave few 4 KB pages outside the program's start (bench/MEASUREMENTS.md, "4 KB
// faults").
#include "common/startUp.hpp"

#include "core/Threads.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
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
constexpr int mmapThresholdBytes = 16 << 20;
// The heap grows 4 MB beyond each request (glibc's default: 128 kB), through the tunable
// glibc.malloc.top_pad set for the re-execution (applyRuntimeSettings): glibc advises each
// growth into huge pages, but a 2 MB page that reaches past the heap's end cannot be one, and a
// growth of a few hundred kB leaves the heap's last 2 MB page like that: it then faults 4 KB
// at a time, and stays in 4 KB pages once the heap has grown past it (bench/MEASUREMENTS.md,
// "4 KB faults"). mallopt(M_TOP_PAD) here, after the runtime's first allocations, did not do
// the same (the 300k-tet file's element arrays still took 3.8 ms of faults, 0.4 ms with the
// tunable).
constexpr int heapTopPadBytes = 4 << 20;
const bool fixedMmapThreshold = [] { return mallopt(M_MMAP_THRESHOLD, mmapThresholdBytes) == 1; }();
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
    // glibc's huge-page and heap-padding tunables, appended to the user's other tunables
    // (one the user sets is left as it is).
    const char* given = std::getenv("GLIBC_TUNABLES");
    const std::string tunables = given ? given : "";
    std::string value = tunables;
    for (const std::string& tunable : {std::string("glibc.malloc.hugetlb=1"),
                                       "glibc.malloc.top_pad=" + std::to_string(heapTopPadBytes)})
        if (!std::strstr(tunables.c_str(), tunable.substr(0, tunable.find('=')).c_str()))
            value += (value.empty() ? "" : ":") + tunable;
    if (value != tunables) changed |= setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0;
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
namespace
{

constexpr std::uintptr_t hugePage = std::uintptr_t{1} << 21;
constexpr std::uintptr_t smallPage = 4096;

// Blocks of at least the mmap threshold are mapped here, not by glibc: at a 2 MB boundary and
// in 2 MB pages (but the last, see mapBigBlock), with a 64-byte header (so new's 16-byte alignment
// holds). glibc maps them at any 4 KB boundary, and the partly covered 2 MB pages at either end
// then fault 4 KB at a time: about 9 us a fault on this VM, 2.2 ms a MB (bench/MEASUREMENTS.md, "4
// KB faults").
constexpr std::size_t bigBlockBytes = pd::mmapThresholdBytes;
constexpr std::uintptr_t bigBlockHeaderBytes = 64;
constexpr std::uint64_t bigBlockMagic = 0x70644269674d6170; // "pdBigMap"

struct BigBlockHeader
{
    std::uint64_t magic;
    std::size_t mappedBytes;
    const void* self;
};

std::uintptr_t roundUpToHugePage(std::uintptr_t x)
{
    return (x + hugePage - 1) & ~(hugePage - 1);
}

void* mapBigBlock(std::size_t size)
{
    if (size > std::numeric_limits<std::size_t>::max() / 2) return nullptr;
    // The last 2 MB page, partly used, is a huge page when at least half of it is used, else
    // it is left to 4 KB pages (the kernel makes huge pages only of whole 2 MB ranges of the
    // mapping): at most 1 MB resident for nothing, or 256 faults of 4 KB, a block. Rounding
    // every block up cost the 2.2M-tet cube 12 MB at -orthogonalSweeps 1.
    const std::size_t needed = size + bigBlockHeaderBytes;
    const std::size_t tail = needed & (hugePage - 1);
    const std::size_t mapped = tail == 0 || tail >= hugePage / 2
                                   ? roundUpToHugePage(needed)
                                   : (needed + smallPage - 1) & ~(smallPage - 1);
    // One huge page more than needed, then the ends trimmed to a 2 MB boundary.
    void* raw = mmap(nullptr, mapped + hugePage, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) return nullptr;
    const auto rawBegin = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t begin = roundUpToHugePage(rawBegin);
    if (begin > rawBegin) munmap(raw, begin - rawBegin);
    const std::uintptr_t end = begin + mapped, rawEnd = rawBegin + mapped + hugePage;
    if (rawEnd > end) munmap(reinterpret_cast<void*>(end), rawEnd - end);
    void* block = reinterpret_cast<void*>(begin);
    madvise(block, mapped, MADV_HUGEPAGE); // advice only
    auto* header = static_cast<BigBlockHeader*>(block);
    *header = {bigBlockMagic, mapped, block};
    return reinterpret_cast<void*>(begin + bigBlockHeaderBytes);
}

// A block from mapBigBlock? glibc's pointers never sit 64 bytes past a 2 MB boundary with this
// header before them (its mapped chunks start 16 bytes into a page, and the 64 bytes before a
// heap chunk's pointer are heap memory holding no such self-reference).
const BigBlockHeader* bigBlockOf(void* p)
{
    const auto at = reinterpret_cast<std::uintptr_t>(p);
    if ((at & (hugePage - 1)) != bigBlockHeaderBytes) return nullptr;
    const auto* header = reinterpret_cast<const BigBlockHeader*>(at - bigBlockHeaderBytes);
    return header->magic == bigBlockMagic && header->self == header ? header : nullptr;
}

void release(void* p) noexcept
{
    if (const BigBlockHeader* header = bigBlockOf(p))
        munmap(const_cast<BigBlockHeader*>(header), header->mappedBytes);
    else
        std::free(p);
}

} // namespace

void* operator new(std::size_t size)
{
    if (size >= bigBlockBytes)
    {
        if (void* block = mapBigBlock(size)) return block;
        throw std::bad_alloc();
    }
    void* p = std::malloc(size == 0 ? 1 : size);
    if (!p) throw std::bad_alloc();
    if (size >= 2 * hugePage)
    {
        const auto begin = roundUpToHugePage(reinterpret_cast<std::uintptr_t>(p));
        const auto end = (reinterpret_cast<std::uintptr_t>(p) + size) & ~(hugePage - 1);
        if (end > begin)
            madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE); // advice only
    }
    return p;
}

void operator delete(void* p) noexcept
{
    release(p);
}

void operator delete(void* p, std::size_t) noexcept
{
    release(p);
}
#endif
