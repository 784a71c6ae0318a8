// Policy that used to live inside the process loops, now pure: the truth.csv columns,
// the agent's pose-or-onboard choice, the NatNet emitter's clock stamps.
#include <gtest/gtest.h>

#include <cmath>

#include "coflow/agent/failsafe.hpp"
#include "coflow/mocap/natnet_emitter.hpp"
#include "coflow/sim/truth_table.hpp"

namespace {

TEST(TruthTable, HeaderIsTheContractsAndEveryRowHasAValuePerColumn) {
  const auto h = coflow::sim::truth_header(3);
  ASSERT_GE(h.size(), 14u);
  const std::vector<std::string> start = {"t",        "payload_x",       "payload_y", "payload_z",
                                          "agent1_x", "agent1_y",        "agent1_z",  "agent2_x",
                                          "agent2_y", "agent2_z",        "agent3_x",  "agent3_y",
                                          "agent3_z", "internal_force_n"};
  EXPECT_TRUE(std::equal(start.begin(), start.end(), h.begin()));
  std::array<Eigen::Vector3d, 3> agents = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6),
                                           Eigen::Vector3d(7, 8, 9)};
  coflow::sim::RunSample s;
  s.t_s = 0.25;
  s.payload_position_m = {0.1, 0.2, 1.0};
  s.agent_position_m = agents.data();
  s.agents = 3;
  s.internal_force_n = 0.5;
  std::vector<double> row;
  coflow::sim::truth_row(s, row);
  ASSERT_EQ(row.size(), h.size());
  auto col = [&](const std::string& name) {
    return row[static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin())];
  };
  EXPECT_EQ(col("t"), 0.25);
  EXPECT_EQ(col("agent2_y"), 5.0);
  EXPECT_EQ(col("agent3_z"), 9.0);
  EXPECT_EQ(col("internal_force_n"), 0.5);
  // Before the first setpoint its columns are empty (NaN), not a made-up zero.
  EXPECT_TRUE(std::isnan(col("setpoint_x")));
  s.have_setpoint = true;
  s.setpoint_m = {2.0, 3.0};
  s.setpoint_kappa_per_m = 1.25;
  coflow::sim::truth_row(s, row);
  EXPECT_EQ(col("setpoint_y"), 3.0);
  EXPECT_EQ(col("setpoint_kappa"), 1.25);
}

TEST(PositionChoice, GivenAFreshPoseThenItIsTheOneFlownElseTheOnboardEstimate) {
  const Eigen::Vector3d pose(1.0, 2.0, 3.0);
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  Eigen::Vector3d p(9.0, 9.0, 9.0);
  EXPECT_TRUE(coflow::agent::choose_position(&pose, 0.01, still, 1000, 1000 + 50000000, 0.05, 0.05,
                                             p));  // at the limit
  EXPECT_EQ(p, pose);
  p = Eigen::Vector3d(9.0, 9.0, 9.0);
  EXPECT_FALSE(
      coflow::agent::choose_position(&pose, 0.01, still, 1000, 1000 + 50000001, 0.05, 0.05, p));
  EXPECT_EQ(p, Eigen::Vector3d(9.0, 9.0, 9.0));  // the onboard estimate stays
  EXPECT_FALSE(
      coflow::agent::choose_position(nullptr, 0.0, still, 0, 0, 0.05, 0.05, p));  // no pose stream
}

TEST(PositionChoice, GivenAnAgedPoseThenItIsCarriedToNowByTheOnboardVelocityAndNoFurther) {
  const Eigen::Vector3d pose(1.0, 2.0, 3.0);
  const Eigen::Vector3d v(0.8, -0.4, 0.0);
  Eigen::Vector3d p;
  ASSERT_TRUE(coflow::agent::choose_position(&pose, 0.012, v, 0, 0, 0.05, 0.05, p));
  EXPECT_NEAR((p - (pose + 0.012 * v)).norm(), 0.0, 1e-12);
  // An age past the timeout (a clock step) is carried no further than the timeout; a
  // negative or NaN age, or a NaN velocity, not at all.
  ASSERT_TRUE(coflow::agent::choose_position(&pose, 5.0, v, 0, 0, 0.05, 0.05, p));
  EXPECT_NEAR((p - (pose + 0.05 * v)).norm(), 0.0, 1e-12);
  ASSERT_TRUE(coflow::agent::choose_position(&pose, -1.0, v, 0, 0, 0.05, 0.05, p));
  EXPECT_EQ(p, pose);
  ASSERT_TRUE(coflow::agent::choose_position(&pose, std::nan(""), v, 0, 0, 0.05, 0.05, p));
  EXPECT_EQ(p, pose);
  const Eigen::Vector3d bad(std::nan(""), 0.0, 0.0);
  ASSERT_TRUE(coflow::agent::choose_position(&pose, 0.01, bad, 0, 0, 0.05, 0.05, p));
  EXPECT_EQ(p, pose);
}

TEST(NatNetEmitterTiming, StampsAreInTicksOfTheAnnouncedClockNotNanoseconds) {
  // A 10 MHz clock, as Motive's performance counter can be: 5 ms is 50000 ticks.
  const auto t = coflow::mocap::emitter_timing(123456789, 10000000, 0.005, 2.5);
  EXPECT_EQ(t.transmit_ticks, 123456789u);
  EXPECT_EQ(t.exposure_to_transmit_ticks, 50000u);
  EXPECT_EQ(t.processing_ticks, 25000u);
  EXPECT_EQ(t.timestamp_s, 2.5);
  EXPECT_EQ(coflow::mocap::emitter_timing(0, 1000000000, 0.005, 0.0).exposure_to_transmit_ticks,
            5000000u);
}

}  // namespace
