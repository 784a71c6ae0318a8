#include "session.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "flight/supervisor.hpp"

namespace coflow::tools {

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string last_nonempty_line(const std::string& text) {
  std::stringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) last = line;
  }
  return last;
}

namespace {

void make_pipe(int fds[2]) {
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// Reads `fd` into `r.out` until its end, `until_s`, or a stop signal.
void read_until(int fd, double until_s, const StopSource& stop, Captured& r) {
  char buf[4096];
  for (bool open = true; open;) {
    const int left_ms = static_cast<int>(std::max(0.0, 1000 * (until_s - steady_s())));
    pollfd fds[2] = {{fd, POLLIN, 0}, {stop.fd(), POLLIN, 0}};
    const int n = ::poll(fds, 2, left_ms);
    if (n == 0) {
      r.timed_out = true;
      return;
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[1].revents != 0 && (r.signal = stop.take()) != 0) return;
    if (fds[0].revents != 0) {
      const ssize_t k = ::read(fd, buf, sizeof buf);
      if (k > 0 && r.out.size() < (1u << 20)) r.out.append(buf, static_cast<std::size_t>(k));
      if (k == 0 || (k < 0 && errno != EINTR)) open = false;
    }
  }
}

}  // namespace

Captured capture(const std::string& path, const std::vector<std::string>& args, double timeout_s,
                 const StopSource& stop) {
  Captured r;
  int out[2];
  make_pipe(out);
  runtime::SpawnOptions so;
  so.stdout_fd = out[1];
  std::unique_ptr<runtime::ChildProcess> child;
  try {
    child = std::make_unique<runtime::ChildProcess>(path, args, so);
  } catch (...) {
    ::close(out[0]);
    ::close(out[1]);
    throw;
  }
  ::close(out[1]);
  read_until(out[0], steady_s() + timeout_s, stop, r);
  ::close(out[0]);
  if (r.timed_out) r.out += "\n(no answer in " + seconds(timeout_s) + " s)";
  if (r.timed_out || r.signal != 0) {
    child->stop(std::chrono::milliseconds(1000));
  } else {
    child->wait();
  }
  const int st = child->status();
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

void Session::open(const std::string& ssh_path, const std::vector<std::string>& args) {
  int in[2], out[2];
  make_pipe(in);
  try {
    make_pipe(out);
  } catch (...) {
    ::close(in[0]);
    ::close(in[1]);
    throw;
  }
  runtime::SpawnOptions so;
  so.stdin_fd = in[0];
  so.stdout_fd = out[1];
  try {
    ssh_ = std::make_unique<runtime::ChildProcess>(ssh_path, args, so);
  } catch (...) {
    for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
    throw;
  }
  ::close(in[0]);
  ::close(out[1]);
  in_w_ = in[1];
  out_r_ = out[0];
  // A write to a session that ended must not kill the launcher.
  ::fcntl(in_w_, F_SETFL, O_NONBLOCK);
}

void Session::close_stdin() {
  if (in_w_ >= 0) ::close(in_w_);
  in_w_ = -1;
}

bool Session::read_some(std::vector<std::string>& lines) {
  char buf[8192];
  const ssize_t k = ::read(out_r_, buf, sizeof buf);
  if (k < 0 && errno == EINTR) return true;
  if (k <= 0) {
    if (!partial_.empty()) lines.push_back(partial_);
    partial_.clear();
    ::close(out_r_);
    out_r_ = -1;
    return false;
  }
  partial_.append(buf, static_cast<std::size_t>(k));
  for (auto nl = partial_.find('\n'); nl != std::string::npos; nl = partial_.find('\n')) {
    std::string line = partial_.substr(0, nl);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
    partial_.erase(0, nl + 1);
  }
  return true;
}

bool Session::next_line(std::string& line, double until_s) {
  std::vector<std::string> got;
  while (queue_.empty() && out_r_ >= 0) {
    pollfd p{out_r_, POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(std::max(0.0, 1000 * (until_s - steady_s()))));
    if (n == 0) return false;
    if (n < 0 && errno == EINTR) continue;
    got.clear();
    read_some(got);
    queue_.insert(queue_.end(), got.begin(), got.end());
  }
  if (queue_.empty()) return false;
  line = queue_.front();
  queue_.erase(queue_.begin());
  return true;
}

void Session::finish(double grace_s) {
  close_stdin();
  if (ssh_ && !ssh_->wait(std::chrono::milliseconds(static_cast<int>(1000 * grace_s)))) {
    ssh_->stop(std::chrono::milliseconds(1000));
  }
  if (out_r_ >= 0) ::close(out_r_);
  out_r_ = -1;
}

Session::~Session() {
  close_stdin();
  if (ssh_ && !ssh_->exited()) ssh_->stop(std::chrono::milliseconds(1000));
  if (out_r_ >= 0) ::close(out_r_);
}

}  // namespace coflow::tools
