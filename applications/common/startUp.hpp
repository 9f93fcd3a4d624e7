#pragma once
// The applications' start-up (applications/common/startUp.cpp, linked into polyDual and
// checkPolyMesh only): the process's memory policy (huge pages for the big flat arrays) and
// OpenMP's wait policy. The peak resident size for summaries is peakResidentBytes()
// (core/Stopwatch.hpp).

namespace pd
{

// The start-up of both programs, first thing in main: re-executes the program (argv as given)
// once with the runtime settings that are read only at process start, those the user has not
// set, then caps the OpenMP threads to the cores the process may use (capThreadsToUsableCores):
//  - glibc's tunable glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES, unless that tunable is
//    already set (to any value, which is also how a user opts out): the whole heap, not just
//    the biggest arrays, is advised into 2 MB pages (fewer page faults: figures in
//    bench/MEASUREMENTS.md); likewise glibc.malloc.top_pad=4194304, so that the heap grows in
//    steps a 2 MB page fits in (bench/MEASUREMENTS.md, "4 KB faults").
//  - OMP_WAIT_POLICY=PASSIVE, unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set: OpenMP threads
//    waiting at a barrier or for the next region sleep instead of spinning. libgomp reads its
//    environment when it is loaded, before main, so setting it in main changes nothing.
//    Spinning waits cost a busy machine most: a small mesh ran several times slower on 2
//    threads than on one beside CPU hogs (bench/MEASUREMENTS.md, bench/BUSY.md).
// Where the exec is not possible (or in sanitizer builds) the run simply goes on without them.
// A tiny input (no argument names a file, or a case or polyMesh directory by its faces file,
// of 128 kB or more: about 2000 tets) runs as it starts, on one thread unless OMP_NUM_THREADS
// says otherwise: there the second start would cost more than it can save (about 2 ms).
void applyRuntimeSettings(char** argv);

} // namespace pd
