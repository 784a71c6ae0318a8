// Formation (paper (26)-(27), erratum 7).
#include "coflow/agent/formation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "coflow/scenario/scenario.hpp"
#include "test_support.hpp"

namespace coflow::agent {
namespace {

FormationParams params_for(int n, int i) {
  FormationParams p;
  p.agent_count = n;
  p.agent_index = i;
  p.grasp_distance_m = 1.2;
  return p;
}

TEST(AgentFormation, OffsetsFormARegularPolygonAboutTheCentroid) {
  for (int n = 2; n <= 8; ++n) {
    const Formation f(params_for(n, 0));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k) {
      sum += f.offset_m(k, 0.3);
      EXPECT_NEAR((f.offset_m(k, 0.3) - f.offset_m((k + 1) % n, 0.3)).norm(), 1.2, 1e-12);
    }
    EXPECT_LT(sum.norm(), 1e-12);
    scenario::Team team;
    team.agents = n;
    EXPECT_NEAR(f.offset_m(0, 0.0).norm(), scenario::formation_radius_m(team), 1e-12);
  }
  // N = 2: a bar along the formation's x axis, agent 0 at +x (as the simulator lays it out).
  const Formation bar(params_for(2, 0));
  EXPECT_LT((bar.offset_m(0, 0.0) - Eigen::Vector3d(0.6, 0.0, 0.0)).norm(), 1e-12);
}

// N agents, each with its own Formation, exchanging their targets with one cycle of
// delay (what the agent-state topic gives at best), each carried over that cycle along
// the centroid's velocity as the agent node carries it.
struct Team {
  std::vector<std::unique_ptr<Formation>> agents;
  std::vector<Eigen::Vector3d> published;
  explicit Team(int n) {
    for (int i = 0; i < n; ++i) agents.push_back(std::make_unique<Formation>(params_for(n, i)));
    published.assign(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  }
  // Returns the largest target speed of the step.
  double step(const Eigen::Vector3d& c, const Eigen::Vector3d& v, double yaw, double dt) {
    FormationInput in;
    in.centroid_position_m = c;
    in.centroid_velocity_mps = v;
    in.formation_yaw_rad = yaw;
    for (std::size_t k = 0; k < published.size(); ++k) {
      in.peer_target_m[k] = published[k] + dt * v;
      in.peer_valid[k] = true;
    }
    double max_speed = 0.0;
    std::vector<Eigen::Vector3d> next(published.size());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const Eigen::Vector3d before = agents[i]->target_m();
      next[i] = agents[i]->step(in, dt).target_m;
      max_speed = std::max(max_speed, (next[i] - before).norm() / dt);
    }
    published = next;
    return max_speed;
  }
};

class AgentFormationConvergence : public ::testing::TestWithParam<int> {};

TEST_P(AgentFormationConvergence, ConvergesFromAPerturbedStartWithBoundedSpeed) {
  const int n = GetParam();
  std::mt19937_64 rng(77 + static_cast<unsigned>(n));
  const Eigen::Vector3d c(2.0, -1.0, 1.5);
  const double yaw = 0.4;
  Team team(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d start =
        c + team.agents[static_cast<std::size_t>(i)]->offset_m(i, yaw) +
        Eigen::Vector3d(test::uniform(rng, -0.3, 0.3), test::uniform(rng, -0.3, 0.3),
                        test::uniform(rng, -0.2, 0.2));
    team.agents[static_cast<std::size_t>(i)]->reset(start);
    team.published[static_cast<std::size_t>(i)] = start;
  }
  const double dt = 0.01;
  const double cap = params_for(n, 0).max_correction_mps;
  for (int k = 0; k < 2000; ++k) {
    const double speed = team.step(c, Eigen::Vector3d::Zero(), yaw, dt);
    ASSERT_LE(speed, cap + 1e-12) << "step " << k;  // centroid at rest: correction only
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d want = c + team.agents[static_cast<std::size_t>(i)]->offset_m(i, yaw);
    EXPECT_LT((team.agents[static_cast<std::size_t>(i)]->target_m() - want).norm(), 1e-6)
        << "agent " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(TeamSize, AgentFormationConvergence, ::testing::Values(2, 3, 4, 6));

// GIVEN three of four agents' targets on their vertices about a centroid (one missing) WHEN
// the centroid is read back from them THEN it is that centroid; with none valid, none.
TEST(AgentFormation, TheCentroidOfPeersTargetsIsWhereTheyHoldTheTeam) {
  const Formation f(params_for(4, 0));
  const Eigen::Vector3d c_m(3.0, -1.0, 1.0);
  const double yaw_rad = 0.4;
  std::array<Eigen::Vector3d, kMaxAgents> target_m{};
  std::array<bool, kMaxAgents> valid{};
  for (int k = 1; k < 4; ++k) {
    target_m[static_cast<std::size_t>(k)] = c_m + f.offset_m(k, yaw_rad);
    valid[static_cast<std::size_t>(k)] = true;
  }
  target_m[2] += Eigen::Vector3d(0.03, 0.0, 0.0);  // one peer 3 cm off: a third of it
  Eigen::Vector3d got_m;
  ASSERT_TRUE(f.centroid_of_targets(target_m, valid, yaw_rad, got_m));
  EXPECT_LT((got_m - (c_m + Eigen::Vector3d(0.01, 0.0, 0.0))).norm(), 1e-12);
  valid.fill(false);
  EXPECT_FALSE(f.centroid_of_targets(target_m, valid, yaw_rad, got_m));
}

TEST(AgentFormation, TracksAMovingCentroidAndHoldsTheGraspDistance) {
  // Centroid on a circle of radius 2 m at 0.8 m/s (the paper's v_max), formation of 3.
  const int n = 3;
  Team team(n);
  const double dt = 0.01, speed = 0.8, radius = 2.0, w = speed / radius;
  auto centroid = [&](double t) {
    return Eigen::Vector3d(radius * std::cos(w * t), radius * std::sin(w * t), 1.0);
  };
  auto velocity = [&](double t) {
    return Eigen::Vector3d(-speed * std::sin(w * t), speed * std::cos(w * t), 0.0);
  };
  for (int i = 0; i < n; ++i) {  // start on the vertices
    const Eigen::Vector3d v0 =
        centroid(0.0) + team.agents[static_cast<std::size_t>(i)]->offset_m(i, 0.0);
    team.agents[static_cast<std::size_t>(i)]->reset(v0);
    team.published[static_cast<std::size_t>(i)] = v0;
  }
  const double cap = params_for(n, 0).max_correction_mps;
  double worst_centroid_err = 0.0, worst_distance_err = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const double max_speed = team.step(centroid(t), velocity(t), 0.0, dt);
    ASSERT_LE(max_speed, speed + cap + 1e-12) << "step " << k;
    if (t < 5.0) continue;  // transient from the start on the vertices
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& a : team.agents) mean += a->target_m();
    mean /= n;
    worst_centroid_err = std::max(worst_centroid_err, (mean - centroid(t)).norm());
    for (int i = 0; i < n; ++i)
      worst_distance_err =
          std::max(worst_distance_err,
                   std::fabs((team.agents[static_cast<std::size_t>(i)]->target_m() -
                              team.agents[static_cast<std::size_t>((i + 1) % n)]->target_m())
                                 .norm() -
                             1.2));
  }
  // With the velocity feed-forward the only disagreement left is the centroid's curvature
  // over one step (the peers' targets carried along a straight line): the errors must stay
  // well inside v dt = 8 mm.
  EXPECT_LT(worst_centroid_err, 0.1 * speed * dt);
  EXPECT_LT(worst_distance_err, 0.1 * speed * dt);
}

// Wall clock: cycles come late, early, or in bursts, and after a stall the agent node steps
// the core by no more than its cap. On a steady course the targets must not depend on when
// each agent cycled: a step that descended from where the last cycle left the target put
// it ahead of the centroid by v dt, and one that moved it by v dt lost what the cap cut
// off: either way an agent whose cycle came late stepped off its peers by millimetres
// (docs/results.md, "Wall clock").
TEST(AgentFormation, TargetsOnASteadyCourseDoNotDependOnTheCyclesTiming) {
  const int n = 3;
  const Eigen::Vector3d v(0.8, -0.2, 0.0);
  auto centroid = [&](double t) -> Eigen::Vector3d {
    return Eigen::Vector3d(1.0, 2.0, 1.0) + t * v;
  };
  const double cap_s = 0.01;  // the core's step, at most
  std::vector<std::unique_ptr<Formation>> agents;
  for (int i = 0; i < n; ++i) agents.push_back(std::make_unique<Formation>(params_for(n, i)));
  std::mt19937_64 rng(5);
  std::vector<double> last_s(static_cast<std::size_t>(n), -1.0);  // < 0: not cycled yet
  std::vector<double> wait_s(static_cast<std::size_t>(n), 0.0);
  double worst_m = 0.0;
  int long_steps = 0;
  for (int ms = 0; ms < 5000; ++ms) {
    const double t = 1e-3 * ms;
    for (int i = 0; i < n; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (last_s[iu] >= 0.0 && t - last_s[iu] < wait_s[iu]) continue;
      FormationInput in;
      in.centroid_position_m = centroid(t);
      in.centroid_velocity_mps = v;
      for (int k = 0; k < n; ++k) {  // the peers' targets as of now (carried by their age)
        const auto ku = static_cast<std::size_t>(k);
        in.peer_valid[ku] = k != i && last_s[ku] >= 0.0;
        if (in.peer_valid[ku]) in.peer_target_m[ku] = agents[ku]->target_m() + (t - last_s[ku]) * v;
      }
      const double interval_s = last_s[iu] >= 0.0 ? t - last_s[iu] : 0.0;
      if (interval_s > cap_s) ++long_steps;
      const Eigen::Vector3d target = agents[iu]->step(in, std::min(interval_s, cap_s)).target_m;
      last_s[iu] = t;
      wait_s[iu] = 1e-3 * static_cast<double>(std::uniform_int_distribution<int>(1, 25)(rng));
      worst_m = std::max(worst_m, (target - centroid(t) - agents[iu]->offset_m(i, 0.0)).norm());
    }
  }
  EXPECT_GT(long_steps, 100);
  EXPECT_LT(worst_m, 1e-9);
}

TEST(AgentFormation, WithoutPeersTheCentroidTermAlonePlacesTheTarget) {
  Formation f(params_for(2, 1));
  f.reset(Eigen::Vector3d(5.0, 5.0, 5.0));
  FormationInput in;
  in.centroid_position_m = Eigen::Vector3d(1.0, 0.0, 1.0);
  for (int k = 0; k < 5000; ++k) f.step(in, 0.01);  // 7.4 m at the 0.3 m/s cap, then e^{-2t}
  EXPECT_LT((f.target_m() - Eigen::Vector3d(0.4, 0.0, 1.0)).norm(), 1e-6);
}

TEST(AgentFormation, LaggingPeerPullsTheTargetBackToHoldTheGrasp) {
  // A peer that does not move (it is stuck): the distance term holds this agent's
  // target closer to the grasp distance than the centroid term alone would put it.
  Formation f(params_for(2, 0));
  FormationInput in;
  in.centroid_position_m = Eigen::Vector3d(0.5, 0.0, 1.0);  // centroid moved 0.5 m in +x
  in.peer_target_m[1] = Eigen::Vector3d(-0.6, 0.0, 1.0);    // peer still at the old spot
  in.peer_valid[1] = true;
  f.reset(Eigen::Vector3d(0.6, 0.0, 1.0));
  for (int k = 0; k < 3000; ++k) f.step(in, 0.01);
  const double alone_x = 1.1;  // centroid + offset
  EXPECT_LT(f.target_m().x(), alone_x - 0.1);
  EXPECT_GT(f.target_m().x(), 0.6);
}

TEST(AgentFormation, StepGuardKeepsLargeTimeStepsStable) {
  // dt = 0.2 s with a stiff distance gain: explicit descent would diverge without the guard.
  FormationParams p = params_for(2, 0);
  p.distance_gain_per_m2_s = 5.0;
  Formation a(p);
  p.agent_index = 1;
  Formation b(p);
  a.reset(Eigen::Vector3d(0.3, 0.1, 1.0));
  b.reset(Eigen::Vector3d(-0.9, -0.1, 1.0));
  FormationInput in;
  in.centroid_position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    FormationInput ia = in, ib = in;
    ia.peer_target_m[1] = b.target_m();
    ia.peer_valid[1] = true;
    ib.peer_target_m[0] = a.target_m();
    ib.peer_valid[0] = true;
    a.step(ia, 0.2);
    b.step(ib, 0.2);
  }
  EXPECT_NEAR((a.target_m() - b.target_m()).norm(), 1.2, 1e-6);
}

}  // namespace
}  // namespace coflow::agent
