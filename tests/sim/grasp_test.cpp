// The rigid grasp and the internal force.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

using test::default_scenario;
using test::quiet_config;

RotorVector scaled_hover(const Simulator& sim, int id, double thrust_factor) {
  // Thrust ~ w^2: scale speeds by sqrt(factor).
  return sim.hover(id).rotor_speed_rad_s * std::sqrt(thrust_factor);
}

ArmCommand hold_pose(const Simulator& sim, int id) {
  ArmCommand a;
  a.value = sim.hover(id).joint_rad;
  return a;
}

// GIVEN hover WHEN both agents step their thrust by the same 10 % THEN the team
// accelerates up as one and the grasp wrenches all go into the payload (internal force
// stays at rounding level); WHEN only agent 1 does THEN internal force appears.
TEST(SimInternalForce, SymmetricStepHasNoneOneSidedStepShowsIt) {
  Simulator both(default_scenario(), quiet_config());
  Simulator one(default_scenario(), quiet_config());
  for (int id = 1; id <= 2; ++id)
    both.apply_command(id, scaled_hover(both, id, 1.1), hold_pose(both, id));
  one.apply_command(1, scaled_hover(one, 1, 1.1), hold_pose(one, 1));
  double max_both = 0.0;
  double max_one = 0.0;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(both.step(), AdvanceResult::kOk);
    ASSERT_EQ(one.step(), AdvanceResult::kOk);
    max_both = std::max(max_both, both.internal_force_norm_n());
    max_one = std::max(max_one, one.internal_force_norm_n());
  }
  std::printf("max internal force: symmetric step %.3e N, one-sided step %.3e N\n", max_both,
              max_one);
  EXPECT_GT(both.payload().velocity_mps.z(), 0.05);  // the step did lift the team
  EXPECT_LT(max_both, 1e-6);
  // Agent 1 adds ~1.9 N; a share of order one newton must go into squeezing/twisting.
  EXPECT_GT(max_one, 0.1);
}

// GIVEN seeded random rotor perturbations (+-15 % thrust, new every 50 ms) WHEN flown for
// 3 s THEN the grasp constraint error stays below what the spring can be stretched by
// the largest force an agent can exert: (all rotors at omega_max) / k, and the rotation
// error below the largest rotor torque / k_r.
TEST(SimGrasp, ConstraintErrorStaysBounded) {
  const scenario::Scenario s = default_scenario();
  const SimConfig c = quiet_config();
  Simulator sim(s, c);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.85, 1.15);
  const scenario::Manipulator& m = s.manipulator;
  const double f_max = 4.0 * m.k_f * m.omega_max_rad_s * m.omega_max_rad_s;
  const double tau_max = f_max * m.rotor_arm_m;
  double max_pos = 0.0;
  double max_rot = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 50 == 0) {
      for (int id = 1; id <= 2; ++id) {
        RotorVector w = sim.hover(id).rotor_speed_rad_s;
        for (int r = 0; r < 4; ++r) w[r] *= std::sqrt(u(rng));
        sim.apply_command(id, w, hold_pose(sim, id));
      }
    }
    ASSERT_EQ(sim.step(), AdvanceResult::kOk);
    for (int id = 1; id <= 2; ++id) {
      max_pos = std::max(max_pos, sim.grasp(id).position_error_m.norm());
      max_rot = std::max(max_rot, sim.grasp(id).rotation_error_rad());
    }
  }
  std::printf("max grasp error: %.3e m, %.3e rad (bounds %.3e m, %.3e rad)\n", max_pos, max_rot,
              f_max / c.grasp.stiffness_n_per_m, tau_max / c.grasp.rot_stiffness_nm_per_rad);
  EXPECT_LT(max_pos, f_max / c.grasp.stiffness_n_per_m);
  EXPECT_LT(max_rot, tau_max / c.grasp.rot_stiffness_nm_per_rad);
  EXPECT_GT(max_pos, 0.0);
}

// The decomposition itself: seeded random wrenches.
TEST(SimInternalForce, ProjectionIsTheNullSpaceOfTheGraspMap) {
  std::array<GraspPoint, kMaxAgents> g{};
  const int n = 3;
  g[0].offset_m = {0.7, 0.0, 0.0};
  g[1].offset_m = {-0.35, 0.6, 0.05};
  g[2].offset_m = {-0.35, -0.6, -0.05};
  const InternalForceProjector proj(g, n);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd(0.0, 3.0);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  for (int trial = 0; trial < 50; ++trial) {
    std::array<Wrench, kMaxAgents> w{};
    for (int i = 0; i < n; ++i) {
      w[static_cast<std::size_t>(i)].force_n = {nd(rng), nd(rng), nd(rng)};
      w[static_cast<std::size_t>(i)].torque_nm = {nd(rng), nd(rng), nd(rng)};
    }
    std::array<Wrench, kMaxAgents> internal{};
    const auto res = proj.project(r, w, &internal);
    // The internal part exerts no net wrench on the payload ...
    const auto res_int = proj.project(r, internal);
    EXPECT_LT(res_int.net_wrench.norm(), 1e-12);
    // ... is idempotent ...
    std::array<Wrench, kMaxAgents> twice{};
    proj.project(r, internal, &twice);
    for (int i = 0; i < n; ++i)
      EXPECT_LT((twice[static_cast<std::size_t>(i)].force_n -
                 internal[static_cast<std::size_t>(i)].force_n)
                    .norm(),
                1e-12);
    // ... and the rest (w - w_int) is the minimum-norm wrench set with the same net wrench,
    // hence orthogonal to the internal part.
    double dot = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      dot += (w[iu].force_n - internal[iu].force_n).dot(internal[iu].force_n) +
             (w[iu].torque_nm - internal[iu].torque_nm).dot(internal[iu].torque_nm);
    }
    EXPECT_NEAR(dot, 0.0, 1e-9);
    EXPECT_GT(res.force_norm_n, 0.0);
  }
}

// For two agents holding a bar at +-d/2 a pure squeeze is all internal, and the paper's
// force distribution lambda_i = c_i E_i^+ w (c_i = 1/2) has none.
TEST(SimInternalForce, SqueezeIsInternalPaperDistributionIsNot) {
  std::array<GraspPoint, kMaxAgents> g{};
  g[0].offset_m = {0.6, 0.0, 0.0};
  g[1].offset_m = {-0.6, 0.0, 0.0};
  const InternalForceProjector proj(g, 2);
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  std::array<Wrench, kMaxAgents> squeeze{};
  squeeze[0].force_n = {-4.0, 0.0, 0.0};
  squeeze[1].force_n = {4.0, 0.0, 0.0};
  EXPECT_NEAR(proj.project(r, squeeze).force_norm_n, std::sqrt(32.0), 1e-12);

  // Paper (4): c_i E_i^+ = [c I, -c S(r_i) Pi^-1; 0, c Pi^-1], Pi = I + sum c S S^T.
  Eigen::Matrix3d pi = Eigen::Matrix3d::Identity();
  auto skew = [](const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
  };
  for (int i = 0; i < 2; ++i)
    pi += 0.5 * skew(g[static_cast<std::size_t>(i)].offset_m) *
          skew(g[static_cast<std::size_t>(i)].offset_m).transpose();
  const Eigen::Vector3d f_net(1.0, -2.0, 9.0);
  const Eigen::Vector3d t_net(0.3, 0.7, -0.2);
  std::array<Wrench, kMaxAgents> paper{};
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Eigen::Matrix3d s = skew(g[iu].offset_m);
    paper[iu].force_n = 0.5 * f_net - 0.5 * s * pi.inverse() * t_net;
    paper[iu].torque_nm = 0.5 * pi.inverse() * t_net;
  }
  const auto res = proj.project(r, paper);
  EXPECT_LT(res.force_norm_n, 1e-12);
  EXPECT_LT(res.torque_norm_nm, 1e-12);
  EXPECT_NEAR((res.net_wrench.head<3>() - f_net).norm(), 0.0, 1e-12);
  EXPECT_NEAR((res.net_wrench.tail<3>() - t_net).norm(), 0.0, 1e-12);
}

// GIVEN the default grasp THEN the explicit step is stable (number < 1) with one substep;
// GIVEN a grasp 200 times stiffer THEN the number says unstable: forced to one substep the
// run diverges, while the automatic count takes enough substeps to bring the number to
// the target and the same perturbed run stays bounded.
TEST(SimGrasp, StabilityNumberPredictsDivergence) {
  Simulator ok(default_scenario(), quiet_config());
  const auto& b = ok.stability_breakdown();
  std::printf(
      "stability number (default grasp): %.3f (stiffness %.3f, damping %.3f, servo %.3f, "
      "fastest grasp mode %.1f rad/s)\n",
      ok.stability_number(), b.grasp_stiffness, b.grasp_damping, b.servo_damping,
      b.fastest_mode_rad_s);
  EXPECT_LT(ok.stability_number(), Simulator::kSubstepTarget);
  EXPECT_EQ(ok.substeps(), 1);
  EXPECT_EQ(ok.substep_stability_number(), ok.stability_number());
  SimConfig stiff = quiet_config();
  stiff.grasp.stiffness_n_per_m *= 200.0;
  Simulator automatic(default_scenario(), stiff);
  EXPECT_GT(automatic.stability_number(), 1.0);
  EXPECT_GT(automatic.substeps(), 1);
  EXPECT_LE(automatic.substep_stability_number(), Simulator::kSubstepTarget);
  std::printf("200x stiffer grasp: number %.2f per 1 ms step, %d substeps, %.3f per substep\n",
              automatic.stability_number(), automatic.substeps(),
              automatic.substep_stability_number());
  stiff.substeps = 1;
  Simulator bad(default_scenario(), stiff);
  EXPECT_EQ(bad.substeps(), 1);
  EXPECT_GT(bad.substep_stability_number(), 1.0);
  // Perturb the balance slightly; an unstable mode then grows without bound.
  for (Simulator* sim : {&automatic, &bad})
    sim->apply_command(1, scaled_hover(*sim, 1, 1.01), hold_pose(*sim, 1));
  AdvanceResult r = AdvanceResult::kOk;
  for (int k = 0; k < 2000 && r == AdvanceResult::kOk; ++k) r = bad.step();
  EXPECT_EQ(r, AdvanceResult::kDiverged);
  EXPECT_TRUE(bad.diverged());
  EXPECT_EQ(bad.advance(0.001), AdvanceResult::kDiverged);  // sticky
  ASSERT_EQ(automatic.advance(2.0), AdvanceResult::kOk);
  // 1 % more thrust on one agent (~0.2 N) stretches the 1e6 N/m grasp by well under 1 mm.
  EXPECT_LT(automatic.grasp(1).position_error_m.norm(), 1e-3);
}

}  // namespace
}  // namespace coflow::sim
