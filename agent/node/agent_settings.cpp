#include "coflow/agent/node/agent_settings.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace coflow::agent {

FailsafeParams load_failsafe(const config::Node& root) {
  const config::Node f = root.optional_child("failsafe");
  f.reject_unknown({"setpoint_timeout_s", "mocap_timeout_s", "peer_timeout_s", "land_after_s",
                    "resume_after_s", "resume_blend_s", "resume_max_jump_m", "brake_decel_mps2",
                    "land_speed_mps", "land_accel_mps2", "land_altitude_m"});
  FailsafeParams p;
  p.setpoint_timeout_s = f.optional_double("setpoint_timeout_s", p.setpoint_timeout_s, 0.005, 10.0);
  p.mocap_timeout_s = f.optional_double("mocap_timeout_s", p.mocap_timeout_s, 0.005, 10.0);
  p.peer_timeout_s = f.optional_double("peer_timeout_s", p.peer_timeout_s, 0.005, 10.0);
  p.land_after_s = f.optional_double("land_after_s", p.land_after_s, 0.01, 600.0);
  p.resume_after_s = f.optional_double("resume_after_s", p.resume_after_s, 0.0, 60.0);
  p.resume_blend_s = f.optional_double("resume_blend_s", p.resume_blend_s, 0.0, 10.0);
  p.resume_max_jump_m = f.optional_double("resume_max_jump_m", p.resume_max_jump_m, 1e-4, 10.0);
  p.brake_decel_mps2 = f.optional_double("brake_decel_mps2", p.brake_decel_mps2, 0.01, 20.0);
  p.land_speed_mps = f.optional_double("land_speed_mps", p.land_speed_mps, 0.01, 5.0);
  p.land_accel_mps2 = f.optional_double("land_accel_mps2", p.land_accel_mps2, 0.01, 20.0);
  p.land_altitude_m = f.optional_double("land_altitude_m", p.land_altitude_m, -100.0, 1000.0);
  // The core's own check, too: the ranges above and validate() must never disagree.
  if (const char* bad = validate(p)) f.fail(bad, "is out of range");
  return p;
}

namespace {

Eigen::Vector3d positive_vec3(const config::Node& n, const std::string& key,
                              const Eigen::Vector3d& fallback, double max) {
  Eigen::Vector3d v = n.optional_vec3(key, fallback);
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] > 0.0 && v[i] <= max))
      n.fail(key, "every entry must be in (0, " + std::to_string(static_cast<int>(max)) + "]");
  }
  return v;
}

}  // namespace

AgentConfig load_agent_config(const config::Node& root, const scenario::Scenario& s,
                              int agent_index) {
  AgentConfig c = make_agent_config(s, agent_index);
  const config::Node a = root.optional_child("agent");
  a.reject_unknown({"gains", "formation", "nominal_joints", "ee_pitch", "face_centroid",
                    "body_yaw_offset", "adopt_initial_posture", "joint_armature"});
  const config::Node g = a.optional_child("gains");
  g.reject_unknown({"position_kp", "velocity_kd", "max_feedback_accel", "max_tilt", "attitude_kr",
                    "rate_kw", "joint_kp", "joint_kd", "jerk_feedforward"});
  ControlGains& k = c.gains;
  k.position_kp_per_s2 = positive_vec3(g, "position_kp", k.position_kp_per_s2, 1e4);
  k.velocity_kd_per_s = positive_vec3(g, "velocity_kd", k.velocity_kd_per_s, 1e3);
  k.max_feedback_accel_mps2 =
      g.optional_double("max_feedback_accel", k.max_feedback_accel_mps2, 0.01, 100.0);
  k.max_tilt_rad = g.optional_double("max_tilt", k.max_tilt_rad, 0.01, 1.4);
  k.attitude_kr_per_s2 = positive_vec3(g, "attitude_kr", k.attitude_kr_per_s2, 1e5);
  k.rate_kw_per_s = positive_vec3(g, "rate_kw", k.rate_kw_per_s, 1e4);
  k.joint_kp_per_s2 = g.optional_double("joint_kp", k.joint_kp_per_s2, 1e-3, 1e5);
  k.joint_kd_per_s = g.optional_double("joint_kd", k.joint_kd_per_s, 1e-3, 1e4);
  k.jerk_feedforward = g.optional_bool("jerk_feedforward", k.jerk_feedforward);
  const config::Node f = a.optional_child("formation");
  f.reject_unknown({"distance_gain", "centroid_gain", "max_correction"});
  FormationParams& fp = c.formation;
  fp.distance_gain_per_m2_s =
      f.optional_double("distance_gain", fp.distance_gain_per_m2_s, 0.0, 1e3);
  fp.centroid_gain_per_s = f.optional_double("centroid_gain", fp.centroid_gain_per_s, 0.0, 1e3);
  fp.max_correction_mps = f.optional_double("max_correction", fp.max_correction_mps, 0.0, 10.0);
  const int dof = c.manipulator.arm.dof;
  if (a.has("nominal_joints")) {
    const std::vector<double> q = a.optional_doubles("nominal_joints", {}, -7.0, 7.0);
    if (static_cast<int>(q.size()) != dof)
      a.fail("nominal_joints", "needs manipulator.arm_dof entries");
    for (int j = 0; j < dof; ++j)
      c.nominal_joints_rad[static_cast<std::size_t>(j)] = q[static_cast<std::size_t>(j)];
  }
  c.ee_pitch_rad = a.optional_double("ee_pitch", c.ee_pitch_rad, -M_PI, M_PI);
  c.face_centroid = a.optional_bool("face_centroid", c.face_centroid);
  c.body_yaw_offset_rad = a.optional_double("body_yaw_offset", c.body_yaw_offset_rad, -M_PI, M_PI);
  c.adopt_initial_posture = a.optional_bool("adopt_initial_posture", c.adopt_initial_posture);
  c.manipulator.arm.joint_armature_kgm2 =
      a.optional_double("joint_armature", c.manipulator.arm.joint_armature_kgm2, 0.0, 1.0);
  return c;
}

}  // namespace coflow::agent
