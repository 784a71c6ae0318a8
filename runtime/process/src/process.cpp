#include "coflow/runtime/process.hpp"

#include <pthread.h>
#include <sched.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <vector>

namespace coflow::runtime {

std::string use_fifo_scheduling(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  // The calling thread first (threads it starts from now on inherit the policy; not with
  // SCHED_RESET_ON_FORK, which resets threads too), then every thread already running (the
  // log's flusher, the signal thread): a thread left to the normal scheduler while holding
  // the log's lock would stall a control cycle behind any busy neighbour.
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) return std::strerror(errno);
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    if (sched_setscheduler(tid, SCHED_FIFO, &p) != 0 && errno != ESRCH) return std::strerror(errno);
  }
  return {};
}

void init_logging(const LogOptions& options) {
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  if (!options.log_dir.empty()) {
    std::filesystem::create_directories(options.log_dir);
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(
        options.log_dir + "/" + options.process_name + ".log", true));
  }
  auto logger = std::make_shared<spdlog::logger>(options.process_name, sinks.begin(), sinks.end());
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e [%n] %l: %v");
  logger->set_level(spdlog::level::from_str(options.level));
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
  spdlog::flush_every(std::chrono::seconds(1));
}

void flush_logging() {
  if (auto l = spdlog::default_logger()) l->flush();
}

SignalStop::SignalStop(std::function<void()> on_stop) : on_stop_(std::move(on_stop)) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);   // a closed terminal or SSH session: stop cleanly, log flushed
  sigaddset(&set, SIGUSR1);  // our own wake-up for request_stop()
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this, set] {
    int sig = 0;
    sigwait(&set, &sig);
    if (sig != SIGUSR1) signal_.store(sig);
    stop_.store(true);
    if (on_stop_) on_stop_();
  });
}

void SignalStop::request_stop() {
  if (!stop_.exchange(true)) pthread_kill(thread_.native_handle(), SIGUSR1);
}

SignalStop::~SignalStop() {
  if (!stop_.load()) pthread_kill(thread_.native_handle(), SIGUSR1);
  if (thread_.joinable()) thread_.join();
}

void RateLimitedLog::warn(const std::string& what) {
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::steady_clock::now().time_since_epoch())
                       .count();
  std::int64_t last = last_ns_.load();
  if (last >= 0 && now - last < std::chrono::nanoseconds(interval_).count()) {
    suppressed_.fetch_add(1);
    return;
  }
  last_ns_.store(now);
  const auto s = suppressed_.exchange(0);
  if (s > 0) {
    spdlog::warn("{} ({} similar suppressed)", what, s);
  } else {
    spdlog::warn("{}", what);
  }
}

}  // namespace coflow::runtime
