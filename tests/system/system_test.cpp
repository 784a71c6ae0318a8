// Multi-process system tests: `coflow run` starts the simulator, the planner and one
// agent per manipulator as separate processes on loopback DDS; the summary they write
// is checked against the limits of the scenario.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/testing/support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;

struct FlightResult {
  int exit_code{-1};
  json summary;
  fs::path out;
  std::vector<std::string> lines;
};

fs::path out_dir(const std::string& tag) {
  return fs::temp_directory_path() / ("coflow_system_" + std::to_string(getpid()) + "_" + tag);
}

FlightResult fly(const std::string& scenario, const std::string& tag, const std::string& clock = "lockstep",
        std::chrono::seconds timeout = 240s) {
  coflow::testing::ShmJanitor janitor;
  FlightResult r;
  r.out = out_dir(tag);
  coflow::testing::Child c(coflow::testing::binary("tools/coflow"),
                           {"run", "--scenario", scenario, "--out", r.out.string(), "--clock", clock,
                            "--domain", std::to_string(coflow::testing::test_domain_id()),
                            "--topic-prefix", coflow::testing::unique_topic_prefix() + tag + "/", "--quiet"});
  const auto code = c.wait_exit(timeout);
  r.exit_code = code ? *code : -1;
  r.lines = c.lines();
  std::ifstream in(r.out / "summary.json");
  if (in) r.summary = json::parse(in, nullptr, false);
  return r;
}

std::string scenario_file(const std::string& name) {
  return std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
}

std::string tail(const FlightResult& r) {
  std::string s;
  for (std::size_t i = r.lines.size() > 6 ? r.lines.size() - 6 : 0; i < r.lines.size(); ++i) s += r.lines[i] + "\n";
  return s;
}

class PaperScenario : public ::testing::TestWithParam<const char*> {};

// GIVEN a paper scenario WHEN flown in lockstep THEN the payload reaches the goal with
// no contact, within the speed, curvature and rotor-speed limits.
TEST_P(PaperScenario, ReachesTheGoalSafelyWithinTheLimits) {
  const std::string file = scenario_file(GetParam());
  const auto sc = coflow::config::load_scenario_file(file);
  const FlightResult r = fly(file, GetParam());
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  const json& s = r.summary;
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false));
  EXPECT_GT(s.value("arrival_time_s", -1.0), 0.0);
  // No contact: every agent (its robot radius included) and the payload stay outside
  // every physical obstacle surface.
  EXPECT_GT(s.value("min_clearance_m", -1.0), 0.0);
  // The commanded (filtered) centroid path keeps v_max and kappa_max exactly ...
  EXPECT_LE(s["planner"].value("max_setpoint_speed_mps", 1e9), sc.constraints.v_max_mps * (1 + 1e-9));
  EXPECT_LE(s["planner"].value("max_kappa", 1e9), sc.constraints.kappa_max_per_m);
  // ... and the flown payload tracks it: 5 % over v_max is the tracking allowance of the
  // controller (docs/results.md), and the tracking error stays within 10 cm.
  EXPECT_LE(s.value("max_speed_mps", 1e9), 1.05 * sc.constraints.v_max_mps);
  EXPECT_LT(s.value("max_tracking_error_m", 1e9), 0.10);
  EXPECT_LT(s.value("max_rotor_speed_ratio", 1e9), 1.0);
  EXPECT_EQ(s.value("lockstep_timeouts", 1), 0);
  EXPECT_EQ(s.value("command_faults", 1), 0);
  for (const char* f : {"truth.csv", "summary.json", "logs/coflow_sim.log", "logs/coflow_planner.log",
                        "logs/coflow_agent_1.log", "logs/coflow_agent_2.log"}) {
    EXPECT_TRUE(fs::exists(r.out / f)) << f;
  }
  std::ifstream truth(r.out / "truth.csv");
  std::string header;
  std::getline(truth, header);
  EXPECT_EQ(header.rfind("t,payload_x,payload_y,payload_z,agent1_x,agent1_y,agent1_z,agent2_x,agent2_y,agent2_z,internal_force_n", 0), 0u) << header;
  fs::remove_all(r.out);
}

INSTANTIATE_TEST_SUITE_P(Lockstep, PaperScenario,
                         ::testing::Values("single_obstacle", "multi_obstacle_k35",
                                           "multi_obstacle_k25", "experiment"));

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// GIVEN the same scenario WHEN flown twice in lockstep THEN truth.csv is byte-identical.
TEST(System, LockstepRunsAreByteIdentical) {
  const FlightResult a = fly(scenario_file("single_obstacle"), "det_a");
  const FlightResult b = fly(scenario_file("single_obstacle"), "det_b");
  ASSERT_EQ(a.exit_code, 0) << tail(a);
  ASSERT_EQ(b.exit_code, 0) << tail(b);
  const std::string ta = slurp(a.out / "truth.csv");
  const std::string tb = slurp(b.out / "truth.csv");
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_TRUE(ta == tb) << "truth.csv differs between two lockstep runs";
  fs::remove_all(a.out);
  fs::remove_all(b.out);
}

// GIVEN a short hop WHEN flown on the wall clock THEN it runs in real time and arrives.
TEST(System, WallClockRunArrivesInRealTime) {
  const FlightResult r = fly(std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml", "wall", "wall");
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  EXPECT_TRUE(r.summary.value("reached", false));
  const double factor = r.summary.value("realtime_factor", 0.0);
  // Real time: a loop paced on absolute deadlines cannot run ahead of the wall clock
  // (a lockstep run of the same hop goes 4-5x faster). How far behind a loaded machine
  // falls is speed, not correctness: measured in docs/results.md, not asserted here.
  EXPECT_LT(factor, 1.05);
  EXPECT_GT(factor, 0.0);
  EXPECT_EQ(r.summary.value("clock", ""), "wall");
  fs::remove_all(r.out);
}

TEST(System, BadScenarioIsRejectedBeforeAnythingStarts) {
  const fs::path bad = out_dir("bad.yaml");
  {
    std::ofstream(bad) << "start: [0, 0]\ngoal: [1, 0]\n";
  }
  const FlightResult r = fly(bad.string(), "bad");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_NE(r.lines.back().find(bad.string()), std::string::npos) << r.lines.back();
  EXPECT_NE(r.lines.back().find("altitude"), std::string::npos) << r.lines.back();
  EXPECT_FALSE(fs::exists(r.out / "logs")) << "processes were started";
  fs::remove(bad);
}

// GIVEN a running flight WHEN the launcher gets SIGINT THEN every process stops and the
// launcher exits with the reason, within a few seconds.
TEST(System, SigintStopsTheWholeRun) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("sigint");
  coflow::testing::Child c(coflow::testing::binary("tools/coflow"),
                           {"run", "--scenario", scenario_file("single_obstacle"), "--out", out.string(),
                            "--clock", "wall", "--domain",
                            std::to_string(coflow::testing::test_domain_id())});
  // Progress lines appear once the simulator publishes truth: the run is flying.
  ASSERT_TRUE(c.wait_for_line("coflow run:", 20s));
  std::optional<int> code;
  for (int i = 0; i < 200 && !fs::exists(out / "truth.csv"); ++i) code = c.wait_exit(50ms);
  ASSERT_TRUE(fs::exists(out / "truth.csv"));
  c.signal(SIGINT);
  code = c.wait_exit(10s);
  ASSERT_TRUE(code) << "coflow run did not stop";
  EXPECT_EQ(*code, 1);
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in, nullptr, false);
  EXPECT_EQ(s.value("failure", ""), "stopped by a signal");
  fs::remove_all(out);
}

}  // namespace

namespace {

// GIVEN a coflow process waiting for the simulator WHEN it gets SIGTERM THEN it stops
// within one second, cleanly, with its log flushed (its last line is in the log file).
TEST(System, SigtermStopsAProcessWithinOneSecondWithItsLogFlushed) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("sigterm");
  coflow::testing::Child planner(
      coflow::testing::binary("planner/node/coflow_planner"),
      {"--scenario", scenario_file("single_obstacle"), "--out", out.string(), "--domain",
       std::to_string(coflow::testing::test_domain_id()), "--topic-prefix",
       coflow::testing::unique_topic_prefix()});
  ASSERT_TRUE(planner.wait_for_line("coflow_planner up", 10s));
  const auto sent = std::chrono::steady_clock::now();
  planner.signal(SIGTERM);
  const auto code = planner.wait_exit(5s);
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(code) << "still running 5 s after SIGTERM";
  EXPECT_EQ(*code, 0);
  EXPECT_LT(stop_s, 1.0) << "the contract: stop within one second";
  ASSERT_FALSE(planner.lines().empty());
  EXPECT_NE(planner.lines().back().find("planner done"), std::string::npos) << planner.lines().back();
  EXPECT_TRUE(fs::exists(out / "planner_summary.json"));
  fs::remove_all(out);
}

}  // namespace

namespace {

// The hardware path: simulator -> NatNet over UDP (Y-up, like Motive) -> coflow_mocap_bridge
// -> the DDS pose topic -> a subscriber (`coflow topic echo`), all real processes.
TEST(System, NatNetHardwarePathDeliversPosesInTheZUpWorld) {
  coflow::testing::ShmJanitor janitor;
  const int base = 20000 + 2 * static_cast<int>(getpid() % 20000);  // a free pair, per test process
  std::string text = slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/natnet_hop.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"41510", std::to_string(base)}, {"41511", std::to_string(base + 1)}}) {
    for (auto pos = text.find(from); pos != std::string::npos; pos = text.find(from)) text.replace(pos, from.size(), to);
  }
  const fs::path scenario = out_dir("natnet.yaml");
  std::ofstream(scenario) << text;
  const fs::path out = out_dir("natnet");
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  const std::string prefix = coflow::testing::unique_topic_prefix();
  coflow::testing::Child run(coflow::testing::binary("tools/coflow"),
                             {"run", "--scenario", scenario.string(), "--out", out.string(), "--clock",
                              "wall", "--domain", domain, "--topic-prefix", prefix, "--quiet"});
  coflow::testing::Child echo(coflow::testing::binary("tools/coflow"),
                              {"topic", "echo", "coflow/mocap/pose", "-n", "20", "--duration", "25",
                               "--domain", domain, "--topic-prefix", prefix});
  const auto echo_code = echo.wait_exit(30s);
  ASSERT_TRUE(echo_code);
  EXPECT_EQ(*echo_code, 0);
  const auto run_code = run.wait_exit(60s);
  ASSERT_TRUE(run_code);
  EXPECT_EQ(*run_code, 0) << (run.lines().empty() ? "" : run.lines().back());
  int poses = 0;
  for (const auto& line : echo.lines()) {
    if (line.find("body_id:") == std::string::npos) continue;
    ++poses;
    EXPECT_TRUE(line.find("body_id: 1,") != std::string::npos || line.find("body_id: 2,") != std::string::npos) << line;
    EXPECT_NE(line.find("valid: 1"), std::string::npos) << line;
    // Z-up world: the multirotors fly at the payload altitude (1 m) plus the arm (0.4 m).
    const auto p = line.find("position_m: [");
    ASSERT_NE(p, std::string::npos);
    double x = 0, y = 0, z = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + p, "position_m: [%lf, %lf, %lf]", &x, &y, &z), 3) << line;
    EXPECT_NEAR(z, 1.4, 0.1) << line;
    EXPECT_NEAR(y, 0.0, 0.1) << line;
    // Exposure-to-publication latency: the emulated 5 ms plus transit, never negative.
    const auto l = line.find("latency_s: ");
    ASSERT_NE(l, std::string::npos);
    const double latency = std::stod(line.substr(l + 11));
    EXPECT_GE(latency, 0.004) << line;
    EXPECT_LT(latency, 0.1) << line;
  }
  EXPECT_EQ(poses, 20);
  std::ifstream in(out / "mocap_bridge_summary.json");
  const json b = json::parse(in, nullptr, false);
  ASSERT_TRUE(b.is_object());
  EXPECT_GT(b.value("poses_published", 0), 100);
  EXPECT_EQ(b.value("rejected_packets", 1), 0);
  fs::remove_all(out);
  fs::remove(scenario);
}

}  // namespace
