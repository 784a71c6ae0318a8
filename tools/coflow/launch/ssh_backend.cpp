#include "launch/ssh_backend.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>

#include "remote.hpp"

namespace coflow::tools {

SshBackend::SshBackend(std::vector<RemoteProcess> processes, std::string ssh_path,
                       const std::filesystem::path& log_dir, bool verbose)
    : p_(std::move(processes)),
      ssh_path_(std::move(ssh_path)),
      log_dir_(log_dir),
      verbose_(verbose),
      s_(p_.size()) {}

std::string SshBackend::start() {
  started_s_ = steady_s();
  std::filesystem::create_directories(log_dir_);
  team_log_.open(log_dir_ / "team.log");
  for (std::size_t i = 0; i < p_.size(); ++i) {
    s_[i].raw.open(log_dir_ / (p_[i].log_name() + ".log"));
    s_[i].session = std::make_unique<Session>();
    try {
      s_[i].session->open(ssh_path_, p_[i].ssh_args);
    } catch (const std::exception& e) {
      s_[i].session.reset();  // never started
      return p_[i].label() + ": " + e.what();
    }
  }
  return {};
}

void SshBackend::wait(double timeout_s, int stop_fd) {
  std::vector<pollfd> fds;
  std::vector<std::size_t> who;  // the session of fds[k + 1]
  fds.push_back({stop_fd, POLLIN, 0});
  for (std::size_t i = 0; i < s_.size(); ++i) {
    Session* s = s_[i].session.get();
    if (s == nullptr || s_[i].done) continue;
    // Its output until the end, then its ssh client's exit.
    fds.push_back({s->output_fd() >= 0 ? s->output_fd() : s->ssh().pidfd(), POLLIN, 0});
    who.push_back(i);
  }
  const int n = ::poll(fds.data(), fds.size(), static_cast<int>(1000 * timeout_s) + 1);
  for (std::size_t k = 1; n > 0 && k < fds.size(); ++k) {
    Session& s = *s_[who[k - 1]].session;
    if (fds[k].revents == 0 || s.output_fd() != fds[k].fd) continue;
    std::vector<std::string> lines;
    s.read_some(lines);
    for (const std::string& l : lines) line_of(who[k - 1], l);
  }
}

std::optional<ProcessEnd> SshBackend::ended(std::size_t i) {
  Watch& w = s_[i];
  if (w.session == nullptr) return ProcessEnd{false, "not started", false};
  if (!w.done) {
    if (w.session->output_fd() >= 0 || !w.session->ssh().reap()) return std::nullopt;
    w.done = true;
  }
  const int st = w.session->ssh().status();
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (code == 0) return ProcessEnd{true, w.end, false};
  // ssh's own 255 without the wrapper's last word: the session, not the process, ended.
  if (w.end.empty() && code == 255)
    return ProcessEnd{false, "lost the ssh session to " + p_[i].computer, true};
  // The remote wrapper ends with its process's status: 2 is a refusal (bad input).
  return ProcessEnd{false, w.end.empty() ? "ended with status " + std::to_string(code) : w.end,
                    false, code == 2};
}

void SshBackend::force_stop(std::size_t i) {
  // The session ends: the computer stops its process too.
  Watch& w = s_[i];
  if (w.session != nullptr && !w.done) w.session->ssh().signal(w.forced++ == 0 ? SIGTERM : SIGKILL);
}

int SshBackend::up_count() const {
  int up = 0;
  for (const Watch& w : s_) up += w.up && !w.done ? 1 : 0;
  return up;
}

void SshBackend::note(const std::string& line) {
  team_log_ << line << "\n";
  team_log_.flush();
}

void SshBackend::line_of(std::size_t i, const std::string& line) {
  Watch& w = s_[i];
  const std::string tag = kRemoteTag;
  if (line.rfind(tag, 0) == 0) {
    const std::string what = line.substr(tag.size());
    if (what.rfind("pid ", 0) == 0) w.up = true;
    if (what.rfind("restart: ", 0) == 0) {
      // "restart: killed by SIGKILL; started again (restart 1 of 5)"
      const std::string rest = what.substr(9);
      const std::string how = rest.substr(0, rest.find(';'));
      restarts_.push_back({p_[i].label(), how, steady_s() - started_s_, 2});
      int life = 1;
      for (const Restart& r : restarts_) life += r.label == p_[i].label() ? 1 : 0;
      restarts_.back().life = life;
      std::fprintf(stderr, "\rcoflow launch: lost %s: %s\n", p_[i].label().c_str(), rest.c_str());
    }
    if (what.rfind("exited ", 0) == 0 || what.rfind("killed ", 0) == 0 ||
        what.rfind("cannot start", 0) == 0)
      w.end = what;
  } else if (!line.empty()) {
    w.last_line = line;
  }
  note(p_[i].label() + ": " + line);
  w.raw << line << "\n";
  w.raw.flush();
  if (verbose_) std::fprintf(stderr, "%s: %s\n", p_[i].label().c_str(), line.c_str());
}

std::vector<std::string> SshBackend::detached(double timeout_s, std::vector<std::string>& said) {
  std::vector<std::string> why(s_.size());
  said.assign(s_.size(), "");
  for (std::size_t i = 0; i < s_.size(); ++i) {
    Watch& w = s_[i];
    std::string line;
    bool ok = false;
    while (w.session != nullptr && w.session->next_line(line, steady_s() + timeout_s)) {
      w.raw << line << "\n";
      if (line.find("detached pid ") != std::string::npos) ok = true;
      said[i] = line;
    }
    if (w.session != nullptr) w.session->finish(3.0);
    if (!ok) why[i] = "did not start: " + said[i];
  }
  return why;
}

}  // namespace coflow::tools
