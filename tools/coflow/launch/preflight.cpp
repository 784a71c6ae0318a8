#include "launch/preflight.hpp"

#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "coflow/version.hpp"
#include "flight/supervisor.hpp"
#include "launch/session.hpp"

namespace coflow::tools {

namespace fs = std::filesystem;

Reach reach_of(const Team& team, const StopSource& stop) {
  // A loaded computer may take long to answer a command; a dead one is found by ConnectTimeout.
  return {which("ssh"), which("scp"), team.connect_timeout_s + 60.0, &stop};
}

namespace {

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void refuse_unreachable(const ComputerPlan& p, const Captured& r, const Reach& reach) {
  const Computer& c = *p.c;
  if (r.signal != 0) throw PreflightError("stopped by a signal");
  if (r.timed_out)
    throw PreflightError(c.name + ": unreachable: no answer over ssh (" + p.ssh->described() +
                         ") in " + std::to_string(static_cast<int>(reach.timeout_s)) + " s");
  if (r.code == 255)
    throw PreflightError(c.name + ": unreachable over ssh (" + p.ssh->described() +
                         "): " + last_nonempty_line(r.out));
  if (r.code == 127 || r.code == 126)
    throw PreflightError(c.name + ": no coflow at " + c.bin("coflow") + " (install: " + c.install +
                         ")");
}

// One line of `coflow remote versions`: "coflow: <line>" or "<binary>: <line>|missing".
void check_version_line(const Computer& c, const std::string& line, bool& saw_self) {
  const bool self = line.rfind("coflow: ", 0) == 0;
  const auto colon = line.find(": ");
  if (colon == std::string::npos) return;
  const std::string bin = self ? c.bin("coflow") : line.substr(0, colon),
                    v = line.substr(colon + 2);
  saw_self = saw_self || self;
  if (!self && v == "missing") throw PreflightError(c.name + ": " + bin + " is missing");
  if (v != COFLOW_VERSION_LINE)
    throw PreflightError(c.name + ": " + bin + " is '" + v + "', this launcher is '" +
                         COFLOW_VERSION_LINE + "'");
}

// The computer's line for the pre-flight, said once every computer has passed (a failure
// stays the one line that names its computer).
std::string check_versions(const ComputerPlan& p, const Reach& reach) {
  const Computer& c = *p.c;
  std::vector<std::string> argv = {c.bin("coflow"), "remote", "versions"};
  std::set<std::string> bins;
  for (const config::RunProcess& rp : c.processes) bins.insert(c.bin(rp.binary()));
  argv.insert(argv.end(), bins.begin(), bins.end());
  const Captured r = capture(reach.ssh_path, p.ssh->command(argv), reach.timeout_s, *reach.stop);
  refuse_unreachable(p, r, reach);
  std::stringstream in(r.out);
  std::string line;
  bool saw_self = false;
  while (std::getline(in, line)) check_version_line(c, line, saw_self);
  if (!saw_self || r.code != 0)
    throw PreflightError(c.name + ": " + c.bin("coflow") +
                         " remote versions failed: " + last_nonempty_line(r.out));
  // Each computer's installed version by name (its .deb or install prefix), as it answered.
  return c.name + ": " + COFLOW_VERSION_LINE + " in " + c.install + " (coflow and " +
         std::to_string(bins.size()) + " binaries)";
}

// The content keys (<sha256>/<name>) already on the computer; makes its folders too.
std::set<std::string> files_there(const ComputerPlan& p, const Reach& reach) {
  const Computer& c = *p.c;
  const std::string list = "mkdir -p " + shq(c.work + "/files") + " " + shq(p.run_dir + "/logs") +
                           " && cd " + shq(c.work + "/files") +
                           " && find . -mindepth 2 -maxdepth 2 -type f";
  const Captured r = capture(reach.ssh_path, p.ssh->shell(list), reach.timeout_s, *reach.stop);
  if (r.code != 0)
    throw PreflightError(c.name + ": cannot make " + c.work + ": " + last_nonempty_line(r.out));
  std::set<std::string> have;
  std::stringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("./", 0) == 0) have.insert(line.substr(2));
  }
  return have;
}

// Under a temporary name first, then renamed: a half-copied file never has the name.
void copy_one(const ComputerPlan& p, const Shipped& s, int n, const Reach& reach) {
  const Computer& c = *p.c;
  const std::string tmp =
      c.work + "/files/.incoming-" + std::to_string(getpid()) + "-" + std::to_string(n);
  Captured cp = capture(reach.scp_path, p.ssh->scp({s.local}, p.ssh->remote(tmp)), reach.timeout_s,
                        *reach.stop);
  if (cp.code != 0)
    throw PreflightError(c.name + ": cannot copy " + s.local + ": " + last_nonempty_line(cp.out));
  const std::string dir = s.remote.substr(0, s.remote.rfind('/'));
  cp = capture(reach.ssh_path,
               p.ssh->shell("mkdir -p " + shq(dir) + " && mv " + shq(tmp) + " " + shq(s.remote)),
               reach.timeout_s, *reach.stop);
  if (cp.code != 0)
    throw PreflightError(c.name + ": cannot place " + s.remote + ": " + last_nonempty_line(cp.out));
}

// Copies what the computer does not have yet; returns how many files went.
int copy_files(const ComputerPlan& p, const Reach& reach) {
  const std::set<std::string> have = files_there(p, reach);
  int copied = 0;
  for (const Shipped* s : {&p.scenario, &p.profile}) {
    if (have.count(s->key) != 0) continue;
    copy_one(p, *s, copied, reach);
    ++copied;
  }
  return copied;
}

void check_scenario_there(const ComputerPlan& p, const Reach& reach) {
  const Computer& c = *p.c;
  const Captured r = capture(
      reach.ssh_path, p.ssh->command({c.bin("coflow"), "check", "--scenario", p.scenario.remote}),
      reach.timeout_s, *reach.stop);
  if (r.code != 0)
    throw PreflightError(
        c.name + ": the scenario does not pass coflow check there: " + last_nonempty_line(r.out));
}

// What one computer's probe said: "" when it saw every other computer, else why not.
std::string probe_answer(Session& s, const Computer& c, const Team& team, double until_s) {
  std::string line, said;
  while (s.next_line(line, until_s)) {
    if (line.rfind("seen ", 0) == 0) return {};
    said = line;
    if (line.rfind("missing ", 0) == 0) break;
  }
  const std::string what = said.rfind("missing ", 0) == 0
                               ? "saw " + said.substr(8) + " other computers in " +
                                     std::to_string(static_cast<int>(team.probe_timeout_s)) + " s"
                               : (said.empty() ? "no answer" : said);
  return c.name + ": DDS discovery with profile " + c.profile_name + " (" +
         fs::path(c.profile_file).filename().string() + ", address " + c.address + "): " + what;
}

// Every computer's probe at once: each must discover all the others with its profile.
void probe_discovery(std::vector<ComputerPlan>& plans, const Team& team, const Reach& reach,
                     const std::string& partition) {
  if (plans.size() < 2) return;
  std::vector<std::unique_ptr<Session>> probes;
  const int expect = static_cast<int>(plans.size()) - 1;
  for (ComputerPlan& p : plans) {
    auto s = std::make_unique<Session>();
    s->open(
        reach.ssh_path,
        p.ssh->command({p.c->bin("coflow"), "remote", "probe", "--profile-file", p.profile.remote,
                        "--profile", p.c->profile_name, "--domain", std::to_string(team.domain_id),
                        "--partition", partition, "--expect", std::to_string(expect), "--timeout",
                        seconds_text(team.probe_timeout_s)}));
    probes.push_back(std::move(s));
  }
  const double until = steady_s() + team.probe_timeout_s + team.connect_timeout_s + 2.0;
  std::string failure;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const std::string why = probe_answer(*probes[i], *plans[i].c, team, until);
    if (failure.empty()) failure = why;
    if (reach.stop->take() != 0) failure = "stopped by a signal";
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
ClockOffset measure_clock(const ComputerPlan& p, const Reach& reach) {
  Session s;
  s.open(reach.ssh_path, p.ssh->command({p.c->bin("coflow"), "remote", "clock"}));
  ClockOffset best{0.0, 1e300};
  const double until = steady_s() + reach.timeout_s + 5.0;
  for (int i = 0; i < 8; ++i) {
    const std::int64_t t0 = realtime_ns();
    if (::write(s.stdin_fd(), "\n", 1) != 1) break;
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

nlohmann::json clock_offsets(const std::vector<ComputerPlan>& plans, const Team& team,
                             const Reach& reach, const std::string& me) {
  nlohmann::json offsets = nlohmann::json::object();
  for (const ComputerPlan& p : plans) {
    const ClockOffset o = measure_clock(p, reach);
    offsets[p.c->name] = {{"offset_ms", o.offset_ms}, {"round_trip_ms", o.round_trip_ms}};
    const bool warn = std::abs(o.offset_ms) > team.max_clock_offset_ms + 0.5 * o.round_trip_ms;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: clock offset %+.2f ms (round trip %.2f ms)",
                  p.c->name.c_str(), o.offset_ms, o.round_trip_ms);
    if (warn) {
      std::cerr << me << "warning: " << buf << ", above " << team.max_clock_offset_ms
                << " ms: wall-clock stamps cross computers (docs/deployment.md: clocks)\n";
    } else {
      std::cerr << me << "pre-flight: " << buf << "\n";
    }
  }
  return offsets;
}

}  // namespace

int check_and_copy(const std::vector<ComputerPlan>& plans, const Reach& r) {
  for (const ComputerPlan& p : plans) (void)check_versions(p, r);
  int copied = 0;
  for (const ComputerPlan& p : plans) copied += copy_files(p, r);
  for (const ComputerPlan& p : plans) check_scenario_there(p, r);
  return copied;
}

nlohmann::json preflight(std::vector<ComputerPlan>& plans, const Team& team, const Reach& r,
                         const std::string& partition, const std::string& me) {
  std::vector<std::string> versions;
  versions.reserve(plans.size());
  for (const ComputerPlan& p : plans) versions.push_back(check_versions(p, r));
  for (const std::string& v : versions) std::cerr << me << "pre-flight: " << v << "\n";
  std::cerr << me << "pre-flight: " << plans.size() << " computers reachable, all "
            << COFLOW_VERSION_LINE << "\n";
  int copied = 0;
  for (const ComputerPlan& p : plans) copied += copy_files(p, r);
  for (const ComputerPlan& p : plans) check_scenario_there(p, r);
  std::cerr << me << "pre-flight: scenario valid on every computer (" << copied
            << " files copied, the rest unchanged)\n";
  probe_discovery(plans, team, r, partition + "/probe");
  if (plans.size() > 1)
    std::cerr << me << "pre-flight: DDS discovery between every pair of computers\n";
  return clock_offsets(plans, team, r, me);
}

}  // namespace coflow::tools
