// Multi-process system tests: `coflow run` starts the simulator, the planner and one
// agent per manipulator as separate processes on loopback DDS; the summary they write
// is checked against the limits of the scenario.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;
using namespace coflow::testing::system;

class PaperScenario : public ::testing::TestWithParam<const char*> {};

// GIVEN a paper scenario WHEN flown in lockstep THEN the payload reaches the goal with
// no contact, within the speed, curvature and rotor-speed limits.
TEST_P(PaperScenario, ReachesTheGoalSafelyWithinTheLimits) {
  const std::string file = scenario_file(GetParam());
  const auto sc = coflow::config::load_scenario_file(file);
  const FlightResult r = fly(file, GetParam());
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  const json& s = r.summary;
  expect_arrived_within_limits(s, sc.constraints.v_max_mps, sc.constraints.kappa_max_per_m);
  for (const char* f :
       {"truth.csv", "summary.json", "logs/coflow_sim.log", "logs/coflow_planner.log",
        "logs/coflow_agent_1.log", "logs/coflow_agent_2.log"}) {
    EXPECT_TRUE(fs::exists(r.out / f)) << f;
  }
  std::ifstream truth(r.out / "truth.csv");
  std::string header;
  std::getline(truth, header);
  EXPECT_EQ(header.rfind("t,payload_x,payload_y,payload_z,agent1_x,agent1_y,agent1_z,agent2_x,"
                         "agent2_y,agent2_z,internal_force_n",
                         0),
            0u)
      << header;
  fs::remove_all(r.out);
}

INSTANTIATE_TEST_SUITE_P(Lockstep, PaperScenario,
                         ::testing::Values("single_obstacle", "multi_obstacle_k35",
                                           "multi_obstacle_k25", "experiment"));

// GIVEN deploy/scenarios/moving_obstacle.yaml (an obstacle crossing the team's line at
// 0.3 m/s, timed to meet it) WHEN flown in lockstep THEN the payload reaches the goal with
// no contact with the obstacle where it is at each instant (the simulator's metric, and
// truth.csv checked here on its own), within the limits.
TEST(System, MovingObstacleIsAvoidedInLockstep) {
  const std::string file = scenario_file("moving_obstacle");
  const auto sc = coflow::config::load_scenario_file(file);
  ASSERT_EQ(sc.obstacles.size(), 1u);
  ASSERT_TRUE(sc.obstacles[0].moving());
  const FlightResult r = fly(file, "moving");
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  expect_arrived_within_limits(r.summary, sc.constraints.v_max_mps, sc.constraints.kappa_max_per_m);
  std::ifstream planner_summary(r.out / "planner_summary.json");
  const json p = json::parse(planner_summary, nullptr, false);
  EXPECT_EQ(p.value("obstacles_new", 0), 1);
  EXPECT_EQ(p.value("obstacle_velocities_dropped", 1), 0);
  // truth.csv: t, payload_x, payload_y, ...; the payload's centre against the moving
  // cylinder's surface, and the obstacle really did cross the line during the flight.
  std::ifstream truth(r.out / "truth.csv");
  std::string line;
  ASSERT_TRUE(std::getline(truth, line));
  double min_m = 1e9;
  double closest_at_s = -1.0;
  int rows = 0;
  while (std::getline(truth, line)) {
    std::stringstream cells(line);
    std::string t, x, y;
    std::getline(cells, t, ',');
    std::getline(cells, x, ',');
    std::getline(cells, y, ',');
    const double t_s = std::stod(t);
    const double d =
        (Eigen::Vector2d(std::stod(x), std::stod(y)) - sc.obstacles[0].center_at(t_s)).norm() -
        sc.obstacles[0].radius_m;
    if (d < min_m) {
      min_m = d;
      closest_at_s = t_s;
    }
    ++rows;
  }
  EXPECT_GT(rows, 1000);
  EXPECT_GT(min_m, 0.0);
  // The closest approach is while it crosses (its centre within 1.5 m of the line).
  EXPECT_LT(std::fabs(sc.obstacles[0].center_at(closest_at_s).y()), 1.5) << closest_at_s;
  fs::remove_all(r.out);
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

TEST(System, BadScenarioIsRejectedBeforeAnythingStarts) {
  const fs::path bad = out_dir("bad.yaml");
  { std::ofstream(bad) << "start: [0, 0]\ngoal: [1, 0]\n"; }
  const FlightResult r = fly(bad.string(), "bad");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_NE(r.lines.back().find(bad.string()), std::string::npos) << r.lines.back();
  EXPECT_NE(r.lines.back().find("altitude"), std::string::npos) << r.lines.back();
  EXPECT_FALSE(fs::exists(r.out / "logs")) << "processes were started";
  fs::remove(bad);
}

// GIVEN a misspelt key in the failsafe section WHEN an agent starts THEN it exits 2 with
// one line naming the file and the key, before its first control cycle.
TEST(System, MisspeltFailsafeKeyStopsTheAgentWithExit2) {
  const fs::path bad = out_dir("failsafe_bad.yaml");
  std::ofstream(bad) << slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/short_hop.yaml")
                     << "failsafe:\n  land_after: 1.0\n";
  coflow::testing::Child agent(coflow::testing::binary("agent/node/coflow_agent"),
                               {"--id", "1", "--scenario", bad.string(), "--domain",
                                std::to_string(coflow::testing::test_domain_id())});
  const auto code = agent.wait_exit(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 2);
  ASSERT_FALSE(agent.lines().empty());
  const std::string& line = agent.lines().back();
  EXPECT_NE(line.find(bad.string()), std::string::npos) << line;
  EXPECT_NE(line.find("failsafe.land_after"), std::string::npos) << line;
  fs::remove(bad);
}

// GIVEN a DDS profile that does not exist, or an --out that cannot be made, WHEN a process
// starts THEN it exits 2 with one line saying which, instead of aborting.
TEST(System, BadProfileOrOutFolderIsAClearExit2) {
  const std::string scenario = std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml";
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--profile", "no_such_profile"}, {"--out", "/proc/coflow/cannot"}}) {
    std::vector<std::string> args = {"--scenario", scenario, "--domain",
                                     std::to_string(coflow::testing::test_domain_id())};
    args.insert(args.end(), extra.begin(), extra.end());
    coflow::testing::Child planner(coflow::testing::binary("planner/node/coflow_planner"), args);
    const auto code = planner.wait_exit(10s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 2) << extra[0];
    // Its own line, wherever it falls: Fast DDS's logger writes from a thread of its own to
    // stdout, and the tail of its line (a colour reset) came after ours once in CI.
    const std::vector<std::string>& lines = planner.lines();
    std::string all;
    for (const std::string& l : lines) all += l + "\n";
    EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                            [&](const std::string& l) {
                              return l.rfind("coflow_planner: ", 0) == 0 &&
                                     l.find(extra[1]) != std::string::npos;
                            }),
              1)
        << extra[0] << ":\n"
        << all;
  }
}

// Every thread of `pid`: its scheduling policy and priority.
std::vector<std::pair<int, int>> thread_scheduling(pid_t pid) {
  std::vector<std::pair<int, int>> v;
  for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    const auto tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    sched_param p{};
    const int policy = sched_getscheduler(tid);
    if (policy < 0 || sched_getparam(tid, &p) != 0) continue;  // ended meanwhile
    v.emplace_back(policy, p.sched_priority);
  }
  return v;
}

// GIVEN run.realtime gives the planner a priority WHEN it runs on the wall clock THEN every
// one of its threads (Fast DDS's too) is SCHED_FIFO at it; in lockstep none is; and where the
// system refuses it (no CAP_SYS_NICE) the process ends at once, exit 2, with one line.
TEST(System, RealtimePriorityAppliesOnTheWallClockAndARefusalIsExit2) {
  const fs::path dir = out_dir("realtime");
  fs::create_directories(dir);
  const fs::path scenario = dir / "short_hop_rt.yaml";
  {
    std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml");
    std::ofstream o(scenario);
    o << in.rdbuf() << "  realtime:\n    planner: 20\n";
  }
  const std::string planner = coflow::testing::binary("planner/node/coflow_planner");
  const std::vector<std::string> args = {"--scenario", scenario.string(), "--domain",
                                         std::to_string(coflow::testing::test_domain_id())};
  for (const std::string clock : {"wall", "lockstep"}) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--clock", clock});
    coflow::testing::Child c(planner, a);
    ASSERT_TRUE(c.wait_for_line("coflow_planner up:", 20s)) << clock;
    const auto threads = thread_scheduling(c.pid());
    ASSERT_GE(threads.size(), 3u) << clock;  // main, signals, log, Fast DDS's
    for (const auto& [policy, priority] : threads) {
      if (clock == "wall") {
        EXPECT_EQ(policy, SCHED_FIFO);
        EXPECT_EQ(priority, 20);
      } else {
        EXPECT_EQ(policy, SCHED_OTHER);
      }
    }
    c.signal(SIGTERM);
    ASSERT_TRUE(c.wait_exit(10s)) << clock;
  }
  std::vector<std::string> a = {"--bounding-set", "-sys_nice", planner};
  a.insert(a.end(), args.begin(), args.end());
  a.insert(a.end(), {"--clock", "wall"});
  coflow::testing::Child refused("/usr/bin/setpriv", a);
  const auto code = refused.wait_exit(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 2);
  const std::vector<std::string>& lines = refused.lines();
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) {
                            return l.rfind(
                                       "coflow_planner: run.realtime: SCHED_FIFO priority 20 "
                                       "refused: ",
                                       0) == 0;
                          }),
            1);
  fs::remove_all(dir);
}

// GIVEN a running flight WHEN the launcher gets SIGINT THEN it exits with the reason, within
// a few seconds. That each of its processes has ended too is NoOrphans/SIGINT's
// (isolation_test.cpp: every child's pidfd).
TEST(System, SigintStopsTheWholeRun) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("sigint");
  coflow::testing::Child c(
      coflow::testing::binary("tools/coflow"),
      {"run", "--scenario", scenario_file("single_obstacle"), "--out", out.string(), "--clock",
       "wall", "--domain", std::to_string(coflow::testing::test_domain_id())});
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
  EXPECT_EQ(s.value("failure", ""), "stopped by SIGINT");
  fs::remove_all(out);
}

}  // namespace
