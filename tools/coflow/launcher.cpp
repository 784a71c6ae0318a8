#include "launcher.hpp"

#include <fcntl.h>
#include <string.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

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
  static const char* kDirs[] = {"planner/node", "agent/node", "sim/node", "mocap_bridge/node"};  // NOLINT
  for (const char* d : kDirs) {
    const fs::path p = fs::path(COFLOW_BINARY_DIR) / d / name;
    if (fs::exists(p)) return p.string();
  }
  return name;
}

namespace {

struct Running {
  ProcessSpec spec;
  pid_t pid{-1};
  bool exited{false};
  int status{0};
};

pid_t spawn(const ProcessSpec& s, const std::string& log_path) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // Child: its own process group, so that a Ctrl-C in the terminal reaches only the
  // launcher, which then stops the children in order.
  setpgid(0, 0);
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
  }
  const int devnull = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (devnull >= 0) dup2(devnull, STDIN_FILENO);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(s.path.c_str()));
  for (const auto& a : s.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(s.path.c_str(), argv.data());
  std::perror(("execv " + s.path).c_str());
  _exit(127);
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by ") + strsignal(WTERMSIG(status));
  return "stopped";
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

void reap(std::vector<Running>& procs) {
  for (auto& p : procs) {
    if (p.exited) continue;
    int status = 0;
    if (waitpid(p.pid, &status, WNOHANG) == p.pid) {
      p.exited = true;
      p.status = status;
    }
  }
}

bool all_exited(const std::vector<Running>& procs) {
  for (const auto& p : procs) {
    if (!p.exited) return false;
  }
  return true;
}

// SIGTERM, then SIGKILL after `grace_s` for whoever is still there.
void stop_all(std::vector<Running>& procs, double grace_s) {
  for (auto& p : procs) {
    if (!p.exited) kill(p.pid, SIGTERM);
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (!all_exited(procs) && std::chrono::steady_clock::now() < until) {
    reap(procs);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // polling children, not syncing
  }
  for (auto& p : procs) {
    if (!p.exited) {
      kill(p.pid, SIGKILL);
      waitpid(p.pid, &p.status, 0);
      p.exited = true;
    }
  }
}

}  // namespace

LaunchResult launch_and_supervise(const std::vector<ProcessSpec>& specs, const std::string& log_dir,
                                  double timeout_s, double grace_s, bool (*should_stop)(),
                                  void (*progress)(double)) {
  LaunchResult result;
  fs::create_directories(log_dir);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Running> procs;
  for (const auto& s : specs) {
    Running r;
    r.spec = s;
    r.pid = spawn(s, log_dir + "/" + s.name + ".log");
    if (r.pid < 0) {
      result.failure = "cannot start " + s.name;
      stop_all(procs, grace_s);
      return result;
    }
    procs.push_back(std::move(r));
  }
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double last_progress = 0.0;
  bool master_done = false;
  double master_done_at = 0.0;
  double early_exit_at = -1.0;
  while (!all_exited(procs)) {
    reap(procs);
    for (const auto& p : procs) {
      if (!p.exited) continue;
      const bool clean = WIFEXITED(p.status) && WEXITSTATUS(p.status) == 0;
      if (p.spec.is_master && clean) {
        if (!master_done) master_done_at = elapsed();
        master_done = true;
        continue;
      }
      if (clean && master_done) continue;  // told by the master that the run is over
      // A clean exit just before the master's is the end of the run seen first: the
      // master gets `grace_s` to confirm it by exiting cleanly too.
      if (clean) {
        if (early_exit_at < 0.0) early_exit_at = elapsed();
        if (elapsed() - early_exit_at < grace_s) continue;
      }
      result.failure = p.spec.name + " " +
                       (clean ? std::string("stopped before the run ended") : describe(p.status)) +
                       " (last log line: " + last_line(log_dir + "/" + p.spec.name + ".log") + ")";
      stop_all(procs, grace_s);
      result.wall_time_s = elapsed();
      return result;
    }
    if (should_stop != nullptr && should_stop()) {
      result.failure = "stopped by a signal";
      stop_all(procs, grace_s);
      result.wall_time_s = elapsed();
      return result;
    }
    if (master_done && elapsed() - master_done_at > grace_s) {
      // The others were told the run is over; whoever lingers is stopped, not failed.
      stop_all(procs, grace_s);
      break;
    }
    if (elapsed() > timeout_s) {
      result.failure = "the run took longer than " + std::to_string(timeout_s) + " s";
      stop_all(procs, grace_s);
      result.wall_time_s = elapsed();
      return result;
    }
    if (progress != nullptr && elapsed() - last_progress >= 1.0) {
      last_progress = elapsed();
      progress(last_progress);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // supervision poll period
  }
  result.ok = result.failure.empty();
  result.wall_time_s = elapsed();
  return result;
}

}  // namespace coflow::tools
