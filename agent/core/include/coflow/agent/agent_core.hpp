#pragma once
// One full agent cycle (paper Fig. 2, per manipulator):
//   formation (26)-(27) -> end-effector target (28) -> IK -> tracking control on (6)
//   -> motor mixing within the rotor limits (9)-(11).
// step(input, dt_s) -> ActuatorCommand. Pure: no clock, no I/O, no allocation per step.

#include <array>
#include <cstdint>

#include "coflow/agent/controller.hpp"
#include "coflow/agent/dynamics.hpp"
#include "coflow/agent/formation.hpp"
#include "coflow/agent/kinematics.hpp"
#include "coflow/agent/mixer.hpp"
#include "coflow/agent/params.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::agent {

struct AgentConfig {
  ManipulatorParams manipulator;
  PayloadShare payload;
  FormationParams formation;
  ControlGains gains;
  std::array<double, kMaxArmDof> nominal_joints_rad{};  // [rad] preferred arm posture for the IK
  double ee_pitch_rad{0.0};  // [rad] theta_o of (28); 0: level (cos = 1), pi/2: hanging
  // Body yaw: payload yaw + body_yaw_offset_rad, or (face_centroid) the arm's plane
  // turned towards the centroid.
  bool face_centroid{false};
  double body_yaw_offset_rad{0.0};  // [rad]
  // reset() takes the measured joints as the nominal posture, the measured theta_o as
  // ee_pitch_rad and the measured yaw (less the first setpoint's payload yaw) as the
  // yaw offset, so that the agent holds whatever grasp it starts in.
  bool adopt_initial_posture{true};
  // Plate payload (N >= 3): the grasp-point target turns with the roll of the arm's
  // plane. The arm pitches about body y only, so an end-effector rolls with its
  // multirotor; the rotational grasp turns the plate with it, and targets held level
  // then push back (docs/results.md, "Teams"). With this on, each target is the vertex of
  // the polygon rolled by the roll that the setpoint's acceleration asks of the thrust,
  // and the vertex's rate is added to the velocity reference (make_agent_config: on for
  // N >= 3, off for the bar of N = 2, which rolls freely about its own axis).
  bool grasp_follows_roll{false};
};

// Config for agent `agent_index` (0 .. N-1) of a scenario, with the default gains.
AgentConfig make_agent_config(const scenario::Scenario& s, int agent_index);

struct CentroidSetpoint {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};         // [m; world] x_c^f, z = altitude
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};       // [m/s; world]
  Eigen::Vector3d acceleration_mps2{Eigen::Vector3d::Zero()};  // [m/s^2; world]
  Eigen::Vector3d jerk_mps3{Eigen::Vector3d::Zero()};          // [m/s^3; world]
  double payload_yaw_rad{0.0};  // [rad; world] heading of the formation / payload x axis
};

struct AgentInput {
  AgentInput() {
    for (auto& p : peer_target_m) p.setZero();
  }
  CentroidSetpoint setpoint;
  std::array<Eigen::Vector3d, kMaxAgents> peer_target_m{};  // [m; world] peers' latest x_k^d
  std::array<bool, kMaxAgents> peer_valid{};                // by agent index
  ControlState state;                                       // measured (mocap + encoders)
};

// Status bits of a cycle (more than one may be set).
enum AgentStatusBit : std::uint32_t {
  kStatusIkJointLimit = 1u << 0,
  kStatusIkOrientation = 1u << 1,
  kStatusTiltLimited = 1u << 2,
  kStatusMotorSaturated = 1u << 3,
  kStatusNearSingular = 1u << 4,
  kStatusInvalidInput = 1u << 5,  // non-finite input: the previous command is repeated
};

struct ActuatorCommand {
  int rotor_count{0};
  std::array<double, kMaxRotors> rotor_speed_rad_s{};  // [rad/s] omega_k^d within limits
  int joint_count{0};
  std::array<double, kMaxArmDof> joint_torque_nm{};     // [N m] tau_eta
  std::array<double, kMaxArmDof> joint_position_rad{};  // [rad] IK joint target (servo arms)
  std::uint32_t saturation_flags{0};                    // bit k: rotor k saturated
  std::uint32_t status{0};                              // AgentStatusBit
  // For the agent-state topic and diagnostics.
  Eigen::Vector3d formation_target_m{Eigen::Vector3d::Zero()};  // [m; world] x_i^d
  Eigen::Vector3d body_target_m{Eigen::Vector3d::Zero()};       // [m; world] IK body position
  double yaw_target_rad{0.0};                                   // [rad]
  double thrust_n{0.0};                                         // [N] total commanded
  Eigen::Vector3d moment_body_nm{Eigen::Vector3d::Zero()};      // [N m; body] commanded
  double yaw_scale{1.0};                                        // from the mixer
};

class AgentCore {
 public:
  explicit AgentCore(const AgentConfig& config);
  AgentCore(const AgentCore&) = delete;  // the controller points at the model
  AgentCore& operator=(const AgentCore&) = delete;

  // Starts from a measured state: the formation target is put on the measured
  // end-effector and (if configured) the measured joints become the nominal posture.
  void reset(const ControlState& state);
  // [m; world] The payload centroid this aircraft's state implies: its grasp point less its
  // formation offset at the formation's heading (where a restarted agent holds).
  Eigen::Vector3d centroid_of(const ControlState& state, double formation_yaw_rad) const;
  ActuatorCommand step(const AgentInput& in, double dt_s);

  const AgentConfig& config() const { return config_; }
  const DynamicsModel& model() const { return model_; }
  const Mixer& mixer() const { return mixer_; }
  const Formation& formation() const { return formation_; }

 private:
  AgentConfig config_;
  DynamicsModel model_;
  Formation formation_;
  TrackingController controller_;
  Mixer mixer_;
  VectorJ nominal_joints_rad_;
  Eigen::Matrix3d attitude_for_ik_{Eigen::Matrix3d::Identity()};
  double ee_pitch_rad_{0.0};
  double yaw_offset_rad_{0.0};
  double reset_yaw_rad_{0.0};
  bool yaw_offset_pending_{false};
  Eigen::Vector3d roll_shift_m_{Eigen::Vector3d::Zero()};  // [m; world] last cycle's
  bool have_roll_shift_{false};
  ControlOutput control_;
  ActuatorCommand last_;
  bool started_{false};
};

}  // namespace coflow::agent
