#include "coflow/runtime/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace coflow::runtime {

namespace {

int open_pidfd(pid_t pid) { return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)); }

// Only async-signal-safe calls from here to exec (the parent may have other threads).
[[noreturn]] void exec_child(const char* path, char* const* argv, pid_t parent, int out_fd,
                             int err_fd, int null_fd, const SpawnOptions& o) {
  if (o.own_process_group) ::setpgid(0, 0);
  if (o.die_with_parent) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    // The parent died before the line above: nobody will ever send the signal.
    if (::getppid() != parent) ::_exit(126);
  }
  if (o.stdin_fd >= 0) {
    ::dup2(o.stdin_fd, STDIN_FILENO);
  } else if (null_fd >= 0) {
    ::dup2(null_fd, STDIN_FILENO);
  }
  if (o.stdout_fd >= 0) out_fd = o.stdout_fd;
  if (out_fd >= 0) {
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(out_fd, STDERR_FILENO);
  }
  if (err_fd >= 0) ::dup2(err_fd, STDERR_FILENO);
  // The parent's blocked signals (the launcher blocks its stop signals to read them from
  // a signalfd) and ignored ones would be inherited across exec.
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(s, &dfl, nullptr);
  ::execv(path, argv);
  static const char kMsg[] = "coflow: exec failed\n";
  ssize_t ignored = ::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
  (void)ignored;
  ::_exit(127);
}

}  // namespace

ChildProcess::ChildProcess(const std::string& path, const std::vector<std::string>& args,
                           const SpawnOptions& options) {
  // Everything the child needs is made here, before fork().
  std::vector<std::string> owned;
  owned.reserve(args.size() + 1);
  owned.push_back(path);
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(owned.size() + 1);
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out_fd = -1;
  if (!options.output_path.empty()) {
    out_fd =
        ::open(options.output_path.c_str(),
               O_WRONLY | O_CREAT | O_CLOEXEC | (options.append_output ? O_APPEND : O_TRUNC), 0644);
    if (out_fd < 0) throw std::runtime_error(options.output_path + ": " + ::strerror(errno));
  }
  int err_fd = -1;
  if (!options.error_path.empty()) {
    err_fd = ::open(options.error_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (err_fd < 0) {
      if (out_fd >= 0) ::close(out_fd);
      throw std::runtime_error(options.error_path + ": " + ::strerror(errno));
    }
  }
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  std::fflush(nullptr);  // our buffered output first, and never twice
  pid_ = ::fork();
  if (pid_ == 0) exec_child(argv[0], argv.data(), parent, out_fd, err_fd, null_fd, options);
  const int fork_errno = errno;
  if (out_fd >= 0) ::close(out_fd);
  if (err_fd >= 0) ::close(err_fd);
  if (null_fd >= 0) ::close(null_fd);
  if (pid_ < 0) throw std::runtime_error("cannot start " + path + ": " + ::strerror(fork_errno));
  pidfd_ = open_pidfd(pid_);
}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept
    : pid_(o.pid_), pidfd_(o.pidfd_), exited_(o.exited_), status_(o.status_) {
  o.pid_ = -1;
  o.pidfd_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  if (this == &o) return *this;
  if (pidfd_ >= 0) ::close(pidfd_);
  pid_ = o.pid_;
  pidfd_ = o.pidfd_;
  exited_ = o.exited_;
  status_ = o.status_;
  o.pid_ = -1;
  o.pidfd_ = -1;
  return *this;
}

ChildProcess::~ChildProcess() {
  if (pidfd_ >= 0) ::close(pidfd_);
}

bool ChildProcess::reap() {
  if (exited_ || pid_ < 0) return exited_;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) == pid_) {
    exited_ = true;
    status_ = st;
  }
  return exited_;
}

bool ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (reap()) return true;
  if (pidfd_ < 0) {
    // No pidfd (a kernel before 5.3): only an unbounded wait is possible without polling.
    if (timeout.count() >= 0) return false;
    int st = 0;
    if (::waitpid(pid_, &st, 0) == pid_) {
      exited_ = true;
      status_ = st;
    }
    return exited_;
  }
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int ms = -1;
    if (timeout.count() >= 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      ms = static_cast<int>(std::max<std::int64_t>(0, left.count()));
    }
    pollfd p{pidfd_, POLLIN, 0};
    const int r = ::poll(&p, 1, ms);
    if (r > 0 || reap()) return reap();
    if (r == 0) return false;
    if (errno != EINTR) return reap();
  }
}

void ChildProcess::signal(int sig) const {
  if (pid_ > 0 && !exited_) ::kill(pid_, sig);
}

void ChildProcess::stop(std::chrono::milliseconds grace) {
  if (reap()) return;
  signal(SIGTERM);
  if (wait(grace)) return;
  signal(SIGKILL);
  wait();
}

std::string ChildProcess::describe() const { return describe_wait_status(status_); }

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const char* abbrev = ::sigabbrev_np(WTERMSIG(status));
    // A core left behind is worth saying: it is the one record of a crash (deploy/test.sh
    // keeps cores; core_pattern decides where they go).
    return std::string("killed by ") +
           (abbrev != nullptr ? std::string("SIG") + abbrev
                              : "signal " + std::to_string(WTERMSIG(status))) +
           (WCOREDUMP(status) ? " (core dumped)" : "");
  }
  return "stopped";
}

int wait_any(std::vector<ChildProcess>& children, int extra_fd, std::chrono::milliseconds timeout) {
  // Children that had exited before this call are not waited for again (an exited
  // child's pidfd stays readable: polling it would return at once, for ever).
  std::vector<pollfd> fds;
  std::vector<int> index;
  for (std::size_t i = 0; i < children.size(); ++i) {
    if (children[i].exited()) continue;
    if (children[i].reap()) return static_cast<int>(i);
    if (children[i].pidfd() >= 0) {
      fds.push_back({children[i].pidfd(), POLLIN, 0});
      index.push_back(static_cast<int>(i));
    }
  }
  if (extra_fd >= 0) {
    fds.push_back({extra_fd, POLLIN, 0});
    index.push_back(-2);
  }
  const int r = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  if (r <= 0) return -1;
  for (std::size_t k = 0; k < fds.size(); ++k) {
    if ((fds[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
    if (index[k] == -2) return -2;
    if (children[static_cast<std::size_t>(index[k])].reap()) return index[k];
  }
  return -1;
}

int run_to_end(const std::string& path, const std::vector<std::string>& args) {
  if (::access(path.c_str(), X_OK) != 0) return -1;
  SpawnOptions o;
  o.own_process_group = false;  // a Ctrl-C stops it with us
  ChildProcess c(path, args, o);
  c.wait();
  return WIFEXITED(c.status()) ? WEXITSTATUS(c.status()) : -1;
}

std::string find_tool_file(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  // <prefix>/bin/coflow, or <build>/tools/coflow/coflow and the like: three levels at most.
  fs::path d = self.parent_path();
  for (int level = 0; level < 3 && !d.empty(); ++level, d = d.parent_path()) {
    const fs::path p = d / "share" / "coflow" / "tools" / name;
    if (fs::exists(p, ec)) return p.string();
  }
  return {};
}

}  // namespace coflow::runtime
