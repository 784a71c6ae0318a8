// Tracking controller on (6): hover statics and closed loop against the test plant.
#include "coflow/agent/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "coflow/agent/mixer.hpp"
#include "coflow/agent/rotation.hpp"
#include "test_plant.hpp"
#include "test_support.hpp"

namespace coflow::agent {
namespace {

struct Rig {
  scenario::Manipulator m;
  ManipulatorParams params;
  PayloadShare payload;
  DynamicsModel model;
  TrackingController controller;
  Mixer mixer;
  Rig(scenario::Airframe frame, int dof, int agents, const ControlGains& gains = ControlGains{})
      : m(test::manipulator(frame, dof)),
        params(manipulator_params_from(m)),
        payload(share(agents)),
        model(params, payload),
        controller(model, gains),
        mixer(params.rotors) {}
  static PayloadShare share(int agents) {
    scenario::Team team;
    team.agents = agents;
    return payload_share_from(scenario::Payload{}, team, 0.0);
  }
  ControlState state_of(const test::Plant& p) const {
    ControlState s;
    s.position_m = p.q.head<3>();
    s.velocity_mps = p.qd.head<3>();
    s.rotation = p.rotation();
    s.angular_velocity_rad_s = p.angular_velocity_body();
    s.joints_rad = p.q.tail(model.dof() - 6);
    s.joint_rates_rad_s = p.qd.tail(model.dof() - 6);
    return s;
  }
};

class AgentHoverThrust : public ::testing::TestWithParam<std::tuple<scenario::Airframe, int, int>> {
};

TEST_P(AgentHoverThrust, IsExactlyManipulatorPlusPayloadShareWeight) {
  // GIVEN the manipulator at rest exactly on its reference (level, arm in some posture),
  // THEN the thrust is (m_i + m_o / N) g, and so is the sum of k_f omega^2.
  const auto [frame, dof, agents] = GetParam();
  Rig rig(frame, dof, agents);
  ControlState s;
  s.position_m = Eigen::Vector3d(1.0, 2.0, 1.5);
  s.rotation = rotation_from_euler(0.0, 0.0, 0.7);
  s.joints_rad = VectorJ::Constant(dof, -0.4);  // swung forward (towards +x)
  s.joint_rates_rad_s = VectorJ::Zero(dof);
  ControlReference ref;
  ref.position_m = s.position_m;
  ref.yaw_rad = 0.7;
  ref.joints_rad = s.joints_rad;
  ref.joint_rates_rad_s = VectorJ::Zero(dof);
  ref.joint_accels_rad_s2 = VectorJ::Zero(dof);
  ControlOutput out;
  rig.controller.update(s, ref, out);
  const double weight_n =
      (rig.m.total_mass_kg() + scenario::Payload{}.mass_kg / agents) * rig.params.gravity_mps2;
  EXPECT_NEAR(out.thrust_n, weight_n, 1e-12 * weight_n);
  const MixerOutput mix = rig.mixer.mix(out.thrust_n, out.moment_body_nm);
  ASSERT_EQ(mix.saturation_flags, 0u);
  EXPECT_NEAR(mix.thrust_n.sum(), weight_n, 1e-9 * weight_n);
  const double from_speeds = rig.params.rotors.k_f * mix.rotor_speed_rad_s.squaredNorm();
  EXPECT_NEAR(from_speeds, weight_n, 1e-9 * weight_n);
  // The arm's and payload's weight hang off the body centre: the rotors hold that moment.
  EXPECT_LT(out.moment_body_nm.y(), 0.0);  // nose-up moment: the arm pulls the nose down
  EXPECT_NEAR(out.moment_body_nm.x(), 0.0, 1e-12);
  EXPECT_NEAR(out.moment_body_nm.z(), 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Configurations, AgentHoverThrust,
                         ::testing::Values(std::make_tuple(scenario::Airframe::kQuadX, 2, 2),
                                           std::make_tuple(scenario::Airframe::kQuadX, 2, 3),
                                           std::make_tuple(scenario::Airframe::kHex, 1, 2),
                                           std::make_tuple(scenario::Airframe::kHex, 3, 4)));

// Runs the controller at 250 Hz on the plant at 1 kHz (zero-order hold).
template <typename RefFn, typename CheckFn>
void fly(Rig& rig, test::Plant& plant, double duration_s, RefFn ref_at, CheckFn check) {
  const double dt_plant = 0.001;
  const int ratio = 4;
  ControlOutput out;
  const int steps = static_cast<int>(std::lround(duration_s / dt_plant));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt_plant;
    if (k % ratio == 0) {
      const ControlReference ref = ref_at(t);
      rig.controller.update(rig.state_of(plant), ref, out);
      const MixerOutput mix = rig.mixer.mix(out.thrust_n, out.moment_body_nm);
      plant.omega_cmd = mix.rotor_speed_rad_s;
      plant.joint_torque = out.joint_torque_nm;
      check(t, ref, out, mix);
    }
    plant.step(dt_plant);
  }
}

ControlReference hover_ref(const Eigen::Vector3d& p, double yaw, const VectorJ& joints) {
  ControlReference r;
  r.position_m = p;
  r.yaw_rad = yaw;
  r.joints_rad = joints;
  r.joint_rates_rad_s = VectorJ::Zero(joints.size());
  r.joint_accels_rad_s2 = VectorJ::Zero(joints.size());
  return r;
}

// The position and velocity gains are taken in the reference heading's frame (x along the
// heading, y across it): a plate's softer lateral gain (make_agent_config) must act across
// the body's heading whatever the heading, not along world y.
TEST(AgentController, PositionGainsActInTheReferenceHeadingsFrame) {
  const auto desired = [](const ControlGains& gains, double yaw, const Eigen::Vector3d& error_m,
                          const Eigen::Vector3d& velocity_error_mps) {
    Rig rig(scenario::Airframe::kQuadX, 2, 3, gains);
    ControlState s;
    s.position_m = Eigen::Vector3d(1.0, 2.0, 1.0);
    s.velocity_mps = -velocity_error_mps;
    s.rotation = rotation_from_euler(0.0, 0.0, yaw);
    s.joints_rad = VectorJ::Constant(2, -0.4);
    s.joint_rates_rad_s = VectorJ::Zero(2);
    const ControlReference ref = hover_ref(s.position_m + error_m, yaw, s.joints_rad);
    ControlOutput out;
    rig.controller.update(s, ref, out);
    return Eigen::Vector3d(out.rotation_desired.col(2));
  };
  ControlGains soft_y;
  soft_y.position_kp_per_s2 = Eigen::Vector3d(6.0, 3.0, 8.0);
  soft_y.velocity_kd_per_s = Eigen::Vector3d(4.0, 2.0, 5.0);
  ControlGains iso_6;  // the defaults: 6 and 4 in x and y
  ControlGains iso_3;
  iso_3.position_kp_per_s2 = Eigen::Vector3d(3.0, 3.0, 8.0);
  iso_3.velocity_kd_per_s = Eigen::Vector3d(2.0, 2.0, 5.0);
  const Eigen::Vector3d ex(0.1, 0.0, 0.0);
  const Eigen::Vector3d vx(0.05, 0.0, 0.0);
  // Heading along world x: a world-x error is along the heading (gain 6, 4).
  EXPECT_LT((desired(soft_y, 0.0, ex, vx) - desired(iso_6, 0.0, ex, vx)).norm(), 1e-12);
  // Heading along world y: the same error is across the heading (gain 3, 2).
  EXPECT_LT((desired(soft_y, M_PI / 2, ex, vx) - desired(iso_3, M_PI / 2, ex, vx)).norm(), 1e-12);
  EXPECT_GT((desired(soft_y, M_PI / 2, ex, vx) - desired(iso_6, M_PI / 2, ex, vx)).norm(), 1e-3);
  // At 45 degrees both gains share it: the tilt lies off the error's direction, towards the
  // heading (the stiffer axis).
  const Eigen::Vector3d b3 = desired(soft_y, M_PI / 4, ex, Eigen::Vector3d::Zero());
  EXPECT_GT(b3.x(), 0.0);
  EXPECT_GT(b3.y(), 0.01 * b3.x());
  // Equal x and y gains: every heading gives the world-axis result.
  EXPECT_LT((desired(iso_6, 0.9, ex, vx) - desired(iso_6, 0.0, ex, vx)).norm(), 1e-12);
}

class AgentClosedLoopRecovery
    : public ::testing::TestWithParam<std::tuple<scenario::Airframe, int>> {};

TEST_P(AgentClosedLoopRecovery, ReturnsFromAnOffsetToTheReference) {
  // GIVEN the manipulator 0.36 m off its hover reference, tilted, yawed 0.5 rad away and
  // with the arm bent away from its reference (the light quadrotor with the paper's
  // 2-DOF arm, the hexacopter with the experiment's 1-DOF arm),
  // WHEN the controller flies it on the plant for 5 s, THEN it is back on the reference.
  const auto [frame, dof] = GetParam();
  Rig rig(frame, dof, 2);
  test::Plant plant(rig.model, rig.m);
  plant.q.head<6>() << 0.3, -0.2, 0.8, 0.05, -0.05, 0.0;
  VectorJ joints(dof);
  for (int j = 0; j < dof; ++j) {
    joints[j] = j == 0 ? 0.5 : -0.5;
    plant.q[6 + j] = 0.6 * joints[j];
  }
  const Eigen::Vector3d target(0.0, 0.0, 1.0);
  const double yaw = 0.5;
  fly(
      rig, plant, 5.0, [&](double) { return hover_ref(target, yaw, joints); },
      [](double, const ControlReference&, const ControlOutput&, const MixerOutput&) {});
  // Slowest closed-loop pole of the position PD (kp 6, kv 4) decays as e^{-2t}: the
  // 0.36 m offset is down to ~2e-5 m after 5 s; 1e-3 leaves a factor 50 for the rotor
  // lag, the saturated first instants and the coupling through the arm.
  EXPECT_LT((plant.q.head<3>() - target).norm(), 1e-3);
  EXPECT_NEAR(wrap_pi(plant.q[5] - yaw), 0.0, 1e-3);
  EXPECT_LT((plant.q.tail(dof) - joints).norm(), 1e-3);
  EXPECT_LT(plant.qd.norm(), 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Airframes, AgentClosedLoopRecovery,
                         ::testing::Values(std::make_tuple(scenario::Airframe::kQuadX, 2),
                                           std::make_tuple(scenario::Airframe::kHex, 1)));

// A hexacopter flying a horizontal circle from on it; the reference carries position,
// velocity, acceleration and jerk (the jerk is used only with gains.jerk_feedforward).
// Returns the worst position error after the first 3 s.
double worst_circle_error_m(double radius, double speed, const ControlGains& gains) {
  Rig rig(scenario::Airframe::kHex, 1, 2, gains);
  test::Plant plant(rig.model, rig.m);
  const double w = speed / radius;
  plant.q << radius, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0;
  plant.qd << 0.0, speed, 0.0, 0.0, 0.0, 0.0, 0.0;
  VectorJ joints(1);
  joints << 0.0;
  double worst_m = 0.0;
  fly(
      rig, plant, 8.0,
      [&](double t) {
        const Eigen::Vector3d radial(std::cos(w * t), std::sin(w * t), 0.0);
        const Eigen::Vector3d along(-std::sin(w * t), std::cos(w * t), 0.0);
        ControlReference r =
            hover_ref(radius * radial + Eigen::Vector3d(0.0, 0.0, 1.0), 0.0, joints);
        r.velocity_mps = speed * along;
        r.acceleration_mps2 = -w * w * radius * radial;
        r.jerk_mps3 = -w * w * speed * along;
        return r;
      },
      [&](double t, const ControlReference& r, const ControlOutput&, const MixerOutput& mix) {
        EXPECT_EQ(mix.saturation_flags, 0u);
        if (t > 3.0) worst_m = std::max(worst_m, (plant.q.head<3>() - r.position_m).norm());
      });
  return worst_m;
}

TEST(AgentClosedLoop, TracksACircleWithFeedForward) {
  // Circle of radius 1 m at 0.5 m/s; with the acceleration feed-forward the error left is
  // the attitude loop's lag on a slowly turning force (~1 mm by a first-order estimate).
  EXPECT_LT(worst_circle_error_m(1.0, 0.5, ControlGains{}), 1e-2);
}

// A tighter, faster circle (0.8 m/s on 0.6 m: 1.07 m/s^2 turning at 1.3 rad/s) flown with
// and without the jerk's feed-forward of W_d. Without it the rate damping K_W resists the
// turn of F and the attitude lags it by about K_W / K_R; with it the lag is the rotors'.
TEST(AgentClosedLoop, JerkFeedForwardTakesTheAttitudeLagOutOfATurn) {
  ControlGains with_ff;
  with_ff.jerk_feedforward = true;
  const double with_m = worst_circle_error_m(0.6, 0.8, with_ff);
  const double without_m = worst_circle_error_m(0.6, 0.8, ControlGains{});
  RecordProperty("worst_error_with_jerk_ff_m", std::to_string(with_m));
  RecordProperty("worst_error_without_m", std::to_string(without_m));
  std::printf(
      "circle 0.8 m/s on 0.6 m: worst error %.2e m with the jerk feed-forward, %.2e m "
      "without\n",
      with_m, without_m);
  EXPECT_LT(with_m, 0.5 * without_m);
}

}  // namespace
}  // namespace coflow::agent
