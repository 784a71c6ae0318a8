// Restart and rejoin (docs/failsafe.md, "Restart and rejoin"), with real processes on the wall
// clock: `coflow run --restart on-failure` starts a process that died (SIGKILL, by itself, at a
// set time: COFLOW_TEST_KILL) again at once; a restarted agent holds at the team's centroid
// until the leader's setpoint comes to it, the team holds while it is gone and flies on to the
// goal; a restarted motion-capture bridge the same. A lockstep run refuses the option.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace coflow::testing::system;
using namespace std::chrono_literals;

// The process named kills itself this long after it started (its first life only).
class KillOnce {
 public:
  explicit KillOnce(const std::string& spec) { setenv("COFLOW_TEST_KILL", spec.c_str(), 1); }
  ~KillOnce() { unsetenv("COFLOW_TEST_KILL"); }
  KillOnce(const KillOnce&) = delete;
  KillOnce& operator=(const KillOnce&) = delete;
};

FlightResult fly_restarting(const std::string& scenario, const std::string& tag,
                            const std::string& clock = "wall") {
  return fly(scenario, tag, clock, 240s, {"--restart", "on-failure"});
}

bool said(const FlightResult& r, const std::string& text) {
  for (const std::string& l : r.lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

int landings(const json& agent) {
  int n = 0;
  for (const json& e : agent["failsafe_events"]) n += e.value("mode", "") == "land" ? 1 : 0;
  return n;
}

// GIVEN restart on-failure WHEN agent 2 is killed in the middle of single_obstacle's avoidance
// THEN it is started again, holds at the team's centroid (not at the leader's setpoint), the
// team holds while it is gone and resumes, nobody lands, and the payload reaches the goal
// without contact.
TEST(Restart, GivenAgent2KilledMidFlightThenItIsStartedAgainRejoinsAndTheTeamArrives) {
  FlightResult r;
  {
    KillOnce kill("agent_2@7");
    r = fly_restarting(scenario_file("single_obstacle"), "rs_agent");
  }
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  EXPECT_TRUE(
      said(r, "coflow run: lost agent 2: killed by SIGKILL; started again (restart 1 of 5)"))
      << tail(r);
  const json& s = r.summary;
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false));
  EXPECT_GT(s.value("min_clearance_m", -1.0), 0.0);
  ASSERT_EQ(s["restarts"].size(), 1u) << s["restarts"].dump();
  EXPECT_EQ(s["restarts"][0].value("process", ""), "agent 2");
  EXPECT_EQ(s["restarts"][0].value("life", 0), 2);
  ASSERT_EQ(s["agents"].size(), 2u);
  for (const json& a : s["agents"]) {
    EXPECT_EQ(landings(a), 0) << a["failsafe_events"].dump();
    EXPECT_EQ(a.value("final_mode", ""), "nominal") << a.dump();
  }
  const json& a1 = s["agents"][0];
  const json& a2 = s["agents"][1];
  EXPECT_EQ(a1.value("life", 0), 1);
  EXPECT_EQ(a2.value("life", 0), 2);
  EXPECT_GE(a1.value("peer_restarts_seen", 0), 1);  // it took the new life's steps from 0
  // The second life began in its rejoin hold.
  ASSERT_FALSE(a2["failsafe_events"].empty());
  EXPECT_EQ(a2["failsafe_events"][0].value("faults", ""), "rejoin");
  // The leader held the team while agent 2 was gone.
  EXPECT_GE(s["planner"].value("team_holds", 0), 1);
  fs::remove_all(r.out);
}

// GIVEN restart on-failure WHEN the motion-capture bridge (NatNet in, poses out) is killed in
// flight THEN it is started again, the agents hold for their poses and resume, and the team
// arrives.
TEST(Restart, GivenTheMocapBridgeKilledInFlightThenItIsStartedAgainAndTheTeamArrives) {
  const fs::path scenario = natnet_hop_on_free_ports("rs_natnet");
  FlightResult r;
  {
    KillOnce kill("mocap_bridge@3");
    r = fly_restarting(scenario.string(), "rs_mocap");
  }
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  EXPECT_TRUE(said(r, "lost mocap_bridge: killed by SIGKILL; started again")) << tail(r);
  const json& s = r.summary;
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false));
  ASSERT_EQ(s["restarts"].size(), 1u);
  EXPECT_EQ(s["restarts"][0].value("process", ""), "mocap_bridge");
  for (const json& a : s["agents"]) {
    EXPECT_EQ(landings(a), 0) << a["failsafe_events"].dump();
    EXPECT_EQ(a.value("final_mode", ""), "nominal");
  }
  fs::remove_all(r.out);
  fs::remove(scenario);
}

// GIVEN a lockstep run WHEN asked to restart on failure THEN it refuses with one line, exit 2
// (a lockstep run stops at a lost process, so that its truth stays repeatable).
TEST(Restart, GivenALockstepRunThenRestartOnFailureIsRefused) {
  const FlightResult r =
      fly_restarting(scenario_file("single_obstacle"), "rs_lockstep", "lockstep");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.lines.size(), 1u) << tail(r);
  EXPECT_NE(r.lines[0].find("--restart on-failure needs --clock wall"), std::string::npos)
      << r.lines[0];
}

}  // namespace
