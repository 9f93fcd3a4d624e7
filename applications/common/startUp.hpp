#pragma once
// The applications' start-up (applications/common/startUp.cpp, linked into polyDual and
// checkPolyMesh only): the process's memory policy (huge pages for the big flat arrays) and
// OpenMP's wait policy. The peak resident size for summaries is peakResidentBytes()
// (core/Stopwatch.hpp).

namespace pd
{

// OpenMP's wait policy: OMP_WAIT_POLICY=PASSIVE, unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is
// set, so threads waiting at a barrier or for the next region sleep instead of spinning.
// libgomp reads its environment when it is loaded, before main, so startUp.cpp sets it from
// the executable's .preinit_array, which glibc runs before any library's constructor.
// Spinning waits cost a busy machine most: a small mesh ran several times slower on 2 threads
// than on one beside CPU hogs (bench/MEASUREMENTS.md, bench/BUSY.md).
//
// Re-executes the program (argv as given) once with glibc's tunable glibc.malloc.hugetlb=1
// added to GLIBC_TUNABLES, which glibc reads only at process start, when an argument names an
// input of 1 MB or more (a mesh file, or a case or polyMesh directory by its faces file) and
// the tunable is not already set (to any value, which is also how a user opts out): the whole
// heap, not just the biggest arrays, is advised into 2 MB pages (fewer page faults: figures
// in bench/MEASUREMENTS.md). Below that size the second start costs more than the pages save.
// Returns when there is nothing to set, or when the exec is not possible (or in sanitizer
// builds); the run then simply goes on without it.
void reexecWithRuntimeSettings(char** argv);

} // namespace pd
