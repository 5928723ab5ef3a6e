// What an OpenMP barrier costs here: 3000 parallel regions, each doing WORK
// dependent multiply-adds split over T threads in BARRIERS phases with a
// barrier after each; prints microseconds per region. Against T = 1 it shows
// the speed-up that spinning (OMP_WAIT_POLICY=active) or sleeping (passive)
// waits leave (docs/performance.md, "Threads").
//   g++ -O2 -fopenmp bench/omp_barriers.cpp -o /tmp/omp_barriers
//   for p in active passive; do for t in 1 2; do OMP_WAIT_POLICY=$p /tmp/omp_barriers $t 100000 5; done; done
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s THREADS WORK BARRIERS\n", argv[0]);
    return 2;
  }
  const int T = std::atoi(argv[1]), work = std::atoi(argv[2]), nb = std::atoi(argv[3]);
  std::vector<double> a(static_cast<std::size_t>(T) * 64, 1.0);  // one cache line apart per thread
  const int iters = 3000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int it = 0; it < iters; ++it) {
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      for (int b = 0; b < nb; ++b) {
        double x = a[static_cast<std::size_t>(t) * 64];
        for (int k = 0; k < work / T / nb; ++k) x = x * 1.0000001 + 1e-9;
        a[static_cast<std::size_t>(t) * 64] = x;
#pragma omp barrier
      }
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("T=%d work=%d barriers=%d: %.1f us per region (checksum %g)\n", T, work, nb, 1e6 * s / iters, a[0]);
}
