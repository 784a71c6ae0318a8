#include "launcher.hpp"

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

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
  static constexpr const char* kDirs[] = {"planner/node",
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

LocalBackend::LocalBackend(std::vector<LocalProcess> processes, std::string log_dir)
    : p_(std::move(processes)), log_dir_(std::move(log_dir)) {}

LocalBackend::~LocalBackend() {
  for (runtime::ChildProcess& c : children_) {
    if (!c.reap()) c.stop(std::chrono::milliseconds(0));
  }
}

namespace {
// Whether `name` (no folder: found beside coflow or in the build tree, else on PATH) exists.
bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  for (std::size_t at = 0; at <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', at), dirs.size());
    const std::string dir = dirs.substr(at, end - at);
    if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0) return true;
    at = end + 1;
  }
  return false;
}
}  // namespace

std::string LocalBackend::start() {
  fs::create_directories(log_dir_);
  children_.reserve(p_.size());
  // Every process's executable before any starts: deploy/demo.sh builds only the demo
  // flight's processes, and a run that needs another says which, not a failed exec.
  for (const LocalProcess& p : p_) {
    if (p.path.find('/') == std::string::npos && !on_path(p.path)) {
      return p.path + " is not built (cmake --build " COFLOW_BINARY_DIR " --target " + p.path +
             ", or deploy/scripts/build.sh for everything)";
    }
  }
  for (const LocalProcess& p : p_) {
    runtime::SpawnOptions so;
    so.output_path = log_dir_ + "/" + p.log_name() + ".log";
    try {
      children_.emplace_back(p.path, p.args, so);
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  return {};
}

std::string LocalBackend::restart(std::size_t i, int life) {
  if (i >= children_.size() || !children_[i].exited()) return "it has not ended";
  runtime::SpawnOptions so;
  so.output_path = log_dir_ + "/" + p_[i].log_name() + ".log";
  so.append_output = true;  // the life before it stays in the same log
  std::vector<std::string> args = p_[i].args;
  args.push_back("--life");
  args.push_back(std::to_string(life));
  try {
    children_[i] = runtime::ChildProcess(p_[i].path, args, so);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

double LocalBackend::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void LocalBackend::wait(double timeout_s, int stop_fd) {
  runtime::wait_any(children_, stop_fd,
                    std::chrono::milliseconds(static_cast<int>(1000 * timeout_s) + 1));
}

std::optional<ProcessEnd> LocalBackend::ended(std::size_t i) {
  if (i >= children_.size()) return ProcessEnd{false, "not started", false};
  runtime::ChildProcess& c = children_[i];
  if (!c.reap()) return std::nullopt;
  const bool clean = WIFEXITED(c.status()) && WEXITSTATUS(c.status()) == 0;
  const bool refused = WIFEXITED(c.status()) && WEXITSTATUS(c.status()) == 2;
  return ProcessEnd{clean, c.describe(), false, refused};
}

std::string LocalBackend::last_line(std::size_t i) {
  std::ifstream in(log_dir_ + "/" + p_[i].log_name() + ".log");
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

void LocalBackend::tell_stop(std::size_t i) {
  if (i < children_.size() && !children_[i].exited()) children_[i].signal(SIGTERM);
}

void LocalBackend::force_stop(std::size_t i) {
  if (i < children_.size() && !children_[i].exited()) children_[i].signal(SIGKILL);
}

}  // namespace coflow::tools
