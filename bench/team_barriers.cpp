// What starting the parallel step's team and one of its barriers cost here,
// against an OpenMP parallel region and an OpenMP barrier (libgomp), the
// mechanism the step used before (engine/src/step_team.h). Prints
// microseconds per run / region with no barrier and with BARRIERS barriers,
// and the difference per barrier; medians of 5 batches of ITERS.
//   cmake --build build --target ratchet-team-barriers
//   for p in active passive; do OMP_WAIT_POLICY=$p build/bench/ratchet-team-barriers 2 20000 10; done
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "step_team.h"
#ifdef RATCHET_HAVE_OPENMP
#include <omp.h>
#endif

namespace {
template <class F>
double us_per(int iters, F&& f) {
  std::vector<double> b;
  for (int batch = 0; batch < 5; ++batch) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int it = 0; it < iters; ++it) f();
    b.push_back(1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / iters);
  }
  std::sort(b.begin(), b.end());
  return b[2];
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s THREADS ITERS BARRIERS\n", argv[0]);
    return 2;
  }
  const int T = std::atoi(argv[1]), iters = std::atoi(argv[2]), nb = std::atoi(argv[3]);
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  std::vector<int> touched(64 * T, 0);  // each member writes its own line, so no run is empty
  {
    // Its own scope: a team that spins must be gone before OpenMP's threads run.
    ratchet::StepTeam team(T);
    const double t0 = us_per(iters, [&] { team.run([&](int t) { ++touched[64 * t]; }); });
    const double t1 = us_per(iters, [&] {
      team.run([&](int t) {
        ++touched[64 * t];
        for (int b = 0; b < nb; ++b) team.barrier();
      });
    });
    std::printf("team   T=%d wait=%s: run %.2f us, run with %d barriers %.2f us: %.3f us per barrier\n", T,
                policy ? policy : "unset", t0, nb, t1, (t1 - t0) / nb);
  }
#ifdef RATCHET_HAVE_OPENMP
  const double o0 = us_per(iters, [&] {
#pragma omp parallel num_threads(T)
    ++touched[64 * omp_get_thread_num()];
  });
  const double o1 = us_per(iters, [&] {
#pragma omp parallel num_threads(T)
    {
      ++touched[64 * omp_get_thread_num()];
      for (int b = 0; b < nb; ++b) {
#pragma omp barrier
      }
    }
  });
  std::printf("openmp T=%d wait=%s: region %.2f us, region with %d barriers %.2f us: %.3f us per barrier\n", T,
              policy ? policy : "unset", o0, nb, o1, (o1 - o0) / nb);
#endif
  return touched[0] > 0 ? 0 : 1;
}
