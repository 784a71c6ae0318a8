// `coflow remote ...`: the onboard computer's side of `coflow launch` (remote.hpp).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "coflow/dds/endpoints.hpp"
#include "coflow/dds/topics.hpp"
#include "coflow/runtime/child_process.hpp"
#include "coflow/version.hpp"
#include "launcher.hpp"
#include "remote.hpp"

namespace coflow::tools {

namespace {

void write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;  // the session is gone: the log file still has it
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void say(int log_fd, const std::string& line) {
  const std::string s = kRemoteTag + line + "\n";
  write_all(STDOUT_FILENO, s.data(), s.size());
  if (log_fd >= 0) write_all(log_fd, s.data(), s.size());
}

// The process's output, as it comes, to the session and to the log. False at its end.
bool relay_output(int from, int log_fd) {
  char buf[8192];
  const ssize_t n = ::read(from, buf, sizeof buf);
  if (n > 0) {
    write_all(STDOUT_FILENO, buf, static_cast<std::size_t>(n));
    if (log_fd >= 0) write_all(log_fd, buf, static_cast<std::size_t>(n));
    return true;
  }
  return n < 0 && errno == EINTR;
}

// The log file opened (or none asked for): false, said, when it cannot be.
bool open_log(const RemoteArgs& a, int& log_fd) {
  if (a.log.empty()) return true;
  log_fd = ::open(a.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd >= 0) return true;
  std::cerr << "coflow remote exec: " << a.log << ": " << std::strerror(errno) << "\n";
  return false;
}

// Runs `child` until it exits: its output relayed, stopped (SIGTERM, then SIGKILL after the
// grace) when the session's stdin ends or a stop signal comes. True when it was told to stop.
bool supervise_child(const RemoteArgs& a, runtime::ChildProcess& child, int out_r, int log_fd,
                     const StopSignals& stop) {
  bool stopping = false, out_open = true;
  std::chrono::steady_clock::time_point stop_at{};
  for (;;) {
    pollfd fds[4] = {{child.pidfd(), POLLIN, 0},
                     {out_open ? out_r : -1, POLLIN, 0},
                     {stopping || a.detach ? -1 : STDIN_FILENO, POLLIN, 0},
                     {stop.fd(), POLLIN, 0}};
    int timeout_ms = -1;
    if (stopping) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          stop_at + std::chrono::milliseconds(static_cast<int>(1000 * a.grace_s)) -
          std::chrono::steady_clock::now());
      timeout_ms = static_cast<int>(std::max<long long>(0, left.count()));
    }
    const int r = ::poll(fds, 4, timeout_ms);
    if (r < 0 && errno != EINTR) return stopping;
    if (r == 0 && stopping) {
      child.signal(SIGKILL);  // the grace is over
      say(log_fd, "did not stop within " + std::to_string(a.grace_s) + " s: killed");
      stop_at = std::chrono::steady_clock::now() + std::chrono::hours(1);
    }
    if (fds[1].revents != 0) out_open = relay_output(out_r, log_fd);
    bool stop_now = false;
    if (fds[2].revents != 0) {
      // The lifeline: data is ignored, its end (or an error) is the stop.
      char buf[512];
      if (::read(STDIN_FILENO, buf, sizeof buf) <= 0) {
        stop_now = true;
        say(log_fd, "session closed: stopping");
      }
    }
    if (fds[3].revents != 0 && stop.take() != 0) stop_now = true;
    if (stop_now && !stopping) {
      stopping = true;
      stop_at = std::chrono::steady_clock::now();
      child.signal(SIGTERM);
    }
    if (fds[0].revents != 0 && child.reap()) {
      while (out_open && relay_output(out_r, log_fd)) {
      }  // whatever it still wrote, then its end
      return stopping;
    }
  }
}

}  // namespace

int remote_exec(const RemoteArgs& a) {
  const StopSignals stop;  // first: before any thread
  // A write to a closed session must not kill us before the process is stopped.
  ::signal(SIGPIPE, SIG_IGN);
  if (a.command.empty()) {
    std::cerr << "coflow remote exec: no command\n";
    return 2;
  }
  int log_fd = -1;
  if (!open_log(a, log_fd)) return 2;
  if (a.detach) {
    // A session of its own, output only to the log: the process outlives the ssh session.
    const pid_t pid = ::fork();
    if (pid < 0) return 1;
    if (pid > 0) {
      say(-1, "detached pid " + std::to_string(pid));
      return 0;
    }
    ::setsid();
    const int null_fd = ::open("/dev/null", O_RDWR);
    for (int fd : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) ::dup2(null_fd, fd);
  }
  for (int life = 1;; ++life) {
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) return 1;
    runtime::SpawnOptions so;
    so.stdout_fd = out[1];
    std::vector<std::string> args(a.command.begin() + 1, a.command.end());
    if (life > 1) args.insert(args.end(), {"--life", std::to_string(life)});
    std::vector<runtime::ChildProcess> child;
    try {
      child.emplace_back(a.command[0], args, so);
    } catch (const std::exception& e) {
      ::close(out[1]);
      ::close(out[0]);
      say(log_fd, std::string("cannot start: ") + e.what());
      return 127;
    }
    ::close(out[1]);
    say(log_fd, "pid " + std::to_string(child[0].pid()));
    const bool told = supervise_child(a, child[0], out[0], log_fd, stop);
    child[0].wait();
    ::close(out[0]);
    const int st = child[0].status();
    const bool clean = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    const bool refused = WIFEXITED(st) && WEXITSTATUS(st) == 2;
    // On this computer, at once: a restart does not wait for the launcher (its link may be
    // what failed). Not once it was told to stop, nor a clean end or a refusal.
    if (a.restart == "on-failure" && !told && !clean && !refused && life <= a.max_restarts) {
      say(log_fd, "restart: " + runtime::describe_wait_status(st) + "; started again (restart " +
                      std::to_string(life) + " of " + std::to_string(a.max_restarts) + ")");
      continue;
    }
    say(log_fd, runtime::describe_wait_status(st));
    if (log_fd >= 0) ::close(log_fd);
    if (WIFEXITED(st)) return WEXITSTATUS(st);
    return WIFSIGNALED(st) ? 128 + WTERMSIG(st) : 1;
  }
}

int remote_versions(const RemoteArgs& a) {
  std::cout << "coflow: " << COFLOW_VERSION_LINE << "\n";
  int missing = 0;
  for (const std::string& b : a.binaries) {
    if (::access(b.c_str(), X_OK) != 0) {
      std::cout << b << ": missing\n";
      ++missing;
      continue;
    }
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) return 1;
    runtime::SpawnOptions so;
    so.stdout_fd = out[1];
    std::string text;
    try {
      runtime::ChildProcess c(b, {"--version"}, so);
      ::close(out[1]);
      char buf[512];
      ssize_t n = 0;
      while ((n = ::read(out[0], buf, sizeof buf)) > 0 && text.size() < 4096)
        text.append(buf, static_cast<std::size_t>(n));
      c.wait();
    } catch (const std::exception& e) {
      ::close(out[1]);
      text = e.what();
    }
    ::close(out[0]);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    if (text.find('\n') != std::string::npos) text = text.substr(0, text.find('\n'));
    std::cout << b << ": " << (text.empty() ? "no version" : text) << "\n";
  }
  return missing > 0 ? 1 : 0;
}

int remote_probe(const RemoteArgs& a) {
  const StopSignals stop;
  dds::ParticipantOptions o;
  o.domain_id = a.domain_id;
  o.partition = a.partition;
  o.profile_file = a.profile_file;
  o.profile = a.profile;
  o.name = "coflow_probe";
  o.topic_prefix = "coflow_probe/";  // never a flying team's topics
  dds::Participant p(o);
  dds::Waiter waiter;
  dds::Reader<decltype(dds::kMissionTopic)> reader(p, dds::kMissionTopic, &waiter);
  dds::Writer<decltype(dds::kMissionTopic)> writer(p, dds::kMissionTopic);
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(1000 * a.timeout_s));
  const auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(until -
                                                                 std::chrono::steady_clock::now());
  };
  // Both directions: our writer matched their readers, our reader their writers.
  bool ok = writer.wait_matched(a.expect, std::max(std::chrono::milliseconds(0), left()), waiter);
  while (ok && reader.matched() < a.expect) {
    const auto seen = waiter.generation();
    if (reader.matched() >= a.expect) break;
    if (!waiter.wait_until(seen, until) && reader.matched() < a.expect) ok = false;
  }
  std::cout << (ok ? "seen " : "missing ") << std::min(writer.matched(), reader.matched()) << " of "
            << a.expect << std::endl;
  // Stay discoverable until the launcher has heard every computer (stdin closes).
  pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {stop.fd(), POLLIN, 0}};
  char buf[256];
  for (;;) {
    const int r = ::poll(fds, 2, static_cast<int>(std::max<long long>(0, left().count())));
    if (r <= 0 || fds[1].revents != 0) break;
    if (::read(STDIN_FILENO, buf, sizeof buf) <= 0) break;
  }
  return ok ? 0 : 1;
}

int remote_clock() {
  std::string line;
  while (std::getline(std::cin, line)) {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    std::cout << static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec << std::endl;
  }
  return 0;
}

}  // namespace coflow::tools
