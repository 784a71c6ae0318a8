// planner::TeamWatch: the leader holds until every agent reports nominal, while a person
// holds it, and (wall clock) while an agent's writer is not alive.
#include "coflow/planner/team_watch.hpp"

#include <gtest/gtest.h>

namespace {

using coflow::planner::AgentHealth;
using coflow::planner::OperatorCommand;
using coflow::planner::TeamWatch;

TEST(TeamWatch, GivenAnAgentNotYetHeardThenTheLeaderHolds) {
  TeamWatch t(2, true);
  EXPECT_TRUE(t.must_hold(0));
  t.report(0, 0, AgentHealth::kNominal);
  EXPECT_TRUE(t.must_hold(0));
  t.report(1, 0, AgentHealth::kNominal);
  EXPECT_FALSE(t.must_hold(0));
}

TEST(TeamWatch, GivenAnAgentInAFailsafeThenTheLeaderHoldsUntilItIsNominal) {
  TeamWatch t(3, true);
  for (int i = 0; i < 3; ++i) t.report(i, 4, AgentHealth::kNominal);
  t.report(2, 5, AgentHealth::kHold);
  EXPECT_TRUE(t.must_hold(0));
  t.report(2, 6, AgentHealth::kNominal);
  EXPECT_FALSE(t.must_hold(0));
  t.report(1, 7, AgentHealth::kLanding);
  EXPECT_TRUE(t.must_hold(0));
}

TEST(TeamWatch, GivenLockstepThenAnOlderStepNeverOverridesANewerOne) {
  TeamWatch t(2, true);
  t.report(0, 9, AgentHealth::kNominal);
  t.report(1, 9, AgentHealth::kNominal);
  t.report(0, 8, AgentHealth::kFault);  // delivered late
  EXPECT_FALSE(t.must_hold(0));
  EXPECT_EQ(t.newest_step(0), 9);
}

TEST(TeamWatch, GivenTheWallClockThenARestartedAgentIsHeardFromStepZeroAgain) {
  TeamWatch t(2, false);
  t.report(0, 900, AgentHealth::kNominal);
  t.report(1, 900, AgentHealth::kNominal);
  t.report(0, 0, AgentHealth::kHold);  // restarted: counts from 0
  EXPECT_TRUE(t.must_hold(0));
}

TEST(TeamWatch, GivenTheWallClockThenAnAgentSilentPastItsTimeHoldsTheTeam) {
  constexpr std::int64_t kSilent_ns = 100'000'000;
  TeamWatch t(2, false, kSilent_ns);
  t.report(0, 1, AgentHealth::kNominal, 1'000'000'000);
  t.report(1, 1, AgentHealth::kNominal, 1'000'000'000);
  EXPECT_FALSE(t.must_hold(1'000'000'000 + kSilent_ns));  // silent exactly that long: not yet
  EXPECT_TRUE(t.must_hold(1'000'000'000 + kSilent_ns + 1));
  EXPECT_TRUE(t.silent(1, 1'000'000'000 + kSilent_ns + 1));
  t.report(1, 2, AgentHealth::kNominal, 1'000'000'000 + kSilent_ns + 1);
  EXPECT_TRUE(t.must_hold(1'000'000'000 + kSilent_ns + 1));  // agent 1 is still silent
  t.report(0, 2, AgentHealth::kNominal, 1'000'000'000 + kSilent_ns + 1);
  EXPECT_FALSE(t.must_hold(1'000'000'000 + kSilent_ns + 1));
}

TEST(TeamWatch, GivenLockstepThenSilenceIsNotJudged) {
  TeamWatch t(2, true);
  t.report(0, 1, AgentHealth::kNominal, 0);
  t.report(1, 1, AgentHealth::kNominal, 0);
  EXPECT_FALSE(t.must_hold(1'000'000'000'000));
}

TEST(TeamWatch, GivenAnOperatorsHoldThenOnlyGoReleasesIt) {
  TeamWatch t(2, true);
  t.report(0, 1, AgentHealth::kNominal);
  t.report(1, 1, AgentHealth::kNominal);
  for (OperatorCommand c :
       {OperatorCommand::kHold, OperatorCommand::kLand, OperatorCommand::kAbort}) {
    t.command(c);
    EXPECT_TRUE(t.must_hold(0));
    t.command(OperatorCommand::kGo);
    EXPECT_FALSE(t.must_hold(0));
  }
}

TEST(TeamWatch, GivenLockstepThenTickKWaitsForEveryStateOfKMinus1) {
  TeamWatch t(2, true);
  EXPECT_TRUE(t.all_reported(-1));  // tick 0 waits for nothing
  EXPECT_FALSE(t.all_reported(0));
  t.report(0, 0, AgentHealth::kNominal);
  EXPECT_FALSE(t.all_reported(0));
  t.report(1, 1, AgentHealth::kNominal);
  EXPECT_TRUE(t.all_reported(0));
  EXPECT_FALSE(t.all_reported(1));
}

TEST(TeamWatch, GivenAnIdOutsideTheTeamThenTheReportIsRefused) {
  TeamWatch t(2, true);
  EXPECT_FALSE(t.report(2, 0, AgentHealth::kNominal));
  EXPECT_FALSE(t.report(-1, 0, AgentHealth::kNominal));
  TeamWatch huge(64, true);  // bounded by the largest team
  EXPECT_EQ(huge.agents(), coflow::planner::kMaxTeam);
}

}  // namespace

// Where the team stopped: the mean of the agents' formation targets, once every one of them
// is heard (the leader moves its hold there: planner_node.cpp).
TEST(TeamWatch, TheTeamsCentroidIsTheMeanOfTheTargetsOnceEveryAgentIsHeard) {
  constexpr std::int64_t kSilent_ns = 100'000'000;
  TeamWatch t(3, false, kSilent_ns);
  t.report(0, 1, AgentHealth::kHold, 0, {1.6, 0.0});
  t.report(1, 1, AgentHealth::kHold, 0, {0.7, 0.5});
  EXPECT_FALSE(t.all_heard(0));  // agent 3 never reported
  t.report(2, 1, AgentHealth::kHold, 0, {0.7, -0.5});
  EXPECT_TRUE(t.all_heard(0));
  EXPECT_NEAR(t.centroid_m().x(), 1.0, 1e-12);
  EXPECT_NEAR(t.centroid_m().y(), 0.0, 1e-12);
  EXPECT_FALSE(t.all_heard(kSilent_ns + 1));  // every one silent since
}
