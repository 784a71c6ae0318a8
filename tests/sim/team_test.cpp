// Teams of 2 to 16 with every default: the grasp frames on the payload's polygon, the
// stability of the 1 ms step, hover, conservation, the grasp constraint, the internal-force
// projector for N >= 3, and the substeps that keep a grasp stable when the payload is not
// the default one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

using test::quiet_config;
using test::team_scenario;

std::string team_name(const ::testing::TestParamInfo<int>& i) {
  return "N" + std::to_string(i.param);
}

ArmCommand hold_pose(const Simulator& sim, int id) {
  ArmCommand a;
  a.value = sim.hover(id).joint_rad;
  return a;
}

double max_drift_m(const SimState& a, const SimState& b) {
  double d = (a.payload.position_m - b.payload.position_m).norm();
  for (int i = 0; i < a.agent_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    d = std::max(d, (a.agents[iu].body.position_m - b.agents[iu].body.position_m).norm());
    d = std::max(d, (a.agents[iu].joint_rad - b.agents[iu].joint_rad).cwiseAbs().maxCoeff());
  }
  return d;
}

class SimTeam : public ::testing::TestWithParam<int> {};

// GIVEN N agents and the default payload THEN grasp i sits at angle 2 pi (i-1)/N on the
// formation circle (the payload polygon's vertex i, neighbours grasp_distance apart),
// each end-effector on its grasp point raised by the preload m_o g / (N k), and the
// payload's inertia is the polygon plate's (N >= 3) or the bar's (N = 2).
TEST_P(SimTeam, GraspFramesSitAtThePolygonVertices) {
  const int n = GetParam();
  const scenario::Scenario s = team_scenario(n);
  const SimConfig c = quiet_config();
  const Simulator sim(s, c);
  const double r = scenario::formation_radius_m(s.team);
  const InitialCondition& ic = sim.initial_condition();
  const Eigen::Vector3d centre = sim.payload().position_m;
  const double preload_m = s.payload.mass_kg * c.gravity_mps2 / n / c.grasp.stiffness_n_per_m;
  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Eigen::Vector3d& o = ic.grasps[iu].offset_m;
    const double phi = 2.0 * M_PI * i / n;
    EXPECT_NEAR((o - Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0.0)).norm(), 0.0, 1e-12)
        << "grasp " << i + 1;
    const Eigen::Vector3d& next = ic.grasps[static_cast<std::size_t>((i + 1) % n)].offset_m;
    EXPECT_NEAR((o - next).norm(), s.team.grasp_distance_m, 1e-12) << "grasp " << i + 1;
    const Eigen::Vector3d ee = sim.kinematics(i + 1).ee_position_m;
    EXPECT_NEAR((ee - (centre + o + Eigen::Vector3d(0.0, 0.0, preload_m))).norm(), 0.0, 1e-12)
        << "agent " << i + 1;
  }
  EXPECT_DOUBLE_EQ(s.payload.mass_kg, 0.25 * n);
  if (n == 2) {
    EXPECT_EQ(s.payload.inertia_kgm2, scenario::Payload{}.inertia_kgm2);
  } else {
    EXPECT_EQ(s.payload.inertia_kgm2,
              scenario::polygon_plate_inertia_kgm2(n, r, s.payload.mass_kg));
  }
}

// GIVEN every default THEN the 1 ms step is stable without substeps: the payload that
// follows the team keeps the stability number where the two-agent bar has it (0.435).
TEST_P(SimTeam, DefaultStepNeedsNoSubsteps) {
  const int n = GetParam();
  const Simulator sim(team_scenario(n), SimConfig{});
  const auto& b = sim.stability_breakdown();
  std::printf(
      "N = %d: stability number %.3f (stiffness %.3f, damping %.3f, fastest mode %.0f rad/s)\n", n,
      sim.stability_number(), b.grasp_stiffness, b.grasp_damping, b.fastest_mode_rad_s);
  RecordProperty("stability_number", std::to_string(sim.stability_number()));
  EXPECT_LE(sim.stability_number(), Simulator::kSubstepTarget);
  EXPECT_EQ(sim.substeps(), 1);
}

// GIVEN every default (mocap noise and downwash on: side by side, downwash is exactly 1)
// WHEN commanded the hover inputs for 3 s THEN the team stays put: rounding only, as for
// two agents (hover_test.cpp): 1e-9 m, internal force at rounding, each grasp m_o g / N.
TEST_P(SimTeam, HoverHoldsWithEveryDefault) {
  const int n = GetParam();
  const scenario::Scenario s = team_scenario(n);
  const SimConfig c;
  Simulator sim(s, c);
  const SimState start = sim.state();
  for (int id = 1; id <= n; ++id) {
    const AgentDynamicsTerms t = sim.agent_dynamics(id);
    EXPECT_LT(t.acceleration.head(t.dof).cwiseAbs().maxCoeff(), 1e-9) << "agent " << id;
  }
  EXPECT_LT(sim.payload_acceleration().cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_EQ(sim.advance(3.0), AdvanceResult::kOk);
  EXPECT_LT(max_drift_m(start, sim.state()), 1e-9);
  EXPECT_LT(sim.internal_force_norm_n(), 1e-9);
  for (int id = 1; id <= n; ++id)
    EXPECT_NEAR(sim.grasp(id).on_payload.force_n.z(), s.payload.mass_kg * c.gravity_mps2 / n, 1e-9);
}

// GIVEN gravity, thrust and damping off WHEN the grasped team drifts and spins THEN
// momentum and energy are conserved to first order, as for two agents
// (conservation_test.cpp: below 1e-3 relative at 1 ms, halving with the step).
TEST_P(SimTeam, MomentumAndEnergyWithoutExternalForces) {
  const int n = GetParam();
  scenario::Scenario s = team_scenario(n);
  s.manipulator.omega_min_rad_s = 0.0;
  const test::Drift coarse = test::unforced_drift(s, 0.001, 2.0);
  const test::Drift fine = test::unforced_drift(s, 0.0005, 2.0);
  std::printf("N = %d drift at 1 ms: L %.3e  H %.3e  E %.3e; at 0.5 ms: L %.3e  H %.3e  E %.3e\n",
              n, coarse.linear_rel, coarse.angular_rel, coarse.energy_rel, fine.linear_rel,
              fine.angular_rel, fine.energy_rel);
  EXPECT_LT(coarse.linear_rel, 1e-3);
  EXPECT_LT(coarse.angular_rel, 1e-3);
  EXPECT_LT(coarse.energy_rel, 1e-3);
  EXPECT_GT(coarse.linear_rel / fine.linear_rel, 1.5);
  EXPECT_LT(coarse.linear_rel / fine.linear_rel, 2.6);
  EXPECT_GT(coarse.angular_rel / fine.angular_rel, 1.5);
  EXPECT_LT(coarse.angular_rel / fine.angular_rel, 2.6);
  EXPECT_GT(coarse.energy_rel / fine.energy_rel, 1.5);
  EXPECT_LT(coarse.energy_rel / fine.energy_rel, 2.6);
}

// GIVEN seeded random rotor perturbations (+-15 % thrust, new every 50 ms) on every agent
// WHEN flown for 3 s THEN the grasp error stays below what one agent's largest force and
// torque can stretch the spring by (f_max / k, tau_max / k_r), as for two agents.
TEST_P(SimTeam, GraspConstraintErrorStaysBounded) {
  const int n = GetParam();
  const scenario::Scenario s = team_scenario(n);
  const SimConfig c = quiet_config();
  Simulator sim(s, c);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.85, 1.15);
  const scenario::Manipulator& m = s.manipulator;
  const double f_max = 4.0 * m.k_f * m.omega_max_rad_s * m.omega_max_rad_s;
  const double tau_max = f_max * m.rotor_arm_m;
  double max_pos = 0.0;
  double max_rot = 0.0;
  double max_internal = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 50 == 0) {
      for (int id = 1; id <= n; ++id) {
        RotorVector w = sim.hover(id).rotor_speed_rad_s;
        for (int r = 0; r < 4; ++r) w[r] *= std::sqrt(u(rng));
        sim.apply_command(id, w, hold_pose(sim, id));
      }
    }
    ASSERT_EQ(sim.step(), AdvanceResult::kOk);
    for (int id = 1; id <= n; ++id) {
      max_pos = std::max(max_pos, sim.grasp(id).position_error_m.norm());
      max_rot = std::max(max_rot, sim.grasp(id).rotation_error_rad());
    }
    max_internal = std::max(max_internal, sim.internal_force_norm_n());
  }
  std::printf(
      "N = %d max grasp error %.3e m, %.3e rad (bounds %.3e m, %.3e rad); internal %.2f N\n", n,
      max_pos, max_rot, f_max / c.grasp.stiffness_n_per_m,
      tau_max / c.grasp.rot_stiffness_nm_per_rad, max_internal);
  EXPECT_LT(max_pos, f_max / c.grasp.stiffness_n_per_m);
  EXPECT_LT(max_rot, tau_max / c.grasp.rot_stiffness_nm_per_rad);
  EXPECT_GT(max_pos, 0.0);
  EXPECT_GT(max_internal, 0.0);
}

// The projector on the grasp points of a regular polygon, by hand-made cases:
//  - equal and opposite squeezing forces (one pair along an edge, or all N radially
//    inwards with equal magnitude, which sum to zero with zero moment) are all internal;
//  - a uniform lift (each grasp m_o g / N up) has no internal part, and adding it to a
//    squeeze leaves the squeeze's internal part unchanged;
//  - the paper's distribution (4) with c_i = 1/N of any net wrench has none.
TEST_P(SimTeam, InternalForceProjectorOnThePolygon) {
  const int n = GetParam();
  const Simulator sim(team_scenario(n), quiet_config());
  const std::array<GraspPoint, kMaxAgents>& g = sim.initial_condition().grasps;
  const InternalForceProjector proj(g, n);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  const auto at = [](int i) { return static_cast<std::size_t>(i); };

  std::array<Wrench, kMaxAgents> edge{};
  const Eigen::Vector3d e12 = (g[1].offset_m - g[0].offset_m).normalized();
  edge[0].force_n = r * (3.0 * e12);  // grasp 1 and 2 pull towards each other
  edge[1].force_n = r * (-3.0 * e12);
  const auto edge_res = proj.project(r, edge);
  EXPECT_NEAR(edge_res.force_norm_n, 3.0 * std::sqrt(2.0), 1e-12);
  EXPECT_LT(edge_res.torque_norm_nm, 1e-12);
  EXPECT_LT(edge_res.net_wrench.norm(), 1e-12);

  std::array<Wrench, kMaxAgents> squeeze{};
  for (int i = 0; i < n; ++i) squeeze[at(i)].force_n = r * (-2.0 * g[at(i)].offset_m.normalized());
  const auto squeeze_res = proj.project(r, squeeze);
  EXPECT_NEAR(squeeze_res.force_norm_n, 2.0 * std::sqrt(n), 1e-12);
  EXPECT_LT(squeeze_res.torque_norm_nm, 1e-12);
  EXPECT_LT(squeeze_res.net_wrench.norm(), 1e-12);

  const double weight_n = 0.25 * n * 9.81;
  std::array<Wrench, kMaxAgents> lift{};
  std::array<Wrench, kMaxAgents> both{};
  for (int i = 0; i < n; ++i) {
    lift[at(i)].force_n = Eigen::Vector3d(0.0, 0.0, weight_n / n);
    both[at(i)].force_n = lift[at(i)].force_n + squeeze[at(i)].force_n;
  }
  const auto lift_res = proj.project(r, lift);
  EXPECT_LT(lift_res.force_norm_n, 1e-12);
  EXPECT_LT(lift_res.torque_norm_nm, 1e-12);
  EXPECT_NEAR((r * lift_res.net_wrench.head<3>() - Eigen::Vector3d(0.0, 0.0, weight_n)).norm(), 0.0,
              1e-12);
  EXPECT_NEAR(proj.project(r, both).force_norm_n, squeeze_res.force_norm_n, 1e-12);

  // Paper (4): c_i E_i^+ = [c I, -c S(r_i) Pi^-1; 0, c Pi^-1], Pi = I + sum c S S^T.
  auto skew = [](const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
  };
  const double c_i = 1.0 / n;
  Eigen::Matrix3d pi = Eigen::Matrix3d::Identity();
  for (int i = 0; i < n; ++i)
    pi += c_i * skew(g[at(i)].offset_m) * skew(g[at(i)].offset_m).transpose();
  const Eigen::Vector3d f_net(1.0, -2.0, weight_n);
  const Eigen::Vector3d t_net(0.3, 0.7, -0.2);
  std::array<Wrench, kMaxAgents> paper{};
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d s = skew(g[at(i)].offset_m);
    paper[at(i)].force_n = r * (c_i * f_net - c_i * s * pi.inverse() * t_net);
    paper[at(i)].torque_nm = r * (c_i * pi.inverse() * t_net);
  }
  const auto paper_res = proj.project(r, paper);
  EXPECT_LT(paper_res.force_norm_n, 1e-12);
  EXPECT_LT(paper_res.torque_norm_nm, 1e-12);
  EXPECT_NEAR((paper_res.net_wrench.head<3>() - f_net).norm(), 0.0, 1e-12);
  EXPECT_NEAR((paper_res.net_wrench.tail<3>() - t_net).norm(), 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Teams, SimTeam, ::testing::Values(2, 3, 4, 8, 16), team_name);

// Every allowed team size, not only the ones above, needs no substep by default.
TEST(SimTeamSizes, EveryAllowedSizeSteps1msWithoutSubsteps) {
  for (int n = 2; n <= scenario::kMaxTeamSize; ++n) {
    const Simulator sim(team_scenario(n), SimConfig{});
    EXPECT_LE(sim.stability_number(), Simulator::kSubstepTarget) << "N = " << n;
    EXPECT_EQ(sim.substeps(), 1) << "N = " << n;
  }
  scenario::Scenario s = team_scenario(2);
  s.team.agents = scenario::kMaxTeamSize + 1;
  EXPECT_THROW(Simulator(s, SimConfig{}), std::invalid_argument);
}

// The payload given explicitly with a bar's inertia on four agents (what every default
// was before the payload followed the team; the simulator refused it with stability
// number 4.6): the constructor chooses substeps, the team hovers, a perturbed run stays
// bounded, and the same run forced to one substep diverges.
TEST(SimSubsteps, BarOnFourAgentsTakesSubstepsInsteadOfRefusing) {
  scenario::Scenario s = team_scenario(4);
  s.payload = scenario::Payload{};  // 0.5 kg, {0.002, 0.06, 0.06} kg m^2
  Simulator sim(s, quiet_config());
  std::printf("bar on 4 agents: number %.2f per 1 ms step -> %d substeps, %.3f per substep\n",
              sim.stability_number(), sim.substeps(), sim.substep_stability_number());
  EXPECT_GT(sim.stability_number(), 1.0);
  EXPECT_GT(sim.substeps(), 1);
  EXPECT_LE(sim.substep_stability_number(), Simulator::kSubstepTarget);
  const SimState start = sim.state();
  ASSERT_EQ(sim.advance(1.0), AdvanceResult::kOk);
  EXPECT_LT(max_drift_m(start, sim.state()), 1e-9);
  EXPECT_EQ(sim.step_count(), 1000U);  // substeps change the integration, not the clock
  EXPECT_EQ(sim.time_ns(), 1000000000);

  SimConfig one = quiet_config();
  one.substeps = 1;
  Simulator bad(s, one);
  for (Simulator* x : {&sim, &bad}) {
    RotorVector w = x->hover(1).rotor_speed_rad_s * std::sqrt(1.01);
    x->apply_command(1, w, hold_pose(*x, 1));
  }
  AdvanceResult r = AdvanceResult::kOk;
  for (int k = 0; k < 2000 && r == AdvanceResult::kOk; ++k) r = bad.step();
  EXPECT_EQ(r, AdvanceResult::kDiverged);
  ASSERT_EQ(sim.advance(2.0), AdvanceResult::kOk);
  for (int id = 1; id <= 4; ++id) EXPECT_LT(sim.grasp(id).position_error_m.norm(), 1e-3);
}

// GIVEN a stable two-agent run WHEN integrated with 1 and with 2 forced substeps THEN both
// agree to the integrator's first order (h = 1 ms vs 0.5 ms: ~1e-4 m after 1 s of an
// asymmetric thrust step) but not bitwise; mocap and the clock are unaffected.
TEST(SimSubsteps, ForcedSubstepsRefineTheSameRun) {
  const scenario::Scenario s = team_scenario(2);
  SimConfig c1 = quiet_config();
  c1.substeps = 1;
  SimConfig c2 = c1;
  c2.substeps = 2;
  Simulator a(s, c1);
  Simulator b(s, c2);
  for (Simulator* x : {&a, &b})
    x->apply_command(1, x->hover(1).rotor_speed_rad_s * 1.02, hold_pose(*x, 1));
  MocapFrame fa;
  MocapFrame fb;
  int frames = 0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(a.step(), AdvanceResult::kOk);
    ASSERT_EQ(b.step(), AdvanceResult::kOk);
    while (a.poll_mocap(fa)) {
      ASSERT_TRUE(b.poll_mocap(fb));
      EXPECT_EQ(fa.frame_number, fb.frame_number);
      EXPECT_EQ(fa.release_time_ns, fb.release_time_ns);
      ++frames;
    }
    EXPECT_FALSE(b.poll_mocap(fb));
  }
  EXPECT_EQ(frames, 100);
  const double moved_m =
      (a.payload().position_m - a.initial_condition().state.payload.position_m).norm();
  const double diff_m = (a.payload().position_m - b.payload().position_m).norm();
  std::printf("1 vs 2 substeps after 1 s: payload moved %.3e m, runs differ by %.3e m\n", moved_m,
              diff_m);
  EXPECT_GT(moved_m, 0.05);
  EXPECT_GT(diff_m, 0.0);
  EXPECT_LT(diff_m, 1e-2 * moved_m);
}

}  // namespace
}  // namespace coflow::sim
