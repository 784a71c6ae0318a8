#pragma once
// One wake-up point for a process loop: readers signal it when data arrives, the
// signal thread when a stop is requested. Listeners only signal; the loop does the work.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace coflow::dds {

class Waiter {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
    }
    cv_.notify_all();
  }
  // The generation to pass to wait_*: take it before checking for data, so that a
  // notification between the check and the wait is not lost.
  std::uint64_t generation() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }
  // Returns true when notified after `seen`, false on time-out.
  template <class Clock, class Duration>
  bool wait_until(std::uint64_t seen, const std::chrono::time_point<Clock, Duration>& until) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_until(lock, until, [&] { return generation_ != seen; });
  }
  template <class Rep, class Period>
  bool wait_for(std::uint64_t seen, const std::chrono::duration<Rep, Period>& d) {
    return wait_until(seen, std::chrono::steady_clock::now() + d);
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t generation_{0};
};

}  // namespace coflow::dds
