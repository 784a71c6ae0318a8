#include "coflow/agent/agent_core.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "coflow/agent/rotation.hpp"

namespace coflow::agent {

namespace {
// [s] below this a cycle's dt does not divide a change into a rate (lockstep's 5 ms is above).
constexpr double kMinRateDt_s = 1e-3;
// [-] a plate's lateral position gain over the forward one (make_agent_config).
constexpr double kPlateLateralGainScale = 0.6;
}  // namespace

AgentConfig make_agent_config(const scenario::Scenario& s, int agent_index) {
  AgentConfig c;
  c.manipulator = manipulator_params_from(s.manipulator);
  c.formation.agent_count = s.team.agents;
  c.formation.agent_index = agent_index;
  c.formation.grasp_distance_m = s.team.grasp_distance_m;
  // Bodies keep the payload's yaw (the simulator's initial layout), so the payload frame
  // is not turned in the end-effector frame.
  c.payload = payload_share_from(s.payload, s.team, 0.0);
  // A plate rolls with its end-effectors; a bar rolls freely about its own axis.
  c.grasp_follows_roll = s.team.agents >= 3;
  // Measured (docs/results.md, "Teams"): for a plate the jerk's feed-forward lowers tracking
  // error, internal force and speed over v_max on every course. For the bar it does too
  // (with the joints' rate reference below), but it would change the paper's flights, which
  // are to be re-measured with it first: off for now.
  c.gains.jerk_feedforward = s.team.agents >= 3;
  // A plate takes the position gain across the heading (y: the roll direction, which the
  // arm's plane cannot take out) at 0.6 of the one along it. Every feedback roll twists the
  // end-effectors against the plate (the internal force) and swings them and the plate
  // sideways (the payload's speed over v_max); a softer lateral loop rolls less. Measured
  // (docs/results.md, "Teams"): N = 3..8 internal force -18..-32 %, payload 0.819-0.829 ->
  // 0.805-0.809 m/s (two agents 0.813), lateral tracking error up; softening x does nothing
  // but lag.
  if (s.team.agents >= 3) c.gains.position_kp_per_s2.y() *= kPlateLateralGainScale;
  // Default posture for a level grasp (used when adopt_initial_posture is off): arm
  // forward, elbow down, so the body rides a little above and behind the grasp point.
  const int n = c.manipulator.arm.dof;
  c.nominal_joints_rad[0] = -M_PI / 2.0;
  if (n >= 2) {
    c.nominal_joints_rad[0] += 0.5;
    c.nominal_joints_rad[static_cast<std::size_t>(n - 1)] = -0.5;
  }
  return c;
}

AgentCore::AgentCore(const AgentConfig& config)
    : config_(config),
      model_(config.manipulator, config.payload),
      formation_(config.formation),
      controller_(model_, config.gains),
      mixer_(config.manipulator.rotors) {
  const int n = config_.manipulator.arm.dof;
  nominal_joints_rad_.resize(n);
  for (int j = 0; j < n; ++j)
    nominal_joints_rad_[j] = config_.nominal_joints_rad[static_cast<std::size_t>(j)];
  ee_pitch_rad_ = config_.ee_pitch_rad;
  yaw_offset_rad_ = config_.body_yaw_offset_rad;
}

void AgentCore::reset(const ControlState& state) {
  const ArmParams& arm = config_.manipulator.arm;
  const EndEffectorPose ee =
      forward_kinematics(arm, state.position_m, state.rotation, state.joints_rad.head(arm.dof));
  if (config_.adopt_initial_posture) {
    if (arm.dof > 0) nominal_joints_rad_ = state.joints_rad.head(arm.dof);
    ee_pitch_rad_ = ee.pitch_rad;
    reset_yaw_rad_ = euler_from_rotation(state.rotation).z();
    yaw_offset_pending_ = true;
  }
  formation_.reset(ee.position_m);
  attitude_for_ik_ = state.rotation;
  started_ = true;
}

Eigen::Vector3d AgentCore::centroid_of(const ControlState& state, double formation_yaw_rad) const {
  const ArmParams& arm = config_.manipulator.arm;
  const EndEffectorPose ee =
      forward_kinematics(arm, state.position_m, state.rotation, state.joints_rad.head(arm.dof));
  return ee.position_m - formation_.offset_m(formation_.params().agent_index, formation_yaw_rad);
}

namespace {

bool finite(const AgentInput& in, int arm_dof) {
  const ControlState& s = in.state;
  return in.setpoint.position_m.allFinite() && in.setpoint.velocity_mps.allFinite() &&
         in.setpoint.acceleration_mps2.allFinite() && in.setpoint.jerk_mps3.allFinite() &&
         std::isfinite(in.setpoint.payload_yaw_rad) && s.position_m.allFinite() &&
         s.velocity_mps.allFinite() && s.rotation.allFinite() &&
         s.angular_velocity_rad_s.allFinite() && s.joints_rad.head(arm_dof).allFinite() &&
         s.joint_rates_rad_s.head(arm_dof).allFinite();
}

}  // namespace

ActuatorCommand AgentCore::step(const AgentInput& in, double dt_s) {
  const ArmParams& arm = config_.manipulator.arm;
  const int n = arm.dof;
  if (!finite(in, n) || !(dt_s >= 0.0) || !std::isfinite(dt_s)) {
    ActuatorCommand held = last_;
    held.status |= kStatusInvalidInput;
    return held;
  }
  if (!started_) reset(in.state);

  // 1. Formation (26)-(27): this agent's grasp-point target x_i^d.
  FormationInput f;
  f.centroid_position_m = in.setpoint.position_m;
  f.centroid_velocity_mps = in.setpoint.velocity_mps;
  f.formation_yaw_rad = in.setpoint.payload_yaw_rad;
  f.peer_target_m = in.peer_target_m;
  f.peer_valid = in.peer_valid;
  const FormationOutput target = formation_.step(f, dt_s);

  // 2. End-effector target (28) and IK; the arm's plane turns to the centroid, roll and
  //    pitch are the attitude the thrust direction asked for in the previous cycle.
  // Plate: the vertex rolled with the arm's plane (grasp_follows_roll). The roll is the
  //    one the setpoint's acceleration asks of the thrust (the same for every agent, so
  //    the N targets stay a rigid polygon), about the body x axis: the one axis the arm
  //    cannot take out of the end-effector's orientation. Measured (docs/results.md,
  //    "Teams"): the commanded or measured attitude's roll instead, or no rate term,
  //    leaves 1.1-2.6 N or diverges; this leaves 0.6-0.8 N for N = 3..6.
  Eigen::Vector3d grasp_target_m = target.target_m;
  Eigen::Vector3d grasp_velocity_mps = target.target_velocity_mps;
  if (config_.grasp_follows_roll) {
    const Eigen::Vector3d offset =
        formation_.offset_m(config_.formation.agent_index, in.setpoint.payload_yaw_rad);
    const Eigen::Vector3d b3 = (in.setpoint.acceleration_mps2 +
                                Eigen::Vector3d(0.0, 0.0, config_.manipulator.gravity_mps2))
                                   .normalized();
    const double yaw_rad = euler_from_rotation(attitude_for_ik_).z();
    const Eigen::Vector3d b1c(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
    const Eigen::Vector3d b2 = b3.cross(b1c).normalized();
    Eigen::Matrix3d r_thrust;
    r_thrust.col(0) = b2.cross(b3);
    r_thrust.col(1) = b2;
    r_thrust.col(2) = b3;
    const double roll_rad = euler_from_rotation(r_thrust).x();
    const Eigen::Vector3d shift = Eigen::AngleAxisd(roll_rad, r_thrust.col(0)) * offset - offset;
    grasp_target_m += shift;
    // (Wall-clock cycles can come a fraction of a period apart: a floor on the divisor.)
    if (have_roll_shift_ && dt_s > 0.0)
      grasp_velocity_mps += (shift - roll_shift_m_) / std::max(dt_s, kMinRateDt_s);
    roll_shift_m_ = shift;
    have_roll_shift_ = true;
  }

  EndEffectorTarget ee;
  ee.position_m = grasp_target_m;
  ee.pitch_rad = ee_pitch_rad_;
  if (yaw_offset_pending_) {
    yaw_offset_rad_ = wrap_pi(reset_yaw_rad_ - in.setpoint.payload_yaw_rad);
    yaw_offset_pending_ = false;
  }
  if (config_.face_centroid) {
    const Eigen::Vector3d to_centroid =
        -formation_.offset_m(config_.formation.agent_index, in.setpoint.payload_yaw_rad);
    ee.yaw_rad = std::atan2(to_centroid.y(), to_centroid.x());
  } else {
    ee.yaw_rad = wrap_pi(in.setpoint.payload_yaw_rad + yaw_offset_rad_);
  }
  const Eigen::Vector3d tilt = euler_from_rotation(attitude_for_ik_);
  const IkSolution ik = inverse_kinematics(arm, ee, tilt.x(), tilt.y(), nominal_joints_rad_);

  // 3. Tracking control on (6).
  ControlReference ref;
  ref.position_m = ik.body_position_m;
  ref.velocity_mps = grasp_velocity_mps;
  ref.acceleration_mps2 = in.setpoint.acceleration_mps2;
  ref.jerk_mps3 = in.setpoint.jerk_mps3;
  ref.yaw_rad = ik.yaw_rad;
  ref.joints_rad = ik.joints_rad;
  ref.joint_rates_rad_s.setZero(n);
  if (config_.gains.jerk_feedforward) {
    // The arm turns against the body's tilt: its joints' rate reference is the IK's change
    // with the tilt at the rate the attitude law was asked to turn (last cycle's W_d, its
    // feed-forward only; small angles). Without it the joint damping resisted that turn and
    // the end-effectors pitched against the payload (the bar: 0.37 N of internal force with
    // the jerk fed forward, 0.05 N with this; docs/agent.md). Measured and not kept: the
    // body position's change with the tilt added to the velocity reference (plates +20-40 %).
    constexpr double kTiltStep_s = 1e-3;
    const Eigen::Vector3d w = control_.omega_desired;
    const IkSolution ahead =
        inverse_kinematics(arm, ee, tilt.x() + w.x() * kTiltStep_s, tilt.y() + w.y() * kTiltStep_s,
                           nominal_joints_rad_);
    ref.joint_rates_rad_s = (ahead.joints_rad.head(n) - ik.joints_rad.head(n)) / kTiltStep_s;
  }
  ref.joint_accels_rad_s2.setZero(n);
  controller_.update(in.state, ref, control_);
  attitude_for_ik_ = control_.rotation_desired;

  // 4. Mixing within the rotor limits (9)-(11).
  const MixerOutput mix = mixer_.mix(control_.thrust_n, control_.moment_body_nm);

  ActuatorCommand cmd;
  cmd.rotor_count = config_.manipulator.rotors.count;
  for (int k = 0; k < cmd.rotor_count; ++k)
    cmd.rotor_speed_rad_s[static_cast<std::size_t>(k)] = mix.rotor_speed_rad_s[k];
  cmd.joint_count = n;
  for (int j = 0; j < n; ++j) {
    cmd.joint_torque_nm[static_cast<std::size_t>(j)] = control_.joint_torque_nm[j];
    cmd.joint_position_rad[static_cast<std::size_t>(j)] = ik.joints_rad[j];
  }
  cmd.saturation_flags = mix.saturation_flags;
  if (ik.status == IkStatus::kJointLimit) cmd.status |= kStatusIkJointLimit;
  if (ik.status == IkStatus::kOrientationUnreachable) cmd.status |= kStatusIkOrientation;
  if (control_.tilt_limited) cmd.status |= kStatusTiltLimited;
  if (control_.near_singular) cmd.status |= kStatusNearSingular;
  if (mix.saturation_flags != 0) cmd.status |= kStatusMotorSaturated;
  cmd.formation_target_m = target.target_m;
  cmd.body_target_m = ik.body_position_m;
  cmd.yaw_target_rad = ik.yaw_rad;
  cmd.thrust_n = control_.thrust_n;
  cmd.moment_body_nm = control_.moment_body_nm;
  cmd.yaw_scale = mix.yaw_scale;
  last_ = cmd;
  return cmd;
}

}  // namespace coflow::agent
