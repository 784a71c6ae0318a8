#pragma once
// Plain data of the simulator: states, commands and sensor outputs. Fixed capacity
// everywhere so that a step allocates nothing.
// Frames: world x east, y north, z up; body x forward, y left, z up (FLU).
// Quaternions are Eigen (w, x, y, z), body -> world.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "coflow/scenario/scenario.hpp"

namespace coflow::sim {

constexpr int kMaxArmDof = 6;
constexpr int kMaxRotors = 6;
constexpr int kMaxAgents = scenario::kMaxTeamSize;  // largest team (agent ids 1..N)
constexpr int kMaxGeneralized = 6 + kMaxArmDof;     // body twist + arm joint rates
constexpr int kPayloadBodyId = 0;                   // mocap id of the payload; agents are 1..N

using RotorVector = Eigen::Matrix<double, kMaxRotors, 1>;  // first rotor_count used
using JointVector = Eigen::Matrix<double, kMaxArmDof, 1>;  // first arm_dof used
using GeneralizedVector = Eigen::Matrix<double, kMaxGeneralized, 1>;
using GeneralizedMatrix = Eigen::Matrix<double, kMaxGeneralized, kMaxGeneralized>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct RigidBodyState {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};  // [m; world] centre of mass / body origin
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};   // body -> world
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};            // [m/s; world]
  Eigen::Vector3d angular_velocity_rad_s{Eigen::Vector3d::Zero()};  // [rad/s; body]
};

// One aerial manipulator. The body state is the multirotor's (arm excluded); the arm's
// base joint sits at the body origin.
struct AgentState {
  RigidBodyState body;
  JointVector joint_rad{JointVector::Zero()};          // [rad] arm joints (about body y)
  JointVector joint_rate_rad_s{JointVector::Zero()};   // [rad/s]
  RotorVector rotor_speed_rad_s{RotorVector::Zero()};  // [rad/s] actual (lagged) speeds
  JointVector servo_integral_nm{JointVector::Zero()};  // [N m] integral term of the joint servos
};

// The complete integrated state: everything that determines the future given commands
// (plus the RNG streams, which live in the simulator).
struct SimState {
  int agent_count{0};
  std::array<AgentState, kMaxAgents> agents;  // agent id i at index i-1
  RigidBodyState payload;
};

enum class ArmCommandMode : std::uint8_t { kPosition, kTorque };

struct ArmCommand {
  ArmCommandMode mode{ArmCommandMode::kPosition};
  JointVector value{JointVector::Zero()};           // [rad] (kPosition) or [N m] (kTorque)
  JointVector feedforward_nm{JointVector::Zero()};  // [N m] added to the servo output (kPosition)
};

// A wrench at a point, world frame.
struct Wrench {
  Eigen::Vector3d force_n{Eigen::Vector3d::Zero()};    // [N; world]
  Eigen::Vector3d torque_nm{Eigen::Vector3d::Zero()};  // [N m; world]
};

// Inputs that hold one agent exactly at rest in the initial formation.
struct HoverInputs {
  RotorVector rotor_speed_rad_s{RotorVector::Zero()};  // [rad/s]
  JointVector joint_rad{JointVector::Zero()};          // [rad] position command
  JointVector joint_torque_nm{JointVector::Zero()};    // [N m] static joint torque
  double thrust_n{0.0};                                // [N] total thrust, (m_i + m_o/N) g
};

struct MocapSample {
  std::uint32_t body_id{0};                                        // 0 payload, 1..N agents
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};             // [m; world]
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  // body -> world
  bool valid{false};  // false: body not tracked in this frame; pose is the last valid one
};

struct MocapFrame {
  std::uint64_t frame_number{0};     // counts every exposure, dropped ones included
  std::int64_t exposure_time_ns{0};  // [ns] sim time at which the truth was sampled
  std::int64_t release_time_ns{0};   // [ns] sim time from which the frame is available
  double latency_s{0.0};             // [s] release - exposure
  int body_count{0};                 // payload + N agents
  std::array<MocapSample, kMaxAgents + 1> samples;  // index = body id
};

struct ObstacleDetection {
  std::uint32_t id{0};                                    // index in Scenario::obstacles
  Eigen::Vector2d center_m{Eigen::Vector2d::Zero()};      // [m; world xy] at first_seen_ns
  double radius_m{0.0};                                   // [m] physical radius
  Eigen::Vector2d velocity_mps{Eigen::Vector2d::Zero()};  // [m/s; world xy] 0: static
  std::int64_t first_seen_ns{0};                          // [ns] sim time of detection
  double surface_distance_m{0.0};                         // [m] centroid -> surface at detection
};

enum class CommandResult : std::uint8_t { kOk, kUnknownAgent, kNonFinite };
enum class AdvanceResult : std::uint8_t { kOk, kNotMultipleOfStep, kDiverged };

}  // namespace coflow::sim
