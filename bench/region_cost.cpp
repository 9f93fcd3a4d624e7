// The cost of an OpenMP parallel region against the loop it runs: what core/Threads.hpp's
// grain size (pd::parallelGrain) is measured with. A light loop (one multiply-add and a sum
// per item) of n items, repeated; prints the time per region.
//
//   g++ -O2 -fopenmp bench/region_cost.cpp -o /tmp/region_cost
//   OMP_WAIT_POLICY=PASSIVE /tmp/region_cost 16000 2000; OMP_NUM_THREADS=1 /tmp/region_cost 16000
//   2000
//
// Run it with and without CPU hogs on the cores (python3 -c 'while True: pass' &, one a core).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <omp.h>
#include <vector>

int main(int argc, char** argv)
{
    const long n = argc > 1 ? std::atol(argv[1]) : 1000;
    const int reps = argc > 2 ? std::atoi(argv[2]) : 2000;
    std::vector<double> a(n, 1.0);
    double s = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
    {
#pragma omp parallel for schedule(static) reduction(+ : s)
        for (long i = 0; i < n; ++i)
        {
            a[i] = a[i] * 1.0000001 + 1e-9;
            s += a[i];
        }
    }
    const auto t1 = std::chrono::steady_clock::now();
    std::printf("n %ld threads %d: %.2f us per region (checksum %g)\n", n, omp_get_max_threads(),
                std::chrono::duration<double, std::micro>(t1 - t0).count() / reps, s);
}
