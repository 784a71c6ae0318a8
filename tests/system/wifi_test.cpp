// The team over a lossy Wi-Fi (docs/deployment.md, "Wi-Fi"): four onboard computers as network
// namespaces on one bridge (the simulator, its flight-controller side on an address of its
// own, the planner, two agents), `coflow launch` over ssh on the wall clock, and every link
// over the air losing 5 % of its packets and delaying the rest by 20 +- 10 ms with reordering
// (coflow_netem), while agent 2's computer is cut off for 1 s in mid-flight. Needs root
// (skips otherwise).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "coflow/netem/team_flight.hpp"
#include "system_support.hpp"

namespace {

namespace fs = std::filesystem;
using coflow::netem::ComputerSpec;
using coflow::netem::NetTeam;

std::vector<ComputerSpec> team_of_four() {
  return {{"sim", {"sim"}, true, "", {}},
          {"leader", {"planner"}, false, "", {}},
          {"uav1", {"agent 1"}, false, "", {}},
          {"uav2", {"agent 2"}, false, "", {}}};
}

// GIVEN loss, delay with reordering and a 1 s cut of one agent WHEN the team flies THEN it
// arrives; both agents hold within 180 ms of the cut (the 100 ms time-out, plus the age of
// the last sample at the cut: up to the link's 30 ms of delay, plus a cycle) and only then,
// and resume after it; the payload is squeezed by at most 15 % of its weight (p99) and never
// by a quarter of it. Measured (docs/deployment.md, "Wi-Fi"): holds 75-126 ms after the cut,
// p99 0.32-0.51 N, max 0.50-0.80 N over 5 runs. Before (issue #24's main) no team file could
// give the simulator a flight-controller address, and over loss and delay alone the team
// never arrived.
TEST(Wifi, ALossyLateLinkAndAOneSecondCutStillReachTheGoal) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to make network namespaces";
  const fs::path dir = coflow::testing::system::out_dir("wifi");
  fs::remove_all(dir);
  fs::create_directories(dir);
  NetTeam team(dir, team_of_four());
  ASSERT_TRUE(team.ok()) << team.why();
  std::vector<fs::path> installs;
  for (int i = 1; i <= team.size(); ++i) installs.push_back(team.install("c" + std::to_string(i)));
  coflow::netem::FlightPlan plan;
  plan.scenario = std::string(COFLOW_SOURCE_DIR) + "/tests/system/wifi_hop.yaml";
  plan.timeout_s = 200.0;
  for (int i = 1; i <= team.size(); ++i) {
    coflow::netem::LinkPlan link;
    link.impairment.loss = 0.05;
    link.impairment.delay_ms = 20.0;
    link.impairment.jitter_ms = 10.0;
    link.impairment.seed = 17 + static_cast<std::uint64_t>(i);
    plan.links[i] = link;
  }
  plan.cut = coflow::netem::CutPlan{4, 1.0, 1.0};
  const coflow::netem::FlightOutcome o =
      coflow::netem::fly(team, team.team_file("wifi", installs), plan, dir / "out");
  const std::string said = coflow::netem::outcome_json(o).dump(1) + "\n" + o.log_tail;
  ASSERT_TRUE(o.failure.empty()) << o.failure << "\n" << said;
  EXPECT_EQ(o.exit_code, 0) << said;
  EXPECT_TRUE(o.reached) << said;
  ASSERT_EQ(o.agents.size(), 2u) << said;
  // The figures docs/deployment.md quotes, on every run (its XML too).
  ::testing::Test::RecordProperty("internal_force_p99_n", std::to_string(o.internal_force_p99_n));
  ::testing::Test::RecordProperty("internal_force_max_n", std::to_string(o.internal_force_max_n));
  std::cout << "wifi: p99 " << o.internal_force_p99_n << " N, max " << o.internal_force_max_n
            << " N, holds after the cut " << o.agents[0].hold_after_cut_ms << " / "
            << o.agents[1].hold_after_cut_ms << " ms\n";
  for (std::size_t i = 0; i < o.agents.size(); ++i) {
    const auto& a = o.agents[i];
    EXPECT_GE(a.hold_after_cut_ms, 0.0) << "agent " << i + 1 << " never held\n" << said;
    EXPECT_LT(a.hold_after_cut_ms, 180.0) << "agent " << i + 1 << "\n" << said;
    EXPECT_GE(a.nominal_after_restore_ms, 0.0) << "agent " << i + 1 << " never resumed\n" << said;
    // The cut's hold only: the losses and delays alone never silenced an input that long.
    EXPECT_EQ(a.holds, 1) << "agent " << i + 1 << "\n" << said;
    EXPECT_EQ(a.lands, 0) << "agent " << i + 1 << "\n" << said;
  }
  EXPECT_EQ(o.planner_holds, 1) << said;
  const double weight_n = 0.5 * 9.81;  // the scenario's payload (scenario.hpp default)
  EXPECT_LT(o.internal_force_p99_n, 0.15 * weight_n) << said;
  EXPECT_LT(o.internal_force_max_n, 0.25 * weight_n) << said;
  EXPECT_GT(o.internal_force_p99_n, 0.0) << said;
  if (!::testing::Test::HasFailure() && std::getenv("COFLOW_KEEP") == nullptr)
    fs::remove_all(dir);  // else kept, with its logs
}

}  // namespace
