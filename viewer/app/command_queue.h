// Commands from the UI thread to the engine thread: a short mutex-protected
// queue. The engine drains it between steps (never in the middle of one), so
// a command applies to a consistent state. wait_for() lets an idle engine
// sleep until the next command instead of spinning.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

namespace ratchet::viewer {

template <class C>
class CommandQueue {
 public:
  void push(C c) {
    {
      std::lock_guard<std::mutex> lock(m_);
      q_.push_back(std::move(c));
    }
    cv_.notify_one();
  }
  // Everything queued so far, in order; the lock is held only for the swap.
  std::deque<C> drain() {
    std::deque<C> out;
    std::lock_guard<std::mutex> lock(m_);
    out.swap(q_);
    return out;
  }
  // Sleeps until a command arrives or `timeout` passes; true if one is queued.
  template <class Rep, class Period>
  bool wait_for(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return !q_.empty(); });
  }
  bool empty() const {
    std::lock_guard<std::mutex> lock(m_);
    return q_.empty();
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<C> q_;
};

}  // namespace ratchet::viewer
