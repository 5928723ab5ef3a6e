// A lock-free triple buffer: one writer (the engine thread) fills the back
// slot and publishes it; one reader (the UI thread) takes the newest published
// slot when it wants. Neither ever waits for the other, the writer never
// touches the slot being read, and slots are reused so that a Snapshot's
// vectors keep their capacity instead of being reallocated every frame.
//
// The middle index and a "fresh" bit live in one atomic byte: publish() swaps
// the back slot into the middle (release: the slot's contents travel with
// it), acquire() swaps the middle into the front when it is fresh (acquire).
#pragma once

#include <atomic>
#include <cstdint>

namespace ratchet::viewer {

template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Writer side.
  T& back() { return slots_[back_]; }
  void publish() {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  // Reader side: true when a newer slot was published since the last call;
  // front() is then that slot (and stays valid until the next acquire()).
  bool acquire() {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  T slots_[3]{};
  std::uint8_t back_ = 0;   // writer's
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t front_ = 2;  // reader's
};

}  // namespace ratchet::viewer
