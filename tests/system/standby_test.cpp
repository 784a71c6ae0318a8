// A hot-standby planner (docs/failsafe.md, "A second planner"), with real processes: in
// lockstep a standby changes nothing in the truth, and neither does the primary killed
// (SIGKILL, by itself, at a tick the same in every run) in the middle of the avoidance; on the
// wall clock the standby takes over with no agent hold and no setpoint jump.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

namespace fs = std::filesystem;
using coflow::testing::Child;
using nlohmann::json;
using namespace coflow::testing::system;
using namespace std::chrono_literals;

std::string standby_scenario() {
  return std::string(COFLOW_SOURCE_DIR) + "/tests/system/standby_hop.yaml";
}

// The primary kills itself this many plan ticks (5 ms each) after it took in the obstacle:
// the team is then turning around it.
constexpr const char* kKillAfterTicks = "160";

class KillThePrimary {
 public:
  KillThePrimary() { setenv("COFLOW_TEST_KILL_PLANNER_AFTER_OBSTACLE_TICKS", kKillAfterTicks, 1); }
  ~KillThePrimary() { unsetenv("COFLOW_TEST_KILL_PLANNER_AFTER_OBSTACLE_TICKS"); }
  KillThePrimary(const KillThePrimary&) = delete;
  KillThePrimary& operator=(const KillThePrimary&) = delete;
};

json read(const fs::path& p) {
  std::ifstream in(p);
  return in ? json::parse(in, nullptr, false) : json();
}

// GIVEN single_obstacle flown alone and with a standby WHEN both fly in lockstep THEN the
// truth is byte-identical, and the standby followed the whole way without leading.
TEST(Standby, GivenAStandbyThenTheLockstepTruthIsUnchanged) {
  const FlightResult alone = fly(scenario_file("single_obstacle"), "sb_alone");
  const FlightResult with = fly(standby_scenario(), "sb_with");
  ASSERT_EQ(alone.exit_code, 0) << tail(alone);
  ASSERT_EQ(with.exit_code, 0) << tail(with);
  const std::string a = slurp(alone.out / "truth.csv");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == slurp(with.out / "truth.csv")) << "the standby changed the truth";
  const json standby = read(with.out / "planner_standby_summary.json");
  ASSERT_TRUE(standby.is_object());
  EXPECT_EQ(standby.value("takeovers", -1), 0) << standby.dump();
  EXPECT_FALSE(standby.value("leading_at_end", true)) << standby.dump();
  EXPECT_EQ(standby.value("forecasts_written", -1), 0) << standby.dump();
  // It applied every decision of the primary's (the obstacle, the holds and releases).
  EXPECT_EQ(standby.value("decisions", -1), with.summary["planner"].value("decisions", -2));
  fs::remove_all(alone.out);
  fs::remove_all(with.out);
}

// GIVEN a standby WHEN the primary is killed in the middle of the avoidance in lockstep THEN
// the run goes on to the goal and its truth is the truth of a run without failure.
TEST(Standby, GivenThePrimaryKilledMidAvoidanceInLockstepThenTheTruthIsThatOfARunWithoutFailure) {
  const FlightResult alone = fly(scenario_file("single_obstacle"), "sbk_alone");
  FlightResult with;
  {
    KillThePrimary kill;
    with = fly(standby_scenario(), "sbk_with");
  }
  ASSERT_EQ(alone.exit_code, 0) << tail(alone);
  ASSERT_EQ(with.exit_code, 0) << tail(with);
  EXPECT_FALSE(fs::exists(with.out / "planner_summary.json"));  // it died
  const json& planner = with.summary["planner"];
  EXPECT_EQ(planner.value("planner_id", -1), 1);
  EXPECT_EQ(planner.value("takeovers", -1), 1);
  EXPECT_TRUE(planner.value("leading_at_end", false));
  EXPECT_EQ(planner.value("epoch", 0), 1);
  EXPECT_TRUE(slurp(alone.out / "truth.csv") == slurp(with.out / "truth.csv"))
      << "the takeover changed the truth";
  fs::remove_all(alone.out);
  fs::remove_all(with.out);
}

// GIVEN a standby WHEN the primary is killed in the middle of the avoidance on the wall clock
// THEN the team reaches the goal within the limits, no agent holds, and the agents' setpoint
// neither stops for long nor jumps.
TEST(Standby, GivenThePrimaryKilledMidAvoidanceOnTheWallClockThenTheTeamFliesOnWithoutAHold) {
  FlightResult r;
  {
    KillThePrimary kill;
    r = fly(standby_scenario(), "sbk_wall", "wall");
  }
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  const json& s = r.summary;
  expect_arrived_within_limits(s, 0.8, 2.5);
  EXPECT_FALSE(fs::exists(r.out / "planner_summary.json"));
  EXPECT_EQ(s["planner"].value("takeovers", -1), 1);
  for (const json& a : s["agents"]) {
    ASSERT_TRUE(a.is_object());
    int holds = 0;
    for (const json& e : a["failsafe_events"]) holds += e.value("mode", "") == "hold" ? 1 : 0;
    EXPECT_EQ(holds, 0) << a["failsafe_events"].dump();
    // A jump of the reference the grasp would feel: under 1 cm across the change of planner.
    EXPECT_LT(a.value("setpoint_jump_max_m", 1.0), 0.01) << a.dump();
    EXPECT_GE(a.value("setpoint_source_changes", 0), 1);
    // The setpoint never went silent past the failsafe's time-out (100 ms). How short its
    // gap is (about 2-3 control periods) is the benchmark's to measure: on a loaded machine an
    // agent's own stall counts as one (coflow_wifi_trials, docs/failsafe.md).
    EXPECT_EQ(a["input_gaps"]["setpoint"].value("over_timeout", -1), 0) << a["input_gaps"].dump();
  }
  fs::remove_all(r.out);
}

// GIVEN a standby WHEN the primary is killed mid-avoidance on the wall clock and started
// again THEN the standby leads on, the returning primary first sees who leads and follows it
// (it never writes its own plan from the start, which the agents would take the moment the
// leader missed a deadline), and the team arrives without a hold or a setpoint jump.
TEST(Standby, GivenTheKilledPrimaryStartedAgainThenItFollowsTheStandbyAndNeverTakesTheTeamBack) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("sb_restart");
  fs::remove_all(out);
  fs::create_directories(out);
  const std::vector<std::string> common = {
      "--scenario",     standby_scenario(),
      "--out",          out.string(),
      "--clock",        "wall",
      "--domain",       std::to_string(coflow::testing::test_domain_id()),
      "--topic-prefix", coflow::testing::unique_topic_prefix() + "sb_restart/"};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  using coflow::testing::binary;
  const std::string planner = binary("planner/node/coflow_planner");
  std::vector<std::unique_ptr<Child>> team;
  team.push_back(std::make_unique<Child>(binary("agent/node/coflow_agent"), with({"--id", "1"})));
  team.push_back(std::make_unique<Child>(binary("agent/node/coflow_agent"), with({"--id", "2"})));
  auto standby = std::make_unique<Child>(planner, with({"--standby"}));
  auto primary = std::make_unique<Child>(planner, with({}));
  Child sim(binary("sim/node/coflow_sim"), with({}));
  // Killed as it takes in the obstacle: the avoidance begins.
  ASSERT_TRUE(primary->wait_for_line("obstacle 0 known", 60s)) << "the primary never sensed it";
  primary->signal(SIGKILL);
  ASSERT_TRUE(primary->wait_exit(5s));
  ASSERT_TRUE(standby->wait_for_line("taking the lead", 5s)) << "the standby never took over";
  // Back, as a restarted process would be: it must see the newer epoch and follow.
  auto returned = std::make_unique<Child>(planner, with({}));
  // It writes nothing until it knows who leads, and then follows: it never leads.
  const auto follows = returned->wait_for_line("following it", 10s);
  ASSERT_TRUE(follows) << "the returning primary did not follow";
  EXPECT_NE(follows->find("leads the team (epoch 1)"), std::string::npos) << *follows;
  const auto code = sim.wait_exit(60s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0);
  const json s = read(out / "sim_summary.json");
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  for (auto& c : team) EXPECT_TRUE(c->wait_exit(10s));
  EXPECT_TRUE(standby->wait_exit(10s));
  EXPECT_TRUE(returned->wait_exit(10s));
  const json lead = read(out / "planner_standby_summary.json");
  const json back = read(out / "planner_summary.json");
  EXPECT_TRUE(lead.value("leading_at_end", false)) << lead.dump();
  EXPECT_FALSE(back.value("leading_at_end", true)) << back.dump();
  EXPECT_EQ(back.value("takeovers", -1), 0) << back.dump();
  EXPECT_EQ(back.value("epoch", -1), 0) << back.dump();
  for (int i = 1; i <= 2; ++i) {
    const json a = read(out / ("coflow_agent_" + std::to_string(i) + "_summary.json"));
    int holds = 0;
    for (const json& e : a["failsafe_events"]) holds += e.value("mode", "") == "hold" ? 1 : 0;
    EXPECT_EQ(holds, 0) << a["failsafe_events"].dump();
    EXPECT_LT(a.value("setpoint_jump_max_m", 1.0), 0.01) << a.dump();
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(out);
}

}  // namespace
