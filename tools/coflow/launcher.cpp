#include "launcher.hpp"

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "coflow/runtime/child_process.hpp"

namespace coflow::tools {

namespace fs = std::filesystem;

std::string find_executable(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / name;
    if (fs::exists(beside)) return beside.string();
  }
  // Build tree: <build>/tools/coflow -> <build>/<component>/node/<name>
  static const char* kDirs[] = {"planner/node",
                                "agent/node",
                                "sim/node",
                                "mocap_bridge/node",  // NOLINT
                                "hardware_bridge/px4/node",
                                "hardware_bridge/dynamixel/node"};
  for (const char* d : kDirs) {
    const fs::path p = fs::path(COFLOW_BINARY_DIR) / d / name;
    if (fs::exists(p)) return p.string();
  }
  return name;
}

StopSignals::StopSignals() {
  sigemptyset(&set_);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, s);
  pthread_sigmask(SIG_BLOCK, &set_, &old_);
  fd_ = signalfd(-1, &set_, SFD_CLOEXEC | SFD_NONBLOCK);
}

StopSignals::~StopSignals() {
  if (fd_ >= 0) close(fd_);
  pthread_sigmask(SIG_SETMASK, &old_, nullptr);
}

int StopSignals::take() const {
  signalfd_siginfo info{};
  return read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)
             ? static_cast<int>(info.ssi_signo)
             : 0;
}

namespace {

using SteadyClock = std::chrono::steady_clock;

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

class Supervisor {
 public:
  Supervisor(const std::vector<ProcessSpec>& specs, const LaunchOptions& o)
      : specs_(specs), o_(o) {}

  LaunchResult run(const StopSignals& stop) {
    fs::create_directories(o_.log_dir);
    procs_.reserve(specs_.size());
    for (const auto& s : specs_) {
      runtime::SpawnOptions so;
      so.output_path = log_of(s);
      try {
        procs_.emplace_back(s.path, s.args, so);
      } catch (const std::exception& e) {
        return fail(e.what());
      }
    }
    double last_progress = 0.0;
    while (!all_exited()) {
      const double left_to_progress = 1.0 - (elapsed() - last_progress);
      const int woke = runtime::wait_any(
          procs_, stop.fd(),
          std::chrono::milliseconds(static_cast<int>(1000 * std::max(0.0, left_to_progress)) + 1));
      if (woke == -2) {
        const int sig = stop.take();
        if (sig != 0)
          return fail(std::string("stopped by ") + (sig == SIGHUP   ? "SIGHUP"
                                                    : sig == SIGINT ? "SIGINT"
                                                                    : "SIGTERM"));
      }
      if (const std::string f = judge(); !f.empty()) return fail(f);
      if (master_done_ && elapsed() - master_done_at_ > o_.grace_s)
        break;  // whoever lingers is stopped, not failed
      if (elapsed() > o_.timeout_s)
        return fail("the run took longer than " + std::to_string(o_.timeout_s) + " s");
      if (o_.progress && elapsed() - last_progress >= 1.0) {
        last_progress = elapsed();
        o_.progress(last_progress);
      }
    }
    stop_all();
    LaunchResult r;
    r.ok = true;
    r.wall_time_s = elapsed();
    return r;
  }

 private:
  std::string log_of(const ProcessSpec& s) const { return o_.log_dir + "/" + s.name + ".log"; }
  double elapsed() const {
    return std::chrono::duration<double>(SteadyClock::now() - start_).count();
  }
  bool all_exited() {
    for (auto& p : procs_) {
      if (!p.reap()) return false;
    }
    return true;
  }
  // "" while the run is healthy, else why it failed.
  std::string judge() {
    for (std::size_t i = 0; i < procs_.size(); ++i) {
      runtime::ChildProcess& p = procs_[i];
      if (!p.reap()) continue;
      const ProcessSpec& s = specs_[i];
      const bool clean = WIFEXITED(p.status()) && WEXITSTATUS(p.status()) == 0;
      if (s.is_master && clean) {
        if (!master_done_) master_done_at_ = elapsed();
        master_done_ = true;
        continue;
      }
      if (clean && master_done_) continue;  // told by the master that the run is over
      // A clean exit just before the master's is the end of the run seen first: the
      // master gets grace_s to confirm it by exiting cleanly too.
      if (clean) {
        if (early_exit_at_ < 0.0) early_exit_at_ = elapsed();
        if (elapsed() - early_exit_at_ < o_.grace_s) continue;
      }
      return s.name + " " + (clean ? std::string("stopped before the run ended") : p.describe()) +
             " (last log line: " + last_line(log_of(s)) + ")";
    }
    return {};
  }
  void stop_all() {
    const auto grace = std::chrono::milliseconds(static_cast<int>(1000 * o_.grace_s));
    for (auto& p : procs_) p.signal(SIGTERM);
    for (auto& p : procs_) p.stop(grace);
  }
  LaunchResult fail(const std::string& why) {
    stop_all();
    LaunchResult r;
    r.failure = why;
    r.wall_time_s = elapsed();
    return r;
  }

  const std::vector<ProcessSpec>& specs_;
  const LaunchOptions& o_;
  std::vector<runtime::ChildProcess> procs_;
  const SteadyClock::time_point start_ = SteadyClock::now();
  bool master_done_{false};
  double master_done_at_{0.0};
  double early_exit_at_{-1.0};
};

}  // namespace

LaunchResult launch_and_supervise(const std::vector<ProcessSpec>& specs,
                                  const LaunchOptions& options, const StopSignals& stop) {
  return Supervisor(specs, options).run(stop);
}

}  // namespace coflow::tools
