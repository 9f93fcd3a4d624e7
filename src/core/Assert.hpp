#pragma once
// Assertions in three tiers (geogram style):
//   PD_ASSERT          always on: cheap invariants whose violation would corrupt output.
//   PD_DEBUG_ASSERT    on when PD_ASSERT_LEVEL >= 1 (Debug builds).
//   PD_PARANOID_ASSERT on when PD_ASSERT_LEVEL >= 2: expensive whole-mesh invariants.
#include <cstdio>
#include <cstdlib>

#ifndef PD_ASSERT_LEVEL
#define PD_ASSERT_LEVEL 0
#endif

namespace pd::detail
{
[[noreturn]] inline void assertFailed(const char* expr, const char* file, int line)
{
    std::fprintf(stderr, "polyDual internal error: assertion '%s' failed at %s:%d\n", expr, file,
                 line);
    std::abort();
}
} // namespace pd::detail

#define PD_ASSERT(expr) ((expr) ? (void)0 : ::pd::detail::assertFailed(#expr, __FILE__, __LINE__))

#if PD_ASSERT_LEVEL >= 1
#define PD_DEBUG_ASSERT(expr) PD_ASSERT(expr)
#else
#define PD_DEBUG_ASSERT(expr) ((void)0)
#endif

#if PD_ASSERT_LEVEL >= 2
#define PD_PARANOID_ASSERT(expr) PD_ASSERT(expr)
#else
#define PD_PARANOID_ASSERT(expr) ((void)0)
#endif
