// The engine -> UI handoff under ThreadSanitizer: a writer publishes frames
// as fast as it can while a reader takes them; every frame the reader sees
// must be whole (all its fields from one publish) and never older than the
// previous one. The command queue is hammered from two producers at once.
// Built with -fsanitize=thread (viewer/app/CMakeLists.txt); TSan turns any
// data race into a failure.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "../command_queue.h"
#include "../triple_buffer.h"

namespace {

struct Payload {
  std::uint64_t seq = 0;
  std::vector<std::uint64_t> data;  // every element == seq: a torn frame shows
};

int fail(const char* what, std::uint64_t a, std::uint64_t b) {
  std::fprintf(stderr, "FAIL: %s (%llu, %llu)\n", what, static_cast<unsigned long long>(a),
               static_cast<unsigned long long>(b));
  return 1;
}

int triple_buffer() {
  ratchet::viewer::TripleBuffer<Payload> tb;
  constexpr std::uint64_t kFrames = 200000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t s = 1; s <= kFrames; ++s) {
      Payload& p = tb.back();
      p.seq = s;
      p.data.assign(16 + s % 48, s);  // sizes vary: reallocation inside a slot
      tb.publish();
      if (s % 64 == 0) std::this_thread::yield();  // let the reader in often
    }
    done = true;
  });
  std::uint64_t last = 0, seen = 0;
  int status = 0;
  auto check = [&](const Payload& p) {
    if (p.seq < last || (p.seq == last && seen > 0)) status = fail("frame went back in time", p.seq, last);
    for (std::uint64_t v : p.data)
      if (v != p.seq) status = fail("torn frame", v, p.seq);
    if (p.data.size() != 16 + p.seq % 48) status = fail("torn size", p.data.size(), p.seq);
    last = p.seq;
    ++seen;
  };
  for (;;) {
    const bool finished = done.load();  // read before acquiring: nothing is published after it
    if (tb.acquire()) check(tb.front());
    else if (finished) break;
    if (status) break;
  }
  writer.join();
  if (last != kFrames) status = fail("the last frame was not delivered", last, kFrames);
  std::printf("triple buffer: %llu frames published, %llu seen by the reader, last %llu\n",
              static_cast<unsigned long long>(kFrames), static_cast<unsigned long long>(seen),
              static_cast<unsigned long long>(last));
  return status;
}

int command_queue() {
  ratchet::viewer::CommandQueue<int> q;
  constexpr int kEach = 50000;
  std::atomic<int> producers{2};
  auto produce = [&](int base) {
    for (int k = 0; k < kEach; ++k) q.push(base + k);
    --producers;
  };
  std::thread a(produce, 0), b(produce, 1000000);
  long long sum = 0, count = 0;
  int last_a = -1, last_b = -1;
  int status = 0;
  while (producers.load() > 0 || !q.empty()) {
    q.wait_for(std::chrono::milliseconds(1));
    for (int v : q.drain()) {
      int& last = v >= 1000000 ? last_b : last_a;
      if (v <= last) status = fail("commands out of order", static_cast<std::uint64_t>(v), static_cast<std::uint64_t>(last));
      last = v;
      sum += v;
      ++count;
    }
  }
  a.join();
  b.join();
  for (int v : q.drain()) sum += v, ++count;
  const long long want = 2LL * kEach * (kEach - 1) / 2 + 1000000LL * kEach;
  if (count != 2 * kEach || sum != want) status = fail("commands lost", static_cast<std::uint64_t>(count), 2 * kEach);
  std::printf("command queue: %lld commands from 2 producers, in order\n", count);
  return status;
}

}  // namespace

int main() {
  const int a = triple_buffer();
  const int b = command_queue();
  return a || b ? EXIT_FAILURE : EXIT_SUCCESS;
}
