// The PX4 path end to end (issue #13): agents -> coflow_px4_bridge (one per vehicle, PX4's
// topics, types and QoS) -> the simulator speaking PX4 with the stand-in -> odometry and
// status -> bridge -> agents. Arming only on the operator's `coflow mission arm`.
//
// Lockstep: `coflow run` of a shipped scenario with a `px4:` section starts the bridges; the
// team sits on its stand until both PX4s are armed in OFFBOARD, then flies to the goal.
// Wall clock: a bridge is SIGKILLed mid-flight; the stand-in fails safe COM_OF_LOSS_T after
// its last OffboardControlMode (sim summary, run clock) and the agent holds (its FAILSAFE
// line, CLOCK_MONOTONIC like the kill).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using coflow::testing::Child;
using coflow::testing::line_field;
using coflow::testing::monotonic_ns;
using nlohmann::json;
using namespace coflow::testing::system;

constexpr const char* kPx4Section = R"(
px4:
  release: "1.16"
  mode: actuator_motors
  namespace: uav
  com_of_loss_t: 1.0
  loss_action: position
  arm_within_s: 60
)";

bool file_has(const fs::path& p, const std::string& needle) {
  return slurp(p).find(needle) != std::string::npos;
}

// `coflow mission arm` until every bridge reports it flies (a request before the bridges'
// 1.5 s of proof of life is refused, and the operator asks again). Readers: the planner, two
// agents, two bridges. `flying(i)` says whether bridge i reports phase=flying.
template <class Flying, class Mission>
bool arm_team(Flying flying, Mission mission, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (flying(1) && flying(2)) return true;
    mission();
    for (auto wait_until = std::chrono::steady_clock::now() + 3s;
         std::chrono::steady_clock::now() < wait_until;) {
      if (flying(1) && flying(2)) return true;
      std::this_thread::sleep_for(50ms);  // polling log files: no event to wait on
    }
  }
  return flying(1) && flying(2);
}

// GIVEN a px4 section with a bad value WHEN coflow run checks it THEN exit 2, one line naming
// the key, and nothing starts.
TEST(Px4Section, GivenABadPx4SectionThenCoflowRunIsExitTwoNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"px4:\n  release: \"1.13\"\n", "px4.release"},
      {"px4:\n  release: \"1.14\"\n  mode: actuator_motors\n", "px4.mode"},
      {"px4:\n  namespace: \"9uav\"\n", "px4.namespace"},
      {"px4:\n  loss_action: descend\n", "px4.loss_action"},
      {"px4:\n  com_of_loss: 1.0\n", "com_of_loss"},
  };
  int k = 0;
  for (const auto& [yaml, key] : cases) {
    const fs::path scenario =
        fs::temp_directory_path() /
        ("coflow_px4_bad_" + std::to_string(getpid()) + "_" + std::to_string(k++) + ".yaml");
    std::ofstream(scenario) << slurp(scenario_file("single_obstacle")) << yaml;
    const fs::path out = out_dir("px4_bad_" + std::to_string(k));
    Child c(coflow::testing::binary("tools/coflow"),
            {"run", "--scenario", scenario.string(), "--out", out.string(), "--quiet"});
    const auto code = c.wait_exit(60s);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 2) << yaml;
    ASSERT_FALSE(c.lines().empty()) << yaml;
    EXPECT_NE(c.lines().back().find(key), std::string::npos) << c.lines().back();
    EXPECT_FALSE(fs::exists(out / "logs")) << "a process started";
    fs::remove(scenario);
    fs::remove_all(out);
  }
}

// GIVEN single_obstacle (shipped) with a px4 section WHEN coflow run flies it in lockstep and
// the operator arms THEN the bridges arm only then, and the team reaches the goal through PX4.
TEST(Px4Lockstep, GivenAPx4SectionWhenTheOperatorArmsThenTheTeamFliesThroughPx4ToTheGoal) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("px4_lockstep");
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const fs::path scenario =
      fs::temp_directory_path() / ("coflow_px4_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(scenario) << slurp(scenario_file("single_obstacle")) << kPx4Section;
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  const std::string prefix = coflow::testing::unique_topic_prefix() + "px4/";
  const std::string name = "px4-" + std::to_string(getpid());
  Child run(coflow::testing::binary("tools/coflow"),
            {"run", "--scenario", scenario.string(), "--out", out.string(), "--clock", "lockstep",
             "--domain", domain, "--topic-prefix", prefix, "--name", name, "--quiet"});
  auto log = [&](int i) {
    return out / "logs" / ("coflow_px4_bridge_" + std::to_string(i) + ".log");
  };
  auto flying = [&](int i) { return file_has(log(i), "phase=flying"); };
  // Nothing arms by itself: the bridges stream, PX4 stays disarmed until asked.
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!(file_has(log(1), "phase=disarmed") && file_has(log(2), "phase=disarmed")) &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(file_has(log(1), "phase=disarmed")) << slurp(log(1));
  EXPECT_FALSE(file_has(log(1), "VEHICLE_COMMAND"))
      << "a bridge sent a command before the operator asked";
  int missions = 0;
  const bool armed = arm_team(
      flying,
      [&] {
        Child m(coflow::testing::binary("tools/coflow"),
                {"mission", "arm", "--run", name, "--expect", "5", "--timeout", "10"});
        m.wait_exit(20s);
        ++missions;
      },
      90s);
  ASSERT_TRUE(armed) << slurp(log(1)) << slurp(log(2));
  const auto code = run.wait_exit(400s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << slurp(out / "logs" / "coflow_sim.log").substr(0, 4000);
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in, nullptr, false);
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false)) << s.dump(2);
  EXPECT_LT(s.value("final_distance_m", 9.0), 0.2);
  EXPECT_EQ(s.value("lockstep_timeouts", 1), 0);
  ASSERT_TRUE(s.contains("px4"));
  const json& vehicles = s["px4"]["vehicles"];
  ASSERT_EQ(vehicles.size(), 2u);
  for (const json& v : vehicles) {
    EXPECT_TRUE(v.value("armed", false)) << v.dump();
    EXPECT_GT(v.value("setpoints", 0), 1000) << v.dump();
    EXPECT_EQ(v.value("offboard_losses", 1), 0) << v.dump();
    EXPECT_EQ(v.value("lockstep_waits_timed_out", 1), 0) << v.dump();
    EXPECT_EQ(v.value("final_control", ""), "offboard_motors") << v.dump();
  }
  ASSERT_TRUE(s.contains("px4_bridges"));
  for (const json& b : s["px4_bridges"]) {
    EXPECT_EQ(b.value("final_phase", ""), "flying") << b.dump();
    EXPECT_EQ(b.value("odometry_dropped", 1), 0);
    EXPECT_EQ(b.value("status_dropped", 1), 0);
    EXPECT_EQ(b.value("incompatible_qos", 1), 0);
    EXPECT_GE(b.value("requests_accepted", 0), 1);
  }
  for (const json& a : s["agents"]) EXPECT_EQ(a.value("final_mode", ""), "nominal") << a.dump();
  RecordProperty("arm_missions_sent", missions);
  RecordProperty("preflight_s", std::to_string(s.value("preflight_s", -1.0)));
  RecordProperty("arrival_time_s", std::to_string(s.value("arrival_time_s", -1.0)));
  if (!::testing::Test::HasFailure()) {
    fs::remove_all(out);
    fs::remove(scenario);
  }
}

// GIVEN a lockstep run through PX4 whose operator never arms, px4.arm_within_s: 3 WHEN the
// team stands THEN the run ends after 3 s of a person's (steady) time, not 3 s of the run's
// clock, which lockstep runs faster on the stand (issue #26, item 5): exit non-zero, the reason
// in the summary, preflight_wall_s >= 3 and the run as long in wall time.
TEST(Px4Lockstep, GivenNoArmThenArmWithinSIsAPersonsTimeNotTheRunsClock) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("px4_arm_within");
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const fs::path scenario =
      fs::temp_directory_path() / ("coflow_px4_arm_within_" + std::to_string(getpid()) + ".yaml");
  std::string section = kPx4Section;
  section.replace(section.find("arm_within_s: 60"), 16, "arm_within_s: 3");
  std::ofstream(scenario) << slurp(scenario_file("single_obstacle")) << section;
  const auto started = std::chrono::steady_clock::now();
  Child run(coflow::testing::binary("tools/coflow"),
            {"run", "--scenario", scenario.string(), "--out", out.string(), "--clock", "lockstep",
             "--domain", std::to_string(coflow::testing::test_domain_id()), "--topic-prefix",
             coflow::testing::unique_topic_prefix() + "px4aw/", "--quiet"});
  const auto code = run.wait_exit(120s);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  std::ifstream in(out / "sim_summary.json");
  const json s = json::parse(in, nullptr, false);
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s.value("end", ""), "PX4 not armed in offboard within px4.arm_within_s") << s.dump(2);
  EXPECT_GE(s.value("preflight_wall_s", 0.0), 3.0) << s.dump(2);
  EXPECT_GE(wall_s, 3.0);
  RecordProperty("preflight_run_clock_s", std::to_string(s.value("preflight_s", -1.0)));
  RecordProperty("preflight_wall_s", std::to_string(s.value("preflight_wall_s", -1.0)));
  std::printf("arm_within_s 3: stood %.2f s of the run's clock, %.2f s of a person's\n",
              s.value("preflight_s", -1.0), s.value("preflight_wall_s", -1.0));
  if (!::testing::Test::HasFailure()) {
    fs::remove_all(out);
    fs::remove(scenario);
  }
}

// GIVEN a team flying through PX4 on the wall clock WHEN bridge 1 is SIGKILLed THEN PX4's
// stand-in fails safe COM_OF_LOSS_T after the last proof of life, and agent 1 holds.
TEST(Px4Wall, GivenABridgeKilledMidFlightThenPx4FailsSafeAfterComOfLossTAndTheAgentHolds) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = fs::temp_directory_path() / ("coflow_px4_wall_" + std::to_string(getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const fs::path scenario = out / "scenario.yaml";
  std::ofstream(scenario) << slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/failsafe_hop.yaml")
                          << kPx4Section;
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  const std::string prefix = coflow::testing::unique_topic_prefix() + "px4w/";
  const std::vector<std::string> common = {
      "--scenario", scenario.string(), "--out", out.string(),     "--clock",
      "wall",       "--domain",        domain,  "--topic-prefix", prefix};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  using coflow::testing::binary;
  std::vector<std::unique_ptr<Child>> kids;
  auto agent1 = std::make_unique<Child>(binary("agent/node/coflow_agent"), with({"--id", "1"}));
  auto agent2 = std::make_unique<Child>(binary("agent/node/coflow_agent"), with({"--id", "2"}));
  auto planner = std::make_unique<Child>(binary("planner/node/coflow_planner"), with({}));
  std::array<std::unique_ptr<Child>, 2> bridge;
  for (int i = 1; i <= 2; ++i) {
    bridge[static_cast<std::size_t>(i - 1)] = std::make_unique<Child>(
        binary("hardware_bridge/px4/node/coflow_px4_bridge"),
        with({"--id", std::to_string(i), "--px4-release", "1.16", "--mode", "actuator_motors",
              "--namespace", "uav_" + std::to_string(i)}));
  }
  auto sim = std::make_unique<Child>(binary("sim/node/coflow_sim"), with({}));
  auto flying = [&](int i) {
    Child& b = *bridge[static_cast<std::size_t>(i - 1)];
    b.drain();
    for (const std::string& l : b.lines()) {
      if (l.find("phase=flying") != std::string::npos) return true;
    }
    return false;
  };
  const bool armed = arm_team(
      flying,
      [&] {
        Child m(binary("tools/coflow"), {"mission", "arm", "--expect", "5", "--domain", domain,
                                         "--topic-prefix", prefix, "--timeout", "10"});
        m.wait_exit(20s);
      },
      60s);
  ASSERT_TRUE(armed);
  // Mid-flight: the stand-ins fly the bridges' motor setpoints; the planner is on its way.
  ASSERT_TRUE(sim->wait_for_line("-> offboard_motors", 10s));
  ASSERT_TRUE(planner->wait_for_line("-> cruising", 20s));
  for (Child* c :
       {agent1.get(), agent2.get(), planner.get(), sim.get(), bridge[0].get(), bridge[1].get()}) {
    janitor.track(c->pid());
  }
  agent1->drain();
  const std::size_t from = agent1->lines().size();
  const std::int64_t kill_ns = monotonic_ns();
  bridge[0]->signal(SIGKILL);
  ASSERT_TRUE(sim->wait_for_line("PX4 stand-in 1: offboard_motors -> hold", 5s))
      << "no offboard-loss failsafe";
  const auto hold = agent1->wait_for_line("mode=hold ", 5s, from);
  ASSERT_TRUE(hold.has_value()) << "agent 1 never held";
  EXPECT_NE(hold->find("hardware"), std::string::npos) << *hold;
  const double hold_s = 1e-9 * static_cast<double>(line_field(*hold, "t_ns") - kill_ns);
  sim->signal(SIGINT);
  ASSERT_TRUE(sim->wait_exit(20s).has_value());
  std::ifstream in(out / "sim_summary.json");
  const json s = json::parse(in, nullptr, false);
  ASSERT_TRUE(s.is_object());
  const json& v1 = s["px4"]["vehicles"][0];
  const double loss_t = v1.value("com_of_loss_t_s", -1.0);
  const double failsafe_after_s =
      v1.value("offboard_failsafe_t_s", -1.0) - v1.value("last_offboard_signal_t_s", 0.0);
  // The stand-in's rule in its own (run) clock: the first tick past COM_OF_LOSS_T.
  EXPECT_GE(failsafe_after_s, loss_t) << v1.dump(2);
  EXPECT_LE(failsafe_after_s, loss_t + 0.011) << v1.dump(2);
  EXPECT_EQ(v1.value("offboard_losses", 0), 1);
  // The agent: the onboard state's 0.25 s time-out, a control period and scheduling.
  EXPECT_GE(hold_s, 0.0);
  EXPECT_LE(hold_s, 0.25 + 0.3) << *hold;
  // Vehicle 2's bridge lives: its PX4 stays in offboard.
  EXPECT_EQ(s["px4"]["vehicles"][1].value("offboard_losses", 1), 0);
  RecordProperty("px4_failsafe_after_last_signal_ms", static_cast<int>(failsafe_after_s * 1000));
  RecordProperty("bridge_killed_to_agent_hold_ms", static_cast<int>(hold_s * 1000));
  std::printf(
      "PX4 failsafe %.3f s after the last OffboardControlMode (COM_OF_LOSS_T %.1f s); agent hold "
      "%.3f s after the kill\n",
      failsafe_after_s, loss_t, hold_s);
  if (!::testing::Test::HasFailure()) fs::remove_all(out);
}

}  // namespace
