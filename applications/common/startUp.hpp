#pragma once
// The applications' start-up (applications/common/startUp.cpp, linked into polyDual and
// checkPolyMesh only): the process's memory policy, huge pages for the big flat arrays. The
// peak resident size for summaries is peakResidentBytes() (core/Stopwatch.hpp).

namespace pd
{

// Re-executes the program (argv as given) once with glibc's tunable glibc.malloc.hugetlb=1
// added to GLIBC_TUNABLES, unless that tunable is already set (to any value, which is also
// how a user opts out). glibc reads its tunables only at process start; with this one the
// whole heap, not just the biggest arrays, is advised into 2 MB pages. Measured (2 cores,
// a VM where each 4 KB page fault is costly): 300k tets 0.33 -> 0.24 s, 2.2M tets 1.82 ->
// 1.53 s. Returns when the exec is not possible (or in sanitizer builds); the run then simply
// goes on with 4 KB pages for the heap.
void reexecWithHugePages(char** argv);

} // namespace pd
