#pragma once
// What every coflow process needs around its core: logging with the process name,
// SIGINT/SIGTERM/SIGHUP handling that stops within a second with the log flushed, and a
// rate-limited warning for dropped samples.

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace coflow::runtime {

struct LogOptions {
  std::string process_name;  // e.g. "coflow_agent_2"
  std::string log_dir;       // empty: stderr only; else also <log_dir>/<process_name>.log
  std::string level{"info"};
};

// Sets the default spdlog logger; flushes on warnings and at least every second.
void init_logging(const LogOptions& options);
void flush_logging();

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread (call first in main, before any other
// thread, DDS included, starts, so that all threads inherit the mask) and waits for them
// on a dedicated thread, which sets the stop flag and calls `on_stop`.
class SignalStop {
 public:
  explicit SignalStop(std::function<void()> on_stop = {});
  ~SignalStop();
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;

  bool stop_requested() const { return stop_.load(); }
  void request_stop();  // the same as receiving a signal (e.g. the run is finished)
  int signal_number() const { return signal_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
  std::function<void()> on_stop_;
  std::thread thread_;
};

// Puts the whole process under SCHED_FIFO at `priority` (1..98): its threads now and every
// thread started afterwards (Fast DDS's included, which inherit it), so that a busy
// neighbour cannot preempt a control cycle. Returns "" or why not (the system's words, e.g.
// "Operation not permitted").
std::string use_fifo_scheduling(int priority);

// At most one warning per `interval` per key; counts what it suppressed.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::milliseconds interval) : interval_(interval) {}
  void warn(const std::string& what);
  std::uint64_t suppressed() const { return suppressed_.load(); }

 private:
  std::chrono::milliseconds interval_;
  std::atomic<std::int64_t> last_ns_{-1};
  std::atomic<std::uint64_t> suppressed_{0};
};

}  // namespace coflow::runtime
