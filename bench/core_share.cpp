// What do the two cpus of a machine share? The engine's two-thread step at
// N = 4000 runs at ~1.8x one thread in some minutes and ~1.4x in others,
// with the same binary and work (docs/performance.md, "Threads"). The guest
// has no hardware counters, so this times kernels that each stress one
// shared resource, alone on cpu 0, alone on cpu 1, and on both at once:
//
//   fma  - 12 independent chains of AVX2 fused multiply-adds in registers,
//          which keep one core's FMA units busy: together/alone is 1.00 on
//          two physical cores and ~0.5 on two hardware threads of one core.
//   l2   - sums a 192 KiB buffer per thread over and over (in L2): below
//          1.0 if the cpus share a core's L1 and L2.
//   l3   - the same over 4 MiB (in L3): below 1.0 if they share an L3's
//          bandwidth.
//   l3w  - x += h v over the halves of 4 MiB, the predictor's shape: a
//          stream written back, which the read-only kernels do not test.
//   dram - sums 256 MiB per thread: the memory bandwidth the pair gets.
//   pingpong - the round trip of one cache line between the two cpus, each
//          waiting for the other's value: the price of every line that one
//          thread of a step writes and the other reads (the barriers, the
//          disks along the cut). Tens of ns between cores that share an L3,
//          some hundreds across dies or sockets.
//
// Prints one line per kernel with each cpu's rate alone and together and
// together/alone; medians of REPEATS rounds, alone and together interleaved.
//   build/bench/ratchet-core-share [REPEATS=5] [KERNELS=fma,l2,l3,l3w,dram,pingpong]
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include <immintrin.h>

namespace {

using Clock = std::chrono::steady_clock;

__attribute__((target("avx2,fma"))) double fma_kernel(long iters) {
  // Twelve accumulators: FMA latency 4-5 cycles times two units, so one
  // thread keeps both units busy and a sibling would have to share them.
  __m256d a[12];
  for (int k = 0; k < 12; ++k) a[k] = _mm256_set1_pd(1.0 + 1e-3 * k);
  const __m256d m = _mm256_set1_pd(0.999999), c = _mm256_set1_pd(1e-7);
  for (long it = 0; it < iters; ++it)
    for (int k = 0; k < 12; ++k) a[k] = _mm256_fmadd_pd(a[k], m, c);
  __m256d s = a[0];
  for (int k = 1; k < 12; ++k) s = _mm256_add_pd(s, a[k]);
  alignas(32) double out[4];
  _mm256_store_pd(out, s);
  return out[0] + out[1] + out[2] + out[3];
}

__attribute__((target("avx2"))) double sum_kernel(const double* buf, long n, long passes) {
  __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  for (long p = 0; p < passes; ++p)
    for (long i = 0; i < n; i += 16) {
      s0 = _mm256_add_pd(s0, _mm256_load_pd(buf + i));
      s1 = _mm256_add_pd(s1, _mm256_load_pd(buf + i + 4));
      s2 = _mm256_add_pd(s2, _mm256_load_pd(buf + i + 8));
      s3 = _mm256_add_pd(s3, _mm256_load_pd(buf + i + 12));
    }
  alignas(32) double out[4];
  _mm256_store_pd(out, _mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3)));
  return out[0] + out[1] + out[2] + out[3];
}

// A drift x += h v over the two halves of buf (the shape of the engine's
// predictor: two streams read, one written back).
__attribute__((target("avx2,fma"))) double drift_kernel(double* buf, long n, long passes) {
  double* x = buf;
  const double* v = buf + n / 2;
  const __m256d h = _mm256_set1_pd(1e-12);
  for (long p = 0; p < passes; ++p)
    for (long i = 0; i < n / 2; i += 4)
      _mm256_store_pd(x + i, _mm256_fmadd_pd(h, _mm256_load_pd(v + i), _mm256_load_pd(x + i)));
  return x[0];
}

struct Kernel {
  const char* name;
  const char* unit;
  long bytes;     // per thread's buffer (0: none)
  double work;    // units of work per call (Gflop or GB), for the rate
  long reps;      // iterations or passes per call
  bool writes = false;  // drift_kernel instead of sum_kernel
};

void pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0) {
    std::fprintf(stderr, "error: cannot pin a thread to cpu %d (is it in this process's affinity mask?)\n", cpu);
    std::exit(1);
  }
}

double* make_buffer(long bytes) {
  auto* b = static_cast<double*>(std::aligned_alloc(64, static_cast<std::size_t>(bytes)));
  for (long i = 0; i < bytes / 8; ++i) b[i] = 1.0 + 1e-9 * static_cast<double>(i % 1000);
  return b;
}

// Seconds of one call of kernel k on the calling thread.
double run_once(const Kernel& k, double* buf, double& sink) {
  const auto t0 = Clock::now();
  if (k.bytes == 0) sink += fma_kernel(k.reps);
  else if (k.writes) sink += drift_kernel(buf, k.bytes / 8, k.reps);
  else sink += sum_kernel(buf, k.bytes / 8, k.reps);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Times k on `cpus` (0, 1, or both started together, as {0, 1}); returns
// the rate (work / s) on each.
std::vector<double> measure(const Kernel& k, const std::vector<int>& cpus, std::vector<double*>& bufs) {
  const int n = static_cast<int>(cpus.size());
  std::vector<double> secs(n, 0.0);
  std::atomic<int> ready{0};
  std::vector<double> sinks(n, 0.0);
  auto body = [&](int t) {
    pin(cpus[t]);
    ready.fetch_add(1);
    while (ready.load() < n) {
    }
    secs[t] = run_once(k, bufs[cpus[t]], sinks[t]);
  };
  std::vector<std::thread> th;
  for (int t = 0; t < n; ++t) th.emplace_back(body, t);
  for (auto& x : th) x.join();
  if (sinks[0] == 12345.678) std::puts("");  // keeps the sums alive
  std::vector<double> rate(n);
  for (int t = 0; t < n; ++t) rate[t] = k.work / secs[t];
  return rate;
}

// Nanoseconds for one cache line to go from one core to the other and back
// (a round trip of a counter, each core waiting for the other's value):
// the cost of every line the two threads of a step both write. Between
// cores that share an L3 this is tens of ns; across the chips of a
// multi-die package, 100-200 ns or more.
double pingpong_ns(long trips) {
  alignas(64) static std::atomic<long> word{0};
  word.store(0);
  std::atomic<int> ready{0};
  auto player = [&](int cpu, long parity) {
    pin(cpu);
    ready.fetch_add(1);
    while (ready.load() < 2) {
    }
    for (long v = parity; v < 2 * trips; v += 2) {
      while (word.load(std::memory_order_acquire) != v) {
      }
      word.store(v + 1, std::memory_order_release);
    }
  };
  const auto t0 = Clock::now();
  std::thread a(player, 0, 0), b(player, 1, 1);
  a.join();
  b.join();
  return 1e9 * std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(trips);
}

// The time of day (UTC) for each line, to match runs against bench/threads.sh's.
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char hms[16];
  std::strftime(hms, sizeof hms, "%H:%M:%S", std::gmtime(&now));
  return hms;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  const std::string known = ",fma,l2,l3,l3w,dram,pingpong,";
  const std::string only = argc > 2 ? std::string(",") + argv[2] + "," : known;
  if (argc > 3 || repeats < 1) {
    std::fprintf(stderr, "usage: %s [REPEATS=5] [KERNELS=fma,l2,l3,l3w,dram,pingpong]\n", argv[0]);
    return 2;
  }
  for (std::size_t a = 1, b; a < only.size(); a = b + 1) {
    b = only.find(',', a);
    const std::string name = only.substr(a - 1, b - a + 2);  // with its commas
    if (name != ",," && known.find(name) == std::string::npos) {
      std::fprintf(stderr, "error: unknown kernel '%s' (known: fma,l2,l3,l3w,dram,pingpong)\n",
                   name.substr(1, name.size() - 2).c_str());
      return 2;
    }
  }
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    std::fprintf(stderr, "error: this probe needs AVX2 and FMA\n");
    return 1;
  }
  if (std::thread::hardware_concurrency() < 2) {
    std::fprintf(stderr, "error: this probe needs two cpus\n");
    return 1;
  }
  // Each call ~0.2-0.4 s here, long against the clock and short against
  // the host's minute-to-minute swings.
  const long fma_iters = 150'000'000, l2_passes = 100'000, l3_passes = 2'000, dram_passes = 8;
  const long l2_bytes = 192 << 10, l3_bytes = 4L << 20, dram_bytes = 256L << 20;
  const Kernel kernels[] = {
      {"fma", "Gflop/s", 0, 12.0 * 4 * 2 * static_cast<double>(fma_iters) * 1e-9, fma_iters},
      {"l2", "GB/s", l2_bytes, 1e-9 * static_cast<double>(l2_bytes * l2_passes), l2_passes},
      {"l3", "GB/s", l3_bytes, 1e-9 * static_cast<double>(l3_bytes * l3_passes), l3_passes},
      {"l3w", "GB/s", l3_bytes, 1e-9 * static_cast<double>(l3_bytes * l3_passes), l3_passes, true},
      {"dram", "GB/s", dram_bytes, 1e-9 * static_cast<double>(dram_bytes * dram_passes), dram_passes},
  };
  for (const Kernel& k : kernels) {
    if (only.find(std::string(",") + k.name + ",") == std::string::npos) continue;
    std::vector<double*> bufs(2, nullptr);
    if (k.bytes > 0)
      for (auto& b : bufs) b = make_buffer(k.bytes);
    measure(k, {0, 1}, bufs);  // warm: pages touched, clocks up
    std::vector<double> a0, a1, c0, c1;
    for (int r = 0; r < repeats; ++r) {
      a0.push_back(measure(k, {0}, bufs)[0]);
      a1.push_back(measure(k, {1}, bufs)[0]);
      const std::vector<double> both = measure(k, {0, 1}, bufs);
      c0.push_back(both[0]);
      c1.push_back(both[1]);
    }
    const double x0 = median(a0), x1 = median(a1), b0 = median(c0), b1 = median(c1);
    const std::string hms = utc_now();
    std::printf("SHARE %s %-4s %s: alone: core 0 %.2f, core 1 %.2f; together: core 0 %.2f, core 1 %.2f "
                "(together/alone: %.2f, %.2f)\n",
                hms.c_str(), k.name, k.unit, x0, x1, b0, b1, b0 / x0, b1 / x1);
    std::fflush(stdout);
    for (auto& b : bufs) std::free(b);
  }
  if (only.find(",pingpong,") != std::string::npos) {
    std::vector<double> rt;
    pingpong_ns(100'000);
    for (int r = 0; r < repeats; ++r) rt.push_back(pingpong_ns(1'000'000));
    const std::string hms = utc_now();
    std::printf("SHARE %s pingpong: a cache line core 0 -> core 1 -> core 0 in %.0f ns\n", hms.c_str(), median(rt));
  }
  return 0;
}
