// `coflow launch` over real OpenSSH between real computers' stand-ins: three network
// namespaces on one bridge (in a fourth, the operator's, which also runs the launcher),
// each with its own sshd (openssh-server) bound to its address only, host and user keys
// made by the test (coflow::netem::NetTeam, the multi-computer harness the Wi-Fi test and
// benchmark share). Every DDS participant is bound to its namespace's address by the
// shipped team profile (deploy/profiles/team.xml, no shared memory), so the flight's
// traffic crosses the bridge. Everything is made and removed by the test; nothing outside
// the 10.77.x.0/24 of the namespaces is addressed. Needs root (skips otherwise).
// The LaunchInventory tests need neither root nor ssh.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "coflow/mcap/reader.hpp"
#include "coflow/netem/net_team.hpp"
#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace coflow::testing::system;
using coflow::testing::Child;

constexpr const char* kIp = "/usr/sbin/ip";
constexpr const char* kSshd = "/usr/sbin/sshd";

std::string source(const std::string& rel) { return std::string(COFLOW_SOURCE_DIR) + "/" + rel; }

// The coflow processes anywhere on this machine whose command line mentions `needle`
// (the namespaces share one process table: this sees every "computer").
std::vector<std::string> processes_mentioning(const std::string& needle) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(getpid()))
      continue;
    std::string cmd = slurp(e.path() / "cmdline");
    for (char& ch : cmd) ch = ch == '\0' ? ' ' : ch;
    // The installed executables (and ssh clients running them) live under <dir>/install_*/bin/.
    if (cmd.find(needle) != std::string::npos && cmd.find("/bin/coflow") != std::string::npos)
      found.push_back(pid + ": " + cmd);
  }
  return found;
}

// The process whose command line has both needles and `within` (this test's folder: another
// test's team on the same host has the same process names).
pid_t pid_of(const std::string& needle_a, const std::string& needle_b,
             const std::string& within = "") {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = slurp(e.path() / "cmdline");
    for (char& ch : cmd) ch = ch == '\0' ? ' ' : ch;
    if (cmd.find(needle_a) != std::string::npos && cmd.find(needle_b) != std::string::npos &&
        cmd.find(within) != std::string::npos && cmd.find("remote exec") == std::string::npos &&
        cmd.find("ssh ") == std::string::npos)
      return static_cast<pid_t>(std::stol(pid));
  }
  return -1;
}

// Three computers c1..c3 (10.77.N.1..3) and the operator (10.77.N.254) on one bridge
// (coflow::netem::NetTeam): c1 runs the simulator, c2 the planner and agent 1, c3 (an ssh
// alias) agent 2.
std::unique_ptr<coflow::netem::NetTeam> team_of_three(const fs::path& dir) {
  return std::make_unique<coflow::netem::NetTeam>(
      dir, std::vector<coflow::netem::ComputerSpec>{{"c1", {"sim"}, false, "", {}},
                                                    {"c2", {"planner", "agent 1"}, false, "", {}},
                                                    {"c3", {"agent 2"}, false, "c3alias", {}}});
}
using Team3 = coflow::netem::NetTeam;

class Launch : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0 || !fs::exists(kIp))
      GTEST_SKIP() << "needs root and iproute2 to make network namespaces";
    if (!fs::exists(kSshd)) GTEST_SKIP() << "needs openssh-server (deploy/scripts/packages.txt)";
    dir_ = out_dir("launch");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ::chmod(dir_.c_str(), 0700);
    team_ = team_of_three(dir_);
    if (!team_->ok()) GTEST_FAIL() << "cannot make the three computers: " << team_->why();
  }
  void TearDown() override {
    team_.reset();
    // After a failed test whose launcher was killed, its computers may still be stopping
    // their processes: nothing of this test's may be left running either way.
    for (const std::string& p : processes_mentioning(dir_.string()))
      ::kill(static_cast<pid_t>(std::stol(p)), SIGKILL);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::vector<fs::path> installs() const {
    return {team_->install("c1"), team_->install("c2"), team_->install("c3")};
  }
  std::unique_ptr<Team3> team_;
  fs::path dir_;
};

std::string all(const Child& c) {
  std::string s;
  for (const auto& l : c.lines()) s += l + "\n";
  return s;
}

// The end of a launch's team log, for failure messages.
std::string team_log_tail(const fs::path& out) {
  std::ifstream in(out / "logs" / "team.log");
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  std::string s = "team.log:\n";
  for (std::size_t i = lines.size() > 25 ? lines.size() - 25 : 0; i < lines.size(); ++i)
    s += lines[i] + "\n";
  return s;
}

// GIVEN three computers WHEN a lockstep flight is launched across them THEN it arrives,
// its truth is byte for byte that of `coflow run` of the same scenario, each computer's
// summaries came home, and the files were copied only once.
TEST_F(Launch, LockstepFlightAcrossThreeComputersIsByteIdenticalToCoflowRun) {
  const std::string scenario = source("tests/system/short_hop.yaml");
  const FlightResult local = fly(scenario, "launch_local");
  ASSERT_EQ(local.exit_code, 0) << tail(local);
  const fs::path team = team_->team_file("lockstep", installs());
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team.string(), "--scenario", scenario, "--out",
                                out.string(), "--clock", "lockstep"}));
  const auto code = c.wait_exit(180s);
  ASSERT_TRUE(code && *code == 0) << all(c);
  const json s = json::parse(slurp(out / "summary.json"), nullptr, false);
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  const std::string truth = slurp(out / "truth.csv");
  ASSERT_FALSE(truth.empty());
  EXPECT_TRUE(truth == slurp(local.out / "truth.csv"))
      << "the launched flight's truth differs from coflow run's";
  for (const char* f :
       {"planner_summary.json", "coflow_agent_1_summary.json", "coflow_agent_2_summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::exists(out / "computers" / "c3" / "logs" / "agent_2.log"));
  const std::string team_log = slurp(out / "logs" / "team.log");
  EXPECT_NE(team_log.find("c3/agent 2: "), std::string::npos);
  EXPECT_NE(all(c).find("pre-flight: DDS discovery between every pair"), std::string::npos)
      << all(c);
  for (const char* computer : {"c1", "c2", "c3"})  // each one's installed version, by name
    EXPECT_NE(all(c).find(std::string("pre-flight: ") + computer + ": coflow "), std::string::npos)
        << all(c);
  // Again: nothing to copy (content-addressed), and the same truth.
  const fs::path out2 = dir_ / "out2";
  Child again(kIp, team_->launcher(
                       {"--team", team.string(), "--scenario", scenario, "--out", out2.string()}));
  const auto code2 = again.wait_exit(180s);
  ASSERT_TRUE(code2 && *code2 == 0) << all(again);
  EXPECT_NE(all(again).find("(0 files copied"), std::string::npos) << all(again);
  EXPECT_TRUE(slurp(out2 / "truth.csv") == truth);
  fs::remove_all(local.out);
}

// GIVEN three computers and the operator's (the launcher's, on the bridge) WHEN a lockstep
// flight is launched with --record THEN the recorder on the operator's computer joined the team
// over the network: the file holds the flight's topics, as many messages as its summary says,
// one truth sample for each row the simulator recorded and more, none dropped.
TEST_F(Launch, RecordWritesTheFlightsTopicsOnTheOperatorsComputer) {
  const fs::path team = team_->team_file("record", installs());
  const fs::path out = dir_ / "out_record";
  const fs::path file = dir_ / "flight.mcap";
  Child c(kIp, team_->launcher({"--team", team.string(), "--scenario",
                                source("tests/system/short_hop.yaml"), "--out", out.string(),
                                "--clock", "lockstep", "--record", file.string(),
                                "--record-address", team_->hub_address()}));
  const auto code = c.wait_exit(180s);
  ASSERT_TRUE(code && *code == 0) << all(c);
  const json s = json::parse(slurp(out / "summary.json"), nullptr, false);
  ASSERT_TRUE(s.contains("record")) << s.dump();
  const json& r = s["record"];
  EXPECT_EQ(r.value("dropped", 1), 0);
  std::map<std::string, std::uint64_t> by_topic;
  for (const json& ch : r["channels"]) by_topic[ch.value("topic", "")] = ch.value("messages", 0ULL);
  for (const char* topic : {"coflow/clock", "coflow/sim/truth", "coflow/planner/setpoint",
                            "coflow/agent/state/1", "coflow/agent/command/1"}) {
    EXPECT_GT(by_topic[topic], 0u) << topic << " not recorded: " << r.dump();
  }
  std::ifstream in(file, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  const coflow::mcap::McapFile m = coflow::mcap::read_mcap(bytes);
  EXPECT_EQ(m.messages.size(), r.value("messages", 0ULL));
  EXPECT_GE(m.channels.size(), 10u);
}

// GIVEN the team's security folder at one path on every computer WHEN a lockstep flight is
// launched with --security THEN every process flies authenticated and encrypted and the
// truth is byte for byte the plain `coflow run`'s.
TEST_F(Launch, SecureLockstepFlightIsByteIdenticalToPlainCoflowRun) {
  const std::string scenario = source("tests/system/short_hop.yaml");
  const FlightResult local = fly(scenario, "launch_secure_local");
  ASSERT_EQ(local.exit_code, 0) << tail(local);
  const fs::path keys = dir_ / "keys";
  Child init(coflow::testing::binary("tools/coflow"),
             {"security", "init", keys.string(), "--agents", "2"});
  const auto init_code = init.wait_exit(60s);
  ASSERT_TRUE(init_code && *init_code == 0) << all(init);
  const fs::path team = team_->team_file("lockstep", installs());
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team.string(), "--scenario", scenario, "--out",
                                out.string(), "--clock", "lockstep", "--security", keys.string()}));
  const auto code = c.wait_exit(240s);
  ASSERT_TRUE(code && *code == 0) << all(c) << team_log_tail(out);
  const json s = json::parse(slurp(out / "summary.json"), nullptr, false);
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  EXPECT_TRUE(slurp(out / "truth.csv") == slurp(local.out / "truth.csv"))
      << "the secure launched flight's truth differs from the plain coflow run's";
  // The folder is really used: without agent 2's key that agent refuses to start (one line
  // naming the file) and the launch fails; nothing falls back to plain DDS.
  const fs::path key = keys / "identities" / "agent_2" / "key.pem";
  ASSERT_TRUE(fs::remove(key)) << key;
  const fs::path out2 = dir_ / "out2";
  Child broken(
      kIp, team_->launcher({"--team", team.string(), "--scenario", scenario, "--out", out2.string(),
                            "--clock", "lockstep", "--security", keys.string()}));
  const auto broken_code = broken.wait_exit(240s);
  ASSERT_TRUE(broken_code);
  EXPECT_NE(*broken_code, 0) << all(broken);
  const std::string said = all(broken) + slurp(out2 / "logs" / "team.log");
  EXPECT_NE(said.find(key.string()), std::string::npos) << said;
  fs::remove_all(local.out);
}

// GIVEN three computers WHEN a wall-clock flight is launched THEN it arrives.
TEST_F(Launch, WallClockFlightArrives) {
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team_->team_file("wall", installs()).string(),
                                "--scenario", source("tests/system/short_hop.yaml"), "--out",
                                out.string(), "--clock", "wall"}));
  const auto code = c.wait_exit(300s);
  ASSERT_TRUE(code && *code == 0) << all(c) << team_log_tail(out);
  const json s = json::parse(slurp(out / "summary.json"), nullptr, false);
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  EXPECT_EQ(s.value("clock", ""), "wall");
  ASSERT_TRUE(s.contains("clock_offsets") && s["clock_offsets"].contains("c2")) << s.dump();
}

// GIVEN a team cruising WHEN agent 2's process is killed on its computer THEN the launcher
// reports it at once, the others hold and then land (the team's failsafes), and the launch
// fails naming it.
TEST_F(Launch, KillingAnAgentMakesTheOthersHoldAndIsReported) {
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team_->team_file("kill", installs()).string(),
                                "--scenario", source("tests/system/failsafe_hop.yaml"), "--out",
                                out.string(), "--clock", "wall", "--verbose"}));
  ASSERT_TRUE(c.wait_for_line("-> cruising", 240s)) << all(c) << team_log_tail(out);
  const pid_t agent2 = pid_of("coflow_agent", "--id 2", dir_.string());
  ASSERT_GT(agent2, 0);
  const std::size_t from = c.lines().size();
  ASSERT_EQ(::kill(agent2, SIGKILL), 0);
  const auto lost = c.wait_for_line("coflow launch: lost c3/agent 2: killed by SIGKILL", 10s, from);
  EXPECT_TRUE(lost) << all(c);
  // Agent 1 (on c2) holds for the lost peer; the leader (also on c2) holds the team.
  bool agent1_held = false;
  for (std::size_t i = from; !agent1_held;) {
    const auto hold = c.wait_for_line("mode=hold", 10s, i);
    if (!hold) break;
    agent1_held = hold->find("c2/agent 1: ") != std::string::npos;
    while (i < c.lines().size() && c.lines()[i] != *hold) ++i;
    ++i;
  }
  EXPECT_TRUE(agent1_held) << all(c);
  EXPECT_TRUE(c.wait_for_line("holding", 10s, from)) << "the leader did not hold";
  const auto code = c.wait_exit(60s);
  ASSERT_TRUE(code) << all(c);
  EXPECT_EQ(*code, 1);
  const json s = json::parse(slurp(out / "summary.json"), nullptr, false);
  EXPECT_NE(s.value("failure", "").find("c3/agent 2"), std::string::npos) << s.dump();
  // It held, and once its peer had been silent for land_after_s (2 s) it landed: its peer's
  // aircraft, without its agent, is failing safe under the shared payload
  // (docs/failsafe.md). The launcher stops the run later than that.
  const json a1 = json::parse(slurp(out / "coflow_agent_1_summary.json"), nullptr, false);
  const json events = a1.value("failsafe_events", json::array());
  ASSERT_GE(events.size(), 2u) << a1.dump();
  EXPECT_EQ(events[events.size() - 2].value("mode", ""), "hold") << a1.dump();
  EXPECT_EQ(a1.value("final_mode", ""), "land") << a1.dump();
  EXPECT_GE(json::parse(slurp(out / "planner_summary.json"), nullptr, false).value("team_holds", 0),
            1);
}

// GIVEN agent 2's computer says `restart: on-failure` WHEN agent 2 is killed in flight THEN
// its computer starts it again at once, the launcher says so, the team holds and flies on,
// and the run succeeds with the restart in its summary.
TEST_F(Launch, KillingAnAgentOnAComputerThatRestartsItThenTheTeamFliesOn) {
  const fs::path out = dir_ / "out";
  team_->set_restart_on_failure(3, true);
  const fs::path team_file = team_->team_file("restart", installs());
  team_->set_restart_on_failure(3, false);
  Child c(kIp, team_->launcher({"--team", team_file.string(), "--scenario",
                                source("tests/system/restart_hop.yaml"), "--out", out.string(),
                                "--clock", "wall", "--verbose"}));
  ASSERT_TRUE(c.wait_for_line("-> cruising", 240s)) << all(c) << team_log_tail(out);
  const pid_t agent2 = pid_of("coflow_agent", "--id 2", dir_.string());
  ASSERT_GT(agent2, 0);
  const std::size_t from = c.lines().size();
  ASSERT_EQ(::kill(agent2, SIGKILL), 0);
  EXPECT_TRUE(c.wait_for_line(
      "coflow launch: lost c3/agent 2: killed by SIGKILL; started again (restart 1 of 5)", 10s,
      from))
      << all(c);
  const auto code = c.wait_exit(120s);
  ASSERT_TRUE(code) << all(c);
  EXPECT_EQ(*code, 0) << all(c);
  const json s = json::parse(slurp(out / "summary.json"), nullptr, false);
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  ASSERT_EQ(s["restarts"].size(), 1u) << s.dump();
  EXPECT_EQ(s["restarts"][0].value("process", ""), "c3/agent 2");
  EXPECT_EQ(s["restarts"][0].value("life", 0), 2);
  const json a2 = json::parse(slurp(out / "coflow_agent_2_summary.json"), nullptr, false);
  EXPECT_EQ(a2.value("life", 0), 2) << a2.dump();
  EXPECT_EQ(a2.value("final_mode", ""), "nominal") << a2.dump();
}

// GIVEN a team flying WHEN the launcher gets SIGINT THEN it exits and no coflow process is
// left on any computer.
TEST_F(Launch, SigintLeavesNoCoflowProcessOnAnyComputer) {
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team_->team_file("sigint", installs()).string(),
                                "--scenario", source("tests/system/failsafe_hop.yaml"), "--out",
                                out.string(), "--clock", "wall", "--verbose"}));
  ASSERT_TRUE(c.wait_for_line("-> cruising", 240s)) << all(c) << team_log_tail(out);
  ASSERT_GT(pid_of("coflow_agent", "--id 2", dir_.string()), 0);
  ASSERT_GE(processes_mentioning(dir_.string()).size(), 4u);
  // `ip netns exec` runs the launcher as its own process (exec): the signal reaches it.
  c.signal(SIGINT);
  const auto code = c.wait_exit(30s);
  ASSERT_TRUE(code) << all(c);
  EXPECT_EQ(*code, 1);
  EXPECT_NE(all(c).find("stopped by SIGINT"), std::string::npos) << all(c);
  const auto left = processes_mentioning(dir_.string());
  EXPECT_TRUE(left.empty()) << left.front();
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

// The parent of `pid` (from /proc/<pid>/stat), -1 when it has gone.
pid_t parent_of(pid_t pid) {
  const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream in(stat.substr(close + 2));
  char state = 0;
  pid_t ppid = -1;
  in >> state >> ppid;
  return ppid;
}

// GIVEN a team flying WHEN one computer's ssh session dies (its sshd killed) THEN the
// launcher reports the lost session, every computer stops its processes and none is left.
TEST_F(Launch, ALostSshSessionStopsEveryComputer) {
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team_->team_file("lostssh", installs()).string(),
                                "--scenario", source("tests/system/failsafe_hop.yaml"), "--out",
                                out.string(), "--clock", "wall", "--verbose"}));
  ASSERT_TRUE(c.wait_for_line("-> cruising", 240s)) << all(c) << team_log_tail(out);
  // agent 2's wrapper on c3, and up from it the sshd process that serves its session.
  pid_t wrapper = -1;
  for (const std::string& p : processes_mentioning(dir_.string())) {  // this test's team only
    if (p.find("agent_2.log") != std::string::npos && p.find("remote exec") != std::string::npos &&
        p.find("ssh -T") == std::string::npos)
      wrapper = static_cast<pid_t>(std::stol(p));
  }
  ASSERT_GT(wrapper, 0);
  pid_t session = parent_of(wrapper);
  while (session > 1 && slurp("/proc/" + std::to_string(session) + "/comm").rfind("sshd", 0) != 0)
    session = parent_of(session);
  ASSERT_GT(session, 1) << "no sshd above the wrapper";
  const std::size_t from = c.lines().size();
  ASSERT_EQ(::kill(session, SIGKILL), 0);
  EXPECT_TRUE(
      c.wait_for_line("coflow launch: lost c3/agent 2: lost the ssh session to c3", 30s, from))
      << all(c);
  const auto code = c.wait_exit(60s);
  ASSERT_TRUE(code) << all(c);
  EXPECT_EQ(*code, 1);
  const auto left = processes_mentioning(dir_.string());
  EXPECT_TRUE(left.empty()) << left.front();
}

// GIVEN --detach WHEN launched THEN the launcher exits once every process is started, the
// processes run on without it, and SIGTERM to a printed pid stops its process.
TEST_F(Launch, DetachedProcessesRunOnWithoutTheLauncher) {
  const fs::path out = dir_ / "out";
  Child c(kIp, team_->launcher({"--team", team_->team_file("detach", installs()).string(),
                                "--scenario", source("tests/system/failsafe_hop.yaml"), "--out",
                                out.string(), "--clock", "wall", "--detach"}));
  const auto code = c.wait_exit(240s);
  ASSERT_TRUE(code && *code == 0) << all(c);
  // Each process's pid, from the launcher's "c1/sim: detached pid N (logs in ...)".
  std::vector<pid_t> pids;
  std::string sim_logs;
  for (const std::string& l : c.lines()) {
    const auto at = l.find("detached pid ");
    if (at == std::string::npos) continue;
    pids.push_back(static_cast<pid_t>(std::stol(l.substr(at + 13))));
    if (l.find("c1/sim: ") != std::string::npos) sim_logs = l.substr(l.find("(logs in ") + 9);
  }
  ASSERT_EQ(pids.size(), 4u) << all(c);
  ASSERT_FALSE(sim_logs.empty()) << all(c);
  sim_logs.pop_back();  // ")"
  std::vector<int> fds;
  for (const pid_t p : pids) {
    const int fd = static_cast<int>(::syscall(SYS_pidfd_open, p, 0));
    EXPECT_GE(fd, 0) << "pid " << p << " did not outlive the launcher";
    if (fd >= 0) fds.push_back(fd);
  }
  EXPECT_GE(processes_mentioning(dir_.string()).size(), 8u) << "4 wrappers and their 4 processes";
  for (const pid_t p : pids) ::kill(p, SIGTERM);
  for (const int fd : fds) {
    pollfd pf{fd, POLLIN, 0};
    EXPECT_EQ(::poll(&pf, 1, 30000), 1) << "a detached process did not stop on SIGTERM";
    ::close(fd);
  }
  // The wrapper's last word: how its process ended (stopped within the grace, or killed after it).
  const std::string sim_log = slurp(fs::path(sim_logs) / "sim.log");
  EXPECT_TRUE(sim_log.find("coflow-remote: exited with status") != std::string::npos ||
              sim_log.find("coflow-remote: killed by") != std::string::npos)
      << sim_log.substr(sim_log.size() > 2000 ? sim_log.size() - 2000 : 0);
}

// GIVEN a team WHEN --install-units THEN one systemd unit per process, on the wall clock,
// reading the files the pre-flight copied to its computer.
TEST_F(Launch, InstallUnitsWritesOneUnitPerProcess) {
  const fs::path units = dir_ / "units";
  Child c(kIp, team_->launcher({"--team", team_->team_file("units", installs()).string(),
                                "--scenario", source("tests/system/short_hop.yaml"),
                                "--install-units", units.string()}));
  const auto code = c.wait_exit(240s);
  ASSERT_TRUE(code && *code == 0) << all(c);
  const std::string agent2 = slurp(units / "c3" / "coflow-test-units-agent_2.service");
  ASSERT_FALSE(agent2.empty()) << all(c);
  EXPECT_NE(
      agent2.find("ExecStart=" + (dir_ / "install_c3/bin/coflow_agent").string() + " --scenario "),
      std::string::npos)
      << agent2;
  EXPECT_NE(agent2.find("--clock wall"), std::string::npos) << agent2;
  EXPECT_NE(agent2.find("--id 2"), std::string::npos) << agent2;
  EXPECT_TRUE(fs::exists(units / "c1" / "coflow-test-units-sim.service"));
  EXPECT_TRUE(fs::exists(units / "c2" / "coflow-test-units-planner.service"));
  EXPECT_TRUE(fs::exists(units / "c2" / "coflow-test-units-agent_1.service"));
  // The scenario it names is on c3 (copied by the pre-flight).
  const auto at = agent2.find("--scenario ") + 11;
  EXPECT_TRUE(fs::exists(agent2.substr(at, agent2.find(' ', at) - at)));
}

// The pre-flight failures: one line naming the computer, exit 1, nothing started.
void expect_preflight_failure(Team3& t, const fs::path& team, const std::string& expected,
                              const fs::path& out) {
  Child c(kIp, t.launcher({"--team", team.string(), "--scenario",
                           source("tests/system/short_hop.yaml"), "--out", out.string()}));
  const auto code = c.wait_exit(60s);
  ASSERT_TRUE(code) << all(c);
  EXPECT_EQ(*code, 1) << all(c);
  ASSERT_EQ(c.lines().size(), 1u) << all(c);
  EXPECT_EQ(c.lines()[0].rfind("coflow launch: pre-flight: " + expected, 0), 0u) << c.lines()[0];
  EXPECT_FALSE(fs::exists(out / "logs")) << "something started";
  EXPECT_TRUE(processes_mentioning(t.dir().string()).empty());
}

TEST_F(Launch, MissingBinaryFailsPreflightNamingTheComputer) {
  const fs::path team = team_->team_file("missing", {team_->install("c1"), team_->install("c2"),
                                                     team_->install("c3", /*with_agent=*/false)});
  expect_preflight_failure(*team_, team,
                           "c3: " + (dir_ / "install_c3/bin/coflow_agent").string() + " is missing",
                           dir_ / "out");
}

TEST_F(Launch, WrongVersionFailsPreflightNamingTheComputer) {
  // An older coflow on c2: what an installation of an earlier release answers.
  const fs::path old = dir_ / "install_old" / "bin";
  fs::create_directories(old);
  std::ofstream(old / "coflow") << "#!/bin/sh\necho 'coflow: coflow 0.0.1 idl 0123456789abcdef'\n";
  fs::permissions(old / "coflow", fs::perms::owner_all);
  const fs::path team =
      team_->team_file("version", {team_->install("c1"), old.parent_path(), team_->install("c3")});
  expect_preflight_failure(
      *team_, team, "c2: " + (old / "coflow").string() + " is 'coflow 0.0.1 idl 0123456789abcdef'",
      dir_ / "out");
}

TEST_F(Launch, UnreachableComputerFailsPreflightNamingTheComputer) {
  // c2's address moved to one that nobody on the bridge has.
  team_->set_ssh_host(2, team_->address(99));
  const fs::path team = team_->team_file("unreachable", installs());
  expect_preflight_failure(*team_, team, "c2: unreachable", dir_ / "out");
}

// ---------------------------------------------------------------- no root, no ssh

fs::path write_team(const std::string& tag, const std::string& text) {
  const fs::path f = out_dir("team_" + tag) / "team.yaml";
  fs::create_directories(f.parent_path());
  std::ofstream(f) << text;
  return f;
}

const char* kGoodTeam = R"(name: t
computers:
  - name: a
    ssh: {host: 10.77.0.1, user: root}
    address: 10.77.0.1
    profile: {file: PROFILE, name: coflow_team}
    processes: [sim, planner]
  - name: b
    ssh: {alias: bee}
    address: 10.77.0.2
    profile: {file: PROFILE, name: coflow_team}
    processes: [agent 1, agent 2]
)";

std::string good_team() {
  std::string t = kGoodTeam;
  for (auto p = t.find("PROFILE"); p != std::string::npos; p = t.find("PROFILE"))
    t.replace(p, 7, source("deploy/profiles/team.xml"));
  return t;
}

struct BadTeam {
  std::string from, to, key;
};

// GIVEN a team file with one mistake WHEN launched THEN exit 2 with one line naming the
// file and the key, and nobody is contacted.
TEST(LaunchInventory, EveryMistakeIsOneLineNamingTheKey) {
  const std::vector<BadTeam> cases = {
      {"name: t\n", "name: t\nplanes: 2\n", "planes"},
      {"processes: [agent 1, agent 2]", "processes: [agent 1, agent 2, ufo]",
       "computers[1].processes[2]"},
      {"processes: [agent 1, agent 2]", "processes: [agent 1, agent 1]",
       "computers[1].processes[1]"},
      {"ssh: {alias: bee}", "ssh: {alias: bee, user: x}", "computers[1].ssh.alias"},
      {"ssh: {alias: bee}", "ssh: {port: 22}", "computers[1].ssh.host"},
      {"ssh: {host: 10.77.0.1, user: root}", "ssh: {host: 10.77.0.1, port: 70000}",
       "computers[0].ssh.port"},
      {"name: b\n", "name: a\n", "computers[1].name"},
      {"    address: 10.77.0.2\n", "    address: \"10.77.0.2; rm -rf /\"\n",
       "computers[1].address"},
      {"processes: [sim, planner]", "processes: [sim, planner, px4_bridge]",
       "computers[0].processes[2]"},
  };
  int n = 0;
  for (const BadTeam& bad : cases) {
    std::string text = good_team();
    const auto at = text.find(bad.from);
    ASSERT_NE(at, std::string::npos) << bad.from;
    text.replace(at, bad.from.size(), bad.to);
    const fs::path f = write_team("bad" + std::to_string(n++), text);
    Child c(coflow::testing::binary("tools/coflow"),
            {"launch", "--team", f.string(), "--scenario", source("tests/system/short_hop.yaml"),
             "--dry-run"});
    const auto code = c.wait_exit(20s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 2) << bad.to << "\n" << all(c);
    ASSERT_EQ(c.lines().size(), 1u) << bad.to << "\n" << all(c);
    EXPECT_EQ(c.lines()[0].rfind("coflow: " + f.string() + ": " + bad.key + ": ", 0), 0u)
        << c.lines()[0];
    fs::remove_all(f.parent_path());
  }
}

// GIVEN a team without the scenario's agent 2 WHEN launched THEN exit 2 naming it.
TEST(LaunchInventory, AProcessTheScenarioNeedsOnNoComputerIsRefused) {
  std::string text = good_team();
  text.replace(text.find("[agent 1, agent 2]"), 18, "[agent 1]");
  const fs::path f = write_team("noagent2", text);
  Child c(coflow::testing::binary("tools/coflow"),
          {"launch", "--team", f.string(), "--scenario", source("tests/system/short_hop.yaml"),
           "--dry-run"});
  const auto code = c.wait_exit(20s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 2);
  ASSERT_EQ(c.lines().size(), 1u) << all(c);
  EXPECT_NE(c.lines()[0].find("no computer runs 'agent 2'"), std::string::npos) << c.lines()[0];
  fs::remove_all(f.parent_path());
}

// A scenario of the shipped single-obstacle flight with a `px4:` section (one PX4 bridge
// per agent in its run layout).
fs::path px4_scenario(const std::string& tag) {
  const fs::path f = out_dir("px4_" + tag) / "px4.yaml";
  fs::create_directories(f.parent_path());
  std::ofstream(f) << slurp(source("deploy/scenarios/single_obstacle.yaml"))
                   << "\npx4:\n  release: \"1.16\"\n  mode: actuator_motors\n  namespace: uav\n";
  return f;
}

// GIVEN a PX4 scenario and a team with no computer for its PX4 bridges WHEN launched THEN
// exit 2 with one line naming the team file and the first bridge, nobody contacted.
TEST(LaunchInventory, APx4ScenarioWhoseBridgesAreOnNoComputerIsRefused) {
  const fs::path f = write_team("nopx4", good_team());
  const fs::path sc = px4_scenario("nobridges");
  Child c(coflow::testing::binary("tools/coflow"),
          {"launch", "--team", f.string(), "--scenario", sc.string(), "--dry-run"});
  const auto code = c.wait_exit(20s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 2);
  ASSERT_EQ(c.lines().size(), 1u) << all(c);
  EXPECT_EQ(c.lines()[0], f.string() + ": computers: no computer runs 'px4_bridge 1'")
      << c.lines()[0];
  // And the other way round: a bridge in the team file that the scenario does not have.
  std::string text = good_team();
  text.replace(text.find("[agent 1, agent 2]"), 18, "[agent 1, agent 2, px4_bridge 2]");
  const fs::path g = write_team("extrapx4", text);
  Child d(coflow::testing::binary("tools/coflow"),
          {"launch", "--team", g.string(), "--scenario", source("tests/system/short_hop.yaml"),
           "--dry-run"});
  const auto dcode = d.wait_exit(20s);
  ASSERT_TRUE(dcode);
  EXPECT_EQ(*dcode, 2);
  ASSERT_EQ(d.lines().size(), 1u) << all(d);
  EXPECT_EQ(d.lines()[0],
            g.string() + ": computers: b: 'px4_bridge 2' but the scenario has no px4 section");
  fs::remove_all(f.parent_path());
  fs::remove_all(g.parent_path());
  fs::remove_all(sc.parent_path());
}

// GIVEN a PX4 scenario and a team with a PX4 bridge beside each agent WHEN dry-run THEN
// each bridge is started on its computer with coflow run's arguments (--id, --px4-release,
// --mode, --namespace <prefix>_<id>).
TEST(LaunchInventory, APx4ScenariosDryRunListsEveryBridgeWithItsArguments) {
  std::string text = good_team();
  text.replace(text.find("[agent 1, agent 2]"), 18,
               "[agent 1, agent 2, px4_bridge 1, px4_bridge 2]");
  const fs::path f = write_team("px4", text);
  const fs::path sc = px4_scenario("dryrun");
  Child c(coflow::testing::binary("tools/coflow"),
          {"launch", "--team", f.string(), "--scenario", sc.string(), "--dry-run"});
  const auto code = c.wait_exit(20s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << all(c);
  int bridges = 0;
  for (const std::string& line : c.lines()) {
    for (int i = 1; i <= 2; ++i) {
      const std::string id = std::to_string(i);
      if (line.rfind("  px4_bridge " + id + ": ", 0) != 0) continue;
      ++bridges;
      EXPECT_NE(line.find("/bin/coflow_px4_bridge --scenario "), std::string::npos) << line;
      EXPECT_NE(line.find(" --id " + id +
                          " --px4-release 1.16 --mode actuator_motors --namespace uav_" + id),
                std::string::npos)
          << line;
      EXPECT_NE(line.find("/logs/px4_bridge_" + id + ".log"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(bridges, 2) << all(c);
  fs::remove_all(f.parent_path());
  fs::remove_all(sc.parent_path());
}

// GIVEN the shipped teams WHEN dry-run THEN each process is shown on its computer with
// the content-addressed copies, and nobody is contacted (no network here at all).
TEST(LaunchInventory, ShippedTeamsDryRun) {
  for (const char* t : {"deploy/teams/demo.yaml", "deploy/teams/rehearsal_localhost.yaml"}) {
    Child c(coflow::testing::binary("tools/coflow"),
            {"launch", "--team", source(t), "--scenario",
             source("deploy/scenarios/single_obstacle.yaml"), "--dry-run"});
    const auto code = c.wait_exit(20s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 0) << all(c);
    const std::string o = all(c);
    EXPECT_NE(o.find("agent 2: "), std::string::npos) << o;
    EXPECT_NE(o.find("remote exec"), std::string::npos) << o;
    EXPECT_NE(o.find("/files/"), std::string::npos) << o;
  }
}

// GIVEN --security WHEN dry-run THEN every process of every computer is started with the
// team's security folder (each refuses to start without its own valid identity there:
// tests/security); a relative folder is refused in one line, nothing started.
TEST(LaunchInventory, TheSecurityFolderReachesEveryProcess) {
  Child c(coflow::testing::binary("tools/coflow"),
          {"launch", "--team", source("deploy/teams/demo.yaml"), "--scenario",
           source("deploy/scenarios/single_obstacle.yaml"), "--dry-run", "--security",
           "/opt/coflow/keys"});
  const auto code = c.wait_exit(20s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << all(c);
  int processes = 0;
  for (const std::string& line : c.lines()) {
    if (line.find("remote exec") == std::string::npos) continue;
    ++processes;
    EXPECT_NE(line.find("--security /opt/coflow/keys"), std::string::npos) << line;
  }
  EXPECT_GE(processes, 4) << all(c);  // simulator, planner, two agents
  Child rel(coflow::testing::binary("tools/coflow"),
            {"launch", "--team", source("deploy/teams/demo.yaml"), "--scenario",
             source("deploy/scenarios/single_obstacle.yaml"), "--dry-run", "--security", "keys"});
  const auto rel_code = rel.wait_exit(20s);
  ASSERT_TRUE(rel_code);
  EXPECT_EQ(*rel_code, 2);
  ASSERT_EQ(rel.lines().size(), 1u) << all(rel);
  EXPECT_NE(rel.lines()[0].find("--security keys"), std::string::npos) << rel.lines()[0];
}

// Every executable says its version and the IDL hash, the same line for all.
TEST(LaunchInventory, EveryExecutableSaysTheSameVersionLine) {
  std::string first;
  for (const char* b : {"tools/coflow", "sim/node/coflow_sim", "planner/node/coflow_planner",
                        "agent/node/coflow_agent"}) {
    Child c(coflow::testing::binary(b), {"--version"});
    const auto code = c.wait_exit(20s);
    ASSERT_TRUE(code && *code == 0) << b;
    ASSERT_EQ(c.lines().size(), 1u) << b << ": " << all(c);
    EXPECT_EQ(c.lines()[0].rfind("coflow ", 0), 0u) << c.lines()[0];
    EXPECT_NE(c.lines()[0].find(" idl "), std::string::npos) << c.lines()[0];
    if (first.empty()) first = c.lines()[0];
    EXPECT_EQ(c.lines()[0], first) << b;
  }
}

}  // namespace
