// `coflow launch`: a team across its onboard computers over OpenSSH (launch.hpp).
#include <fcntl.h>
#include <openssl/evp.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/node/context.hpp"
#include "coflow/runtime/child_process.hpp"
#include "coflow/version.hpp"
#include "launch.hpp"
#include "launcher.hpp"
#include "out_dir.hpp"
#include "remote.hpp"
#include "run_registry.hpp"
#include "scenario_check.hpp"
#include "summaries.hpp"
#include "team.hpp"

namespace coflow::tools {

namespace fs = std::filesystem;
using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

namespace {

// ---------------------------------------------------------------- small helpers

std::string sha256_hex(const std::string& bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(bytes.data(), bytes.size(), md, &n, EVP_sha256(), nullptr);
  static const char* kHex = "0123456789abcdef";
  std::string s;
  for (unsigned int i = 0; i < n; ++i) {
    s += kHex[md[i] >> 4];
    s += kHex[md[i] & 15];
  }
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One word for the remote user's shell (ssh hands the command line to it).
std::string shq(const std::string& s) {
  const bool plain =
      !s.empty() &&
      s.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./:=@%+,-") ==
          std::string::npos;
  if (plain) return s;
  std::string out = "'";
  for (const char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + shq(a);
  return s;
}

std::string which(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const fs::path p = fs::path(d.empty() ? "." : d) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "/usr/bin/" + name;
}

std::string fmt_s(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

double now_s() {
  return std::chrono::duration<double>(SteadyClock::now().time_since_epoch()).count();
}

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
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

// A failure of one computer, said in one line.
struct PreflightError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------- ssh

class Ssh {
 public:
  Ssh(const Team& t, const Computer& c) : t_(t), c_(c) {}

  std::vector<std::string> common(bool scp) const {
    std::vector<std::string> v;
    if (!t_.ssh_config.empty()) v.insert(v.end(), {"-F", t_.ssh_config});
    v.insert(v.end(),
             {"-o", "BatchMode=yes", "-o",
              "ConnectTimeout=" +
                  std::to_string(std::max(1, static_cast<int>(std::lround(t_.connect_timeout_s)))),
              // A link that stops answering is found in ~6 s (the remote side has its
              // sshd's ClientAlive settings: docs/deployment.md).
              "-o", "ServerAliveInterval=2", "-o", "ServerAliveCountMax=3"});
    for (const std::string& o : t_.ssh_options) v.insert(v.end(), {"-o", o});
    if (c_.ssh.port != 0) v.insert(v.end(), {scp ? "-P" : "-p", std::to_string(c_.ssh.port)});
    if (!c_.ssh.key.empty()) v.insert(v.end(), {"-i", c_.ssh.key, "-o", "IdentitiesOnly=yes"});
    return v;
  }
  std::string destination() const {
    if (!c_.ssh.alias.empty()) return c_.ssh.alias;
    return c_.ssh.user.empty() ? c_.ssh.host : c_.ssh.user + "@" + c_.ssh.host;
  }
  // ssh ... <destination> -- <command line>; -T: no terminal (the lifeline is stdin).
  std::vector<std::string> command(const std::vector<std::string>& remote_argv) const {
    std::vector<std::string> v = {"-T"};
    const auto c = common(false);
    v.insert(v.end(), c.begin(), c.end());
    v.insert(v.end(), {destination(), "--", shell_line(remote_argv)});
    return v;
  }
  // The same with a command line for the remote shell as it is (only plain words in it).
  std::vector<std::string> shell(const std::string& line) const {
    std::vector<std::string> v = {"-T"};
    const auto c = common(false);
    v.insert(v.end(), c.begin(), c.end());
    v.insert(v.end(), {destination(), "--", line});
    return v;
  }
  std::vector<std::string> scp(const std::vector<std::string>& from, const std::string& to) const {
    std::vector<std::string> v = {"-q", "-B", "-r"};
    const auto c = common(true);
    v.insert(v.end(), c.begin(), c.end());
    v.insert(v.end(), from.begin(), from.end());
    v.push_back(to);
    return v;
  }
  std::string remote(const std::string& path) const { return destination() + ":" + path; }
  std::string described() const {
    if (!c_.ssh.alias.empty()) return "ssh alias " + c_.ssh.alias;
    return destination() + (c_.ssh.port != 0 ? ":" + std::to_string(c_.ssh.port) : "");
  }

 private:
  const Team& t_;
  const Computer& c_;
};

// A program run to its end with its output captured, bounded in time, stopped by a stop signal.
struct Captured {
  int code{-1};     // exit status; 255: ssh could not connect (or the session broke)
  std::string out;  // stdout and stderr
  bool timed_out{false};
  int signal{0};  // a stop signal that came meanwhile
};

Captured capture(const std::string& path, const std::vector<std::string>& args, double timeout_s,
                 const StopSignals& stop) {
  Captured r;
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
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
  const double until = now_s() + timeout_s;
  char buf[4096];
  bool open = true;
  while (open) {
    const int left_ms = static_cast<int>(std::max(0.0, 1000 * (until - now_s())));
    pollfd fds[2] = {{out[0], POLLIN, 0}, {stop.fd(), POLLIN, 0}};
    const int n = ::poll(fds, 2, left_ms);
    if (n == 0) {
      r.timed_out = true;
      break;
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[1].revents != 0 && (r.signal = stop.take()) != 0) break;
    if (fds[0].revents != 0) {
      const ssize_t k = ::read(out[0], buf, sizeof buf);
      if (k > 0 && r.out.size() < (1u << 20)) r.out.append(buf, static_cast<std::size_t>(k));
      if (k == 0 || (k < 0 && errno != EINTR)) open = false;
    }
  }
  ::close(out[0]);
  if (r.timed_out) r.out += "\n(no answer in " + fmt_s(timeout_s) + " s)";
  if (r.timed_out || r.signal != 0) {
    child->stop(std::chrono::milliseconds(1000));
  } else {
    child->wait();
  }
  const int st = child->status();
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// An ssh session kept open: its stdin is ours to write and to close, its output ours to read.
struct Session {
  std::string label;     // "uav1/agent 1"
  std::string log_name;  // "uav1.agent_1"
  const Computer* computer{nullptr};
  TeamProcess process;
  std::unique_ptr<runtime::ChildProcess> ssh;
  int in_w{-1}, out_r{-1};
  std::string partial;
  std::string last_line;  // of the process's own output
  std::string end;        // the wrapper's "exited with status 0" / "killed by SIGKILL"
  bool up{false}, done{false}, reported{false};
  int code{-1};
  double done_at{0.0};
  std::ofstream raw;

  void open(const std::string& ssh_path, const std::vector<std::string>& args) {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0)
      throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
    if (::pipe2(out, O_CLOEXEC) != 0) {
      ::close(in[0]);
      ::close(in[1]);
      throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
    }
    runtime::SpawnOptions so;
    so.stdin_fd = in[0];
    so.stdout_fd = out[1];
    try {
      ssh = std::make_unique<runtime::ChildProcess>(ssh_path, args, so);
    } catch (...) {
      for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
      throw;
    }
    ::close(in[0]);
    ::close(out[1]);
    in_w = in[1];
    out_r = out[0];
    // A write to a session that ended must not kill the launcher.
    ::fcntl(in_w, F_SETFL, O_NONBLOCK);
  }
  void close_stdin() {
    if (in_w >= 0) ::close(in_w);
    in_w = -1;
  }
  // Reads what is there; appends whole lines to `lines`. False at the end of the output.
  bool read_some(std::vector<std::string>& lines) {
    char buf[8192];
    const ssize_t k = ::read(out_r, buf, sizeof buf);
    if (k < 0 && errno == EINTR) return true;
    if (k <= 0) {
      if (!partial.empty()) lines.push_back(partial);
      partial.clear();
      ::close(out_r);
      out_r = -1;
      return false;
    }
    partial.append(buf, static_cast<std::size_t>(k));
    for (auto nl = partial.find('\n'); nl != std::string::npos; nl = partial.find('\n')) {
      std::string line = partial.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(line);
      partial.erase(0, nl + 1);
    }
    return true;
  }
  // The next line, waiting up to `until` (steady seconds); false at the end or time-out.
  bool next_line(std::string& line, double until) {
    std::vector<std::string> got;
    while (queue.empty() && out_r >= 0) {
      pollfd p{out_r, POLLIN, 0};
      const int n = ::poll(&p, 1, static_cast<int>(std::max(0.0, 1000 * (until - now_s()))));
      if (n == 0) return false;
      if (n < 0 && errno == EINTR) continue;
      got.clear();
      read_some(got);
      queue.insert(queue.end(), got.begin(), got.end());
    }
    if (queue.empty()) return false;
    line = queue.front();
    queue.erase(queue.begin());
    return true;
  }
  void finish(double grace_s) {
    close_stdin();
    if (ssh && !ssh->wait(std::chrono::milliseconds(static_cast<int>(1000 * grace_s)))) {
      ssh->stop(std::chrono::milliseconds(1000));
    }
    if (out_r >= 0) ::close(out_r);
    out_r = -1;
  }
  ~Session() {
    close_stdin();
    if (ssh && !ssh->exited()) ssh->stop(std::chrono::milliseconds(1000));
    if (out_r >= 0) ::close(out_r);
  }
  std::vector<std::string> queue;
};

// ---------------------------------------------------------------- the plan

struct Shipped {
  std::string local;   // what is copied
  std::string remote;  // <work>/files/<sha256>/<name>
  std::string key;     // <sha256>/<name>
};

struct ComputerPlan {
  const Computer* c{nullptr};
  std::unique_ptr<Ssh> ssh;
  Shipped scenario, profile;
  std::string run_dir;  // <work>/runs/<id>
  std::vector<std::pair<TeamProcess, std::vector<std::string>>>
      commands;  // remote argv per process
};

Shipped ship(const std::string& local, const std::string& content, const Computer& c,
             const std::string& name) {
  const std::string key = sha256_hex(content) + "/" + name;
  return {local, c.work + "/files/" + key, key};
}

std::string file_safe(const std::string& s) {
  std::string out;
  for (const char ch : s)
    out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')
               ? ch
               : '_';
  return out;
}

// ---------------------------------------------------------------- pre-flight

void check_versions(const ComputerPlan& p, const std::string& ssh_path, double timeout_s,
                    const StopSignals& stop) {
  const Computer& c = *p.c;
  std::vector<std::string> argv = {c.bin("coflow"), "remote", "versions"};
  std::set<std::string> bins;
  for (const TeamProcess& tp : c.processes) bins.insert(c.bin(tp.binary()));
  argv.insert(argv.end(), bins.begin(), bins.end());
  const Captured r = capture(ssh_path, p.ssh->command(argv), timeout_s, stop);
  if (r.signal != 0) throw PreflightError("stopped by a signal");
  if (r.timed_out)
    throw PreflightError(c.name + ": unreachable: no answer over ssh (" + p.ssh->described() +
                         ") in " + std::to_string(static_cast<int>(timeout_s)) + " s");
  if (r.code == 255)
    throw PreflightError(c.name + ": unreachable over ssh (" + p.ssh->described() +
                         "): " + last_nonempty_line(r.out));
  if (r.code == 127 || r.code == 126)
    throw PreflightError(c.name + ": no coflow at " + c.bin("coflow") + " (install: " + c.install +
                         ")");
  std::stringstream in(r.out);
  std::string line;
  bool saw_self = false;
  while (std::getline(in, line)) {
    if (line.rfind("coflow: ", 0) == 0) {
      saw_self = true;
      const std::string v = line.substr(8);
      if (v != COFLOW_VERSION_LINE)
        throw PreflightError(c.name + ": " + c.bin("coflow") + " is '" + v +
                             "', this launcher is '" + COFLOW_VERSION_LINE + "'");
      continue;
    }
    const auto colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string bin = line.substr(0, colon), v = line.substr(colon + 2);
    if (v == "missing") throw PreflightError(c.name + ": " + bin + " is missing");
    if (v != COFLOW_VERSION_LINE)
      throw PreflightError(c.name + ": " + bin + " is '" + v + "', this launcher is '" +
                           COFLOW_VERSION_LINE + "'");
  }
  if (!saw_self || r.code != 0)
    throw PreflightError(c.name + ": " + c.bin("coflow") +
                         " remote versions failed: " + last_nonempty_line(r.out));
  // Each computer's installed version by name (its .deb or install prefix), as it answered.
  std::cerr << "coflow launch: pre-flight: " << c.name << ": " << COFLOW_VERSION_LINE << " in "
            << c.install << " (coflow and " << bins.size() << " binaries)\n";
}

// Copies what the computer does not have yet; returns how many files went.
int copy_files(const ComputerPlan& p, const std::string& ssh_path, const std::string& scp_path,
               double timeout_s, const StopSignals& stop) {
  const Computer& c = *p.c;
  // One round trip: make the folders, list what is there.
  const std::string list = "mkdir -p " + shq(c.work + "/files") + " " + shq(p.run_dir + "/logs") +
                           " && cd " + shq(c.work + "/files") +
                           " && find . -mindepth 2 -maxdepth 2 -type f";
  const Captured r = capture(ssh_path, p.ssh->shell(list), timeout_s, stop);
  if (r.code != 0)
    throw PreflightError(c.name + ": cannot make " + c.work + ": " + last_nonempty_line(r.out));
  std::set<std::string> have;
  std::stringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("./", 0) == 0) have.insert(line.substr(2));
  }
  int copied = 0;
  for (const Shipped* s : {&p.scenario, &p.profile}) {
    if (have.count(s->key) != 0) continue;
    // Under a temporary name first, then renamed: a half-copied file never has the name.
    const std::string tmp =
        c.work + "/files/.incoming-" + std::to_string(getpid()) + "-" + std::to_string(copied);
    Captured cp = capture(scp_path, p.ssh->scp({s->local}, p.ssh->remote(tmp)), timeout_s, stop);
    if (cp.code != 0)
      throw PreflightError(c.name + ": cannot copy " + s->local + ": " +
                           last_nonempty_line(cp.out));
    const std::string dir = s->remote.substr(0, s->remote.rfind('/'));
    cp = capture(ssh_path,
                 p.ssh->shell("mkdir -p " + shq(dir) + " && mv " + shq(tmp) + " " + shq(s->remote)),
                 timeout_s, stop);
    if (cp.code != 0)
      throw PreflightError(c.name + ": cannot place " + s->remote + ": " +
                           last_nonempty_line(cp.out));
    ++copied;
  }
  return copied;
}

void check_scenario_there(const ComputerPlan& p, const std::string& ssh_path, double timeout_s,
                          const StopSignals& stop) {
  const Computer& c = *p.c;
  const Captured r =
      capture(ssh_path, p.ssh->command({c.bin("coflow"), "check", "--scenario", p.scenario.remote}),
              timeout_s, stop);
  if (r.code != 0)
    throw PreflightError(
        c.name + ": the scenario does not pass coflow check there: " + last_nonempty_line(r.out));
}

// Every computer's probe at once: each must discover all the others with its profile.
void probe_discovery(std::vector<ComputerPlan>& plans, const Team& team,
                     const std::string& ssh_path, const std::string& partition,
                     const StopSignals& stop) {
  if (plans.size() < 2) return;
  std::vector<std::unique_ptr<Session>> probes;
  const int expect = static_cast<int>(plans.size()) - 1;
  for (ComputerPlan& p : plans) {
    auto s = std::make_unique<Session>();
    s->computer = p.c;
    s->open(ssh_path,
            p.ssh->command({p.c->bin("coflow"), "remote", "probe", "--profile-file",
                            p.profile.remote, "--profile", p.c->profile_name, "--domain",
                            std::to_string(team.domain_id), "--partition", partition, "--expect",
                            std::to_string(expect), "--timeout", fmt_s(team.probe_timeout_s)}));
    probes.push_back(std::move(s));
  }
  const double until = now_s() + team.probe_timeout_s + team.connect_timeout_s + 2.0;
  std::string failure;
  for (auto& s : probes) {
    std::string line, said;
    bool seen = false;
    while (s->next_line(line, until)) {
      if (line.rfind("seen ", 0) == 0) {
        seen = true;
        break;
      }
      said = line;
      if (line.rfind("missing ", 0) == 0) break;
    }
    if (!seen && failure.empty()) {
      const std::string what = said.rfind("missing ", 0) == 0
                                   ? "saw " + said.substr(8) + " other computers in " +
                                         std::to_string(static_cast<int>(team.probe_timeout_s)) +
                                         " s"
                                   : (said.empty() ? "no answer" : said);
      failure = s->computer->name + ": DDS discovery with profile " + s->computer->profile_name +
                " (" + fs::path(s->computer->profile_file).filename().string() + ", address " +
                s->computer->address + "): " + what;
    }
    if (stop.take() != 0) failure = "stopped by a signal";
  }
  for (auto& s : probes) s->finish(3.0);
  if (!failure.empty()) throw PreflightError(failure);
}

struct ClockOffset {
  double offset_ms{0.0};
  double round_trip_ms{0.0};
};

// Offsets of the computer's CLOCK_REALTIME from ours: the reply of the fastest of a few
// round trips over one ssh session, taken to be stamped halfway through it.
ClockOffset measure_clock(const ComputerPlan& p, const std::string& ssh_path, double timeout_s) {
  Session s;
  s.open(ssh_path, p.ssh->command({p.c->bin("coflow"), "remote", "clock"}));
  ClockOffset best{0.0, 1e300};
  const double until = now_s() + timeout_s + 5.0;
  for (int i = 0; i < 8; ++i) {
    const std::int64_t t0 = realtime_ns();
    if (::write(s.in_w, "\n", 1) != 1) break;
    std::string line;
    if (!s.next_line(line, until)) break;
    const std::int64_t t1 = realtime_ns();
    char* end = nullptr;
    const long long remote = std::strtoll(line.c_str(), &end, 10);
    if (end == line.c_str()) break;
    const double rtt_ms = 1e-6 * static_cast<double>(t1 - t0);
    if (rtt_ms < best.round_trip_ms)
      best = {1e-6 * (static_cast<double>(remote) - 0.5 * static_cast<double>(t0 + t1)), rtt_ms};
  }
  s.finish(3.0);
  if (best.round_trip_ms > 1e299)
    throw PreflightError(p.c->name + ": cannot read its clock over ssh");
  return best;
}

// ---------------------------------------------------------------- flying

std::string run_id(const std::string& name) {
  timespec ts{};
  clock_gettime(CLOCK_BOOTTIME, &ts);
  return name + "." + std::to_string(getpid()) + "." +
         std::to_string(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec);
}

std::string signal_name(int sig) {
  return sig == SIGHUP ? "SIGHUP" : sig == SIGINT ? "SIGINT" : "SIGTERM";
}

class Flight {
 public:
  Flight(std::vector<std::unique_ptr<Session>>& s, const LaunchArgs& a, const fs::path& out,
         const StopSignals& stop)
      : sessions_(s), a_(a), stop_(stop), team_log_(out / "logs" / "team.log") {}

  // Supervises until the master ends, the launcher is stopped or the time is up. "" when
  // the flight ended as it should.
  std::string run() {
    Session* master = nullptr;
    for (auto& s : sessions_) {
      if (s->process.kind == TeamProcess::Kind::kSim) master = s.get();
    }
    if (master == nullptr) {
      for (auto& s : sessions_) {
        if (s->process.kind == TeamProcess::Kind::kPlanner) master = s.get();
      }
    }
    double last_progress = -1.0;
    const double start = now_s();
    for (;;) {
      std::vector<pollfd> fds;
      std::vector<std::pair<Session*, bool>> who;  // session, true: output / false: exit
      fds.push_back({stop_.fd(), POLLIN, 0});
      who.push_back({nullptr, false});
      for (auto& s : sessions_) {
        if (s->out_r >= 0) {
          fds.push_back({s->out_r, POLLIN, 0});
          who.push_back({s.get(), true});
        } else if (!s->done && s->ssh->pidfd() >= 0) {
          fds.push_back({s->ssh->pidfd(), POLLIN, 0});
          who.push_back({s.get(), false});
        }
      }
      const int n = ::poll(fds.data(), fds.size(), 1000);
      if (n < 0 && errno != EINTR) return "poll: " + std::string(std::strerror(errno));
      for (std::size_t i = 0; n > 0 && i < fds.size(); ++i) {
        if (fds[i].revents == 0) continue;
        if (who[i].first == nullptr) {
          if (const int sig = stop_.take(); sig != 0 && !stopping_)
            begin_stop("stopped by " + signal_name(sig));
          continue;
        }
        Session* s = who[i].first;
        if (who[i].second) {
          std::vector<std::string> lines;
          s->read_some(lines);
          for (const std::string& l : lines) line_of(*s, l);
        }
      }
      for (auto& s : sessions_) {
        if (s->done || s->out_r >= 0 || !s->ssh->reap()) continue;
        s->done = true;
        s->done_at = now_s();
        const int st = s->ssh->status();
        s->code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        judge(*s, s.get() == master);
      }
      // A clean exit ahead of the master's is the end of the run seen first; past the
      // grace it is a process that left early.
      for (auto& s : sessions_) {
        if (s->done && s->code == 0 && !s->reported && !master_done_ && !stopping_ &&
            now_s() - s->done_at > a_.grace_s && s.get() != master)
          lost(*s, "stopped before the run ended");
      }
      bool all_done = true;
      for (auto& s : sessions_) all_done = all_done && s->done;
      if (all_done) break;
      if (stopping_ && now_s() > stop_deadline_) {
        for (auto& s : sessions_) {
          if (!s->done) s->ssh->signal(SIGTERM);  // the session ends: the computer stops it too
        }
        stop_deadline_ = now_s() + 1e9;
      }
      if (!stopping_ && now_s() - start > a_.timeout_s)
        begin_stop("the flight took longer than " + std::to_string(static_cast<int>(a_.timeout_s)) +
                   " s");
      if (!a_.verbose && now_s() - last_progress >= 1.0) {
        last_progress = now_s();
        progress(last_progress - start);
      }
    }
    std::fprintf(stderr, "\n");
    return failure_;
  }

 private:
  void line_of(Session& s, const std::string& line) {
    const std::string tag = kRemoteTag;
    if (line.rfind(tag, 0) == 0) {
      const std::string what = line.substr(tag.size());
      if (what.rfind("pid ", 0) == 0) s.up = true;
      if (what.rfind("exited ", 0) == 0 || what.rfind("killed ", 0) == 0 ||
          what.rfind("cannot start", 0) == 0)
        s.end = what;
    } else if (!line.empty()) {
      s.last_line = line;
    }
    team_log_ << s.label << ": " << line << "\n";
    team_log_.flush();
    s.raw << line << "\n";
    s.raw.flush();
    if (a_.verbose) std::fprintf(stderr, "%s: %s\n", s.label.c_str(), line.c_str());
  }
  void judge(Session& s, bool is_master) {
    const bool clean = s.code == 0;
    if (is_master && clean) {
      master_done_ = true;
      if (!stopping_) begin_stop("");  // the run is over: everyone else is told to stop
      return;
    }
    if (clean && (master_done_ || stopping_)) return;
    if (clean) return;      // judged after the grace (run())
    if (stopping_) return;  // told to stop; how it went is in its log
    if (s.end.empty() && s.code == 255) {
      lost(s, "lost the ssh session to " + s.computer->name +
                  (s.last_line.empty() ? "" : " (" + s.last_line + ")"));
      // A lost session stops everything: nothing flies without its launcher.
      if (!stopping_) begin_stop("");
      return;
    }
    lost(s, s.end.empty() ? "ended with status " + std::to_string(s.code) : s.end);
    if (is_master && !stopping_) begin_stop("");  // without the master nothing moves
  }
  void lost(Session& s, const std::string& why) {
    s.reported = true;
    const std::string line = "lost " + s.label + ": " + why +
                             (s.last_line.empty() || why.find(s.last_line) != std::string::npos
                                  ? ""
                                  : " (last line: " + s.last_line + ")");
    std::fprintf(stderr, "\rcoflow launch: %s\n", line.c_str());  // at once, on its own line
    team_log_ << "coflow launch: " << line << "\n";
    team_log_.flush();
    if (failure_.empty()) failure_ = line;
  }
  void begin_stop(const std::string& why) {
    if (!why.empty() && failure_.empty()) failure_ = why;
    stopping_ = true;
    for (auto& s : sessions_) s->close_stdin();  // the lifeline: each computer stops its process
    stop_deadline_ = now_s() + a_.grace_s + 3.0;
  }
  void progress(double elapsed_s) {
    int up = 0, lost = 0;
    for (auto& s : sessions_) {
      up += s->up && !s->done ? 1 : 0;
      lost += s->reported ? 1 : 0;
    }
    std::fprintf(stderr, "\rcoflow launch: %6.1f s  %d/%zu processes up%s%s ", elapsed_s, up,
                 sessions_.size(), lost > 0 ? ", lost " : "",
                 lost > 0 ? std::to_string(lost).c_str() : "");
    std::fflush(stderr);
  }

  std::vector<std::unique_ptr<Session>>& sessions_;
  const LaunchArgs& a_;
  const StopSignals& stop_;
  std::ofstream team_log_;
  bool stopping_{false}, master_done_{false};
  double stop_deadline_{0.0};
  std::string failure_;
};

}  // namespace

int launch_units(const LaunchArgs& a, const Team& team, std::vector<ComputerPlan>& plans,
                 const std::map<std::string, std::string>& rendered);

int launch(const LaunchArgs& a) {
  const StopSignals stop;  // first: before any thread exists
  const std::string me = "coflow launch: ";
  if (!a.security_dir.empty() && a.security_dir.front() != '/') {
    std::cerr << me << "--security " << a.security_dir
              << ": must be an absolute path (the folder on every computer)\n";
    return 2;
  }
  Team team;
  check::CheckedScenario checked;
  try {
    team = load_team(a.team);
    checked = check::check_scenario_file(a.scenario);
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  const scenario::Scenario& sc = checked.scenario;
  if (const std::string why =
          check_team_against(team, sc.team.agents, checked.uses_bridge, a.clock);
      !why.empty()) {
    std::cerr << why << "\n";
    return 2;
  }
  for (const Computer& c : team.computers) {
    if (!c.flight_controller_address.empty() && !a.security_dir.empty()) {
      // Its second participant would need an identity of its own.
      std::cerr << team.file << ": computers: " << c.name
                << ": flight_controller_address: not with --security (a rehearsal's split of "
                   "the simulator's traffic)\n";
      return 2;
    }
  }
  const std::string name = a.name.empty() ? "launch-" + std::to_string(getpid()) : a.name;
  if (const std::string why = check_run_name(name); !why.empty()) {
    std::cerr << me << "--name: " << why << "\n";
    return 2;
  }
  const std::string id = run_id(name);
  const std::string partition = "coflow/" + id;
  const std::string scenario_text = slurp(a.scenario);
  const std::string scenario_name = file_safe(fs::path(a.scenario).filename().string());

  std::vector<ComputerPlan> plans;
  std::map<std::string, std::string> rendered;  // computer -> profile text
  for (const Computer& c : team.computers) {
    ComputerPlan p;
    p.c = &c;
    p.ssh = std::make_unique<Ssh>(team, c);
    p.scenario = ship(fs::absolute(a.scenario).string(), scenario_text, c, scenario_name);
    rendered[c.name] = render_profile(slurp(c.profile_file), team, c);
    p.profile = ship("", rendered[c.name], c, c.name + ".xml");

    p.run_dir = c.work + "/runs/" + id;
    for (const TeamProcess& tp : c.processes) {
      std::vector<std::string> cmd = {c.bin("coflow"),
                                      "remote",
                                      "exec",
                                      "--log",
                                      p.run_dir + "/logs/" + tp.name() + ".log",
                                      "--grace",
                                      fmt_s(a.grace_s)};
      if (a.detach) cmd.push_back("--detach");
      cmd.insert(cmd.end(),
                 {"--", c.bin(tp.binary()), "--scenario", p.scenario.remote, "--out", p.run_dir,
                  "--clock", a.clock, "--domain", std::to_string(team.domain_id), "--partition",
                  partition, "--profile-file", p.profile.remote, "--profile", c.profile_name});
      if (tp.kind == TeamProcess::Kind::kAgent)
        cmd.insert(cmd.end(), {"--id", std::to_string(tp.id)});
      if (tp.kind == TeamProcess::Kind::kSim && !c.flight_controller_address.empty())
        cmd.insert(cmd.end(), {"--flight-controller-address", c.flight_controller_address});
      // Each process finds its own identity in the folder by its name (agent_2, planner, ...).
      if (!a.security_dir.empty()) cmd.insert(cmd.end(), {"--security", a.security_dir});
      p.commands.emplace_back(tp, cmd);
    }
    plans.push_back(std::move(p));
  }
  if (!a.install_units.empty()) {
    LaunchArgs with_stop = a;
    with_stop.stop = &stop;
    return launch_units(with_stop, team, plans, rendered);
  }
  const std::string ssh_path = which("ssh"), scp_path = which("scp");
  if (a.dry_run) {
    std::cout << "team " << team.name << " (" << team.file << "), scenario " << sc.name
              << ", clock " << a.clock << ", domain " << team.domain_id << "\n";
    for (const ComputerPlan& p : plans) {
      std::cout << p.c->name << " (" << p.ssh->described() << ", install " << p.c->install
                << ", address " << p.c->address << ")\n";
      std::cout << "  copy " << p.scenario.local << " -> " << p.scenario.remote << "\n";
      std::cout << "  copy " << p.c->profile_file << " (rendered) -> " << p.profile.remote << "\n";
      std::vector<std::string> ssh_argv = p.ssh->command({});
      ssh_argv.resize(ssh_argv.size() - 1);  // without the (empty) command line
      std::cout << "  over: " << ssh_path << " " << shell_line(ssh_argv) << " <command>\n";
      for (const auto& [tp, cmd] : p.commands)
        std::cout << "  " << tp.label() << ": " << shell_line(cmd) << "\n";
    }
    return 0;
  }
  const fs::path out = a.out;
  if (const std::string why = prepare_out_dir(out, OutKind::kLaunch); !why.empty()) {
    std::cerr << me << "--out " << why << "\n";
    return 2;
  }
  fs::create_directories(out / "profiles");
  for (ComputerPlan& p : plans) {
    p.profile.local = (out / "profiles" / (p.c->name + ".xml")).string();
    std::ofstream(p.profile.local, std::ios::binary) << rendered[p.c->name];
  }

  // Pre-flight: nothing starts unless every computer passes every check.
  // A loaded computer may take long to answer a command; a dead one is found by ConnectTimeout.
  const double t_s = team.connect_timeout_s + 60.0;
  json offsets = json::object();
  int copied = 0;
  try {
    for (const ComputerPlan& p : plans) check_versions(p, ssh_path, t_s, stop);
    std::cerr << me << "pre-flight: " << plans.size() << " computers reachable, all "
              << COFLOW_VERSION_LINE << "\n";
    for (const ComputerPlan& p : plans) copied += copy_files(p, ssh_path, scp_path, t_s, stop);
    for (const ComputerPlan& p : plans) check_scenario_there(p, ssh_path, t_s, stop);
    std::cerr << me << "pre-flight: scenario valid on every computer (" << copied
              << " files copied, the rest unchanged)\n";
    probe_discovery(plans, team, ssh_path, partition + "/probe", stop);
    if (plans.size() > 1)
      std::cerr << me << "pre-flight: DDS discovery between every pair of computers\n";
    for (const ComputerPlan& p : plans) {
      const ClockOffset o = measure_clock(p, ssh_path, t_s);
      offsets[p.c->name] = {{"offset_ms", o.offset_ms}, {"round_trip_ms", o.round_trip_ms}};
      const bool warn = std::abs(o.offset_ms) > team.max_clock_offset_ms + 0.5 * o.round_trip_ms;
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s: clock offset %+.2f ms (round trip %.2f ms)%s",
                    p.c->name.c_str(), o.offset_ms, o.round_trip_ms, warn ? "" : "");
      if (warn) {
        std::cerr << me << "warning: " << buf << ", above " << team.max_clock_offset_ms
                  << " ms: wall-clock stamps cross computers (docs/deployment.md: clocks)\n";
      } else {
        std::cerr << me << "pre-flight: " << buf << "\n";
      }
    }
  } catch (const PreflightError& e) {
    std::cerr << me << "pre-flight: " << e.what() << "\n";
    return 1;
  }
  if (stop.take() != 0) {
    std::cerr << me << "stopped before anything started\n";
    return 1;
  }

  RunRecord rec;
  rec.name = name;
  rec.domain_id = team.domain_id;
  rec.partition = partition;
  rec.out_dir = fs::absolute(out).string();
  rec.scenario = fs::absolute(a.scenario).string();
  rec.clock = a.clock;
  rec.pid = getpid();
  std::unique_ptr<RunRegistration> registration;
  try {
    registration = std::make_unique<RunRegistration>(rec);
  } catch (const std::exception& e) {
    std::cerr << me << e.what() << "\n";
    return 2;
  }

  fs::create_directories(out / "logs");
  std::vector<std::unique_ptr<Session>> sessions;
  for (ComputerPlan& p : plans) {
    for (const auto& [tp, cmd] : p.commands) {
      auto s = std::make_unique<Session>();
      s->computer = p.c;
      s->process = tp;
      s->label = p.c->name + "/" + tp.label();
      s->log_name = p.c->name + "." + tp.name();
      s->raw.open(out / "logs" / (s->log_name + ".log"));
      s->open(ssh_path, p.ssh->command(cmd));
      sessions.push_back(std::move(s));
    }
  }
  std::cerr << me << name << ": " << sc.name << " on " << plans.size() << " computers, "
            << sessions.size() << " processes, clock " << a.clock << ", domain " << team.domain_id
            << ", logs in " << (out / "logs").string() << "\n";
  if (a.detach) {
    // Each session says the process is detached and ends; the computers keep flying.
    int failed = 0;
    for (auto& s : sessions) {
      std::string line, said;
      bool ok = false;
      while (s->next_line(line, now_s() + t_s)) {
        s->raw << line << "\n";
        if (line.find("detached pid ") != std::string::npos) ok = true;
        said = line;
      }
      s->finish(3.0);
      if (!ok) {
        std::cerr << me << s->label << ": did not start: " << said << "\n";
        ++failed;
      } else {
        std::cerr << me << s->label << ": " << said.substr(std::string(kRemoteTag).size())
                  << " (logs in " << s->computer->work << "/runs/" << id << "/logs)\n";
      }
    }
    return failed > 0 ? 1 : 0;
  }
  Flight flight(sessions, a, out, stop);
  const std::string failure = flight.run();
  sessions.clear();

  // Every computer's folder comes home: summaries, recordings, its own copy of the logs.
  fs::create_directories(out / "computers");
  std::vector<std::string> not_collected;
  for (const ComputerPlan& p : plans) {
    const fs::path dest = out / "computers" / p.c->name;
    std::error_code ec;
    fs::remove_all(dest, ec);
    const Captured r =
        capture(scp_path, p.ssh->scp({p.ssh->remote(p.run_dir)}, dest.string()), t_s, stop);
    if (r.code != 0) {
      not_collected.push_back(p.c->name);
      std::cerr << me << p.c->name << ": could not collect " << p.run_dir << ": "
                << last_nonempty_line(r.out) << "\n";
      continue;
    }
    for (const auto& e : fs::directory_iterator(dest, ec)) {
      if (e.is_regular_file())
        fs::copy_file(e.path(), out / e.path().filename(), fs::copy_options::overwrite_existing,
                      ec);
    }
  }
  json summary = merge_summaries(out, sc.team.agents);
  summary["run"] = name;
  summary["launch_id"] = id;
  summary["team"] = team.name;
  summary["clock"] = a.clock;
  summary["scenario"] = sc.name;
  summary["scenario_file"] = fs::absolute(a.scenario).string();
  summary["clock_offsets"] = offsets;
  json computers = json::object();
  for (const ComputerPlan& p : plans) {
    json procs = json::array();
    for (const auto& [tp, cmd] : p.commands) procs.push_back(tp.label());
    computers[p.c->name] = procs;
  }
  summary["computers"] = computers;
  if (!not_collected.empty()) summary["not_collected"] = not_collected;
  const bool reached = summary.value("reached", false);
  summary["reached"] = reached && failure.empty();
  if (!failure.empty()) summary["failure"] = failure;
  node::write_text_file((out / "summary.json").string(), summary.dump(2) + "\n");
  std::cout << summary.dump(2) << "\n";
  if (!failure.empty()) {
    std::cerr << me << "failed: " << failure << "\n";
    return 1;
  }
  if (!reached) {
    std::cerr << me << "the payload did not reach the goal\n";
    return 3;
  }
  return 0;
}

// systemd units for computers that start coflow at boot: one per process, on the wall
// clock (at boot nobody owns lockstep time), reading the content-addressed copies that the
// pre-flight has just put on each computer; the launcher stays out of the way after that.
int launch_units(const LaunchArgs& a, const Team& team, std::vector<ComputerPlan>& plans,
                 const std::map<std::string, std::string>& rendered) {
  const std::string me = "coflow launch: --install-units: ";
  const StopSignals& stop = *a.stop;
  const fs::path dir = a.install_units;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    std::cerr << me << dir.string()
              << ": is not empty; choose an empty or new folder (nothing was touched)\n";
    return 2;
  }
  fs::create_directories(dir / "profiles", ec);
  if (ec) {
    std::cerr << me << dir.string() << ": cannot be made (" << ec.message() << ")\n";
    return 2;
  }
  for (ComputerPlan& p : plans) {
    p.profile.local = (dir / "profiles" / (p.c->name + ".xml")).string();
    std::ofstream(p.profile.local, std::ios::binary) << rendered.at(p.c->name);
  }
  const std::string ssh_path = which("ssh"), scp_path = which("scp");
  const double t_s = team.connect_timeout_s + 60.0;
  try {
    for (const ComputerPlan& p : plans) check_versions(p, ssh_path, t_s, stop);
    for (const ComputerPlan& p : plans) copy_files(p, ssh_path, scp_path, t_s, stop);
    for (const ComputerPlan& p : plans) check_scenario_there(p, ssh_path, t_s, stop);
  } catch (const PreflightError& e) {
    std::cerr << "coflow launch: pre-flight: " << e.what() << "\n";
    return 1;
  }
  for (const ComputerPlan& p : plans) {
    const fs::path cdir = dir / p.c->name;
    fs::create_directories(cdir);
    for (const auto& [tp, cmd] : p.commands) {
      // The process's own command line, without the remote wrapper (systemd supervises).
      const auto dash = std::find(cmd.begin(), cmd.end(), "--");
      std::vector<std::string> exec(dash + 1, cmd.end());
      for (std::size_t i = 0; i + 1 < exec.size(); ++i) {
        if (exec[i] == "--clock") exec[i + 1] = "wall";
        if (exec[i] == "--out") exec[i + 1] = p.c->work + "/runs/boot";
        if (exec[i] == "--partition") exec[i + 1] = "coflow/" + team.name;
      }
      const std::string unit = "coflow-" + team.name + "-" + tp.name() + ".service";
      std::ofstream u(cdir / unit);
      u << "# Generated by coflow launch --install-units for team " << team.name << ", computer "
        << p.c->name << ".\n# Install: copy to /etc/systemd/system/ on " << p.c->name
        << ", then systemctl daemon-reload && systemctl enable --now " << unit << "\n"
        << "[Unit]\nDescription=coflow " << tp.label() << " (team " << team.name << ")\n"
        << "After=network-online.target\nWants=network-online.target\n\n[Service]\n";
      if (!p.c->ssh.user.empty()) u << "User=" << p.c->ssh.user << "\n";
      u << "ExecStartPre=/bin/mkdir -p " << p.c->work << "/runs/boot\nExecStart=";
      for (std::size_t i = 0; i < exec.size(); ++i) u << (i ? " " : "") << exec[i];
      u << "\nRestart=on-failure\n# SIGTERM stops a coflow process within one second with its log "
           "flushed.\n"
        << "KillSignal=SIGTERM\nTimeoutStopSec=3\n\n[Install]\nWantedBy=multi-user.target\n";
      std::cerr << "coflow launch: " << (cdir / unit).string() << "\n";
    }
  }
  return 0;
}

}  // namespace coflow::tools
