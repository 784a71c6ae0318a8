#pragma once
// Truth model of one aerial manipulator: a rigid multirotor body plus an n-DOF planar
// arm whose joints all turn about body +y, links as point masses at their centres
// (scenario.hpp), joint armature on the diagonal.
//
// Arm geometry (body frame): joint 1 at the body origin; absolute link angle
// theta_k = q_1 + ... + q_k; link direction u(theta) = (-sin theta, 0, -cos theta), so
// q = 0 hangs the arm straight down and positive q (right-handed about +y_B) swings the
// tip towards -x_B. The end-effector frame is the body frame turned by theta_n about y.
//
// Rotors (body frame): k = 0..K-1 at angle pi/K + 2 pi k/K on a circle of radius
// rotor_arm_m (quad X: 45, 135, 225, 315 deg; hex: 30, 90, ..., 330 deg); k even spins
// counter-clockwise seen from above (spin +1). Rotor k gives thrust k_f w^2 along +z_B
// and yaw torque -spin_k k_m w^2 about +z_B (the drag reaction on the body).
//
// Generalized speeds u = [v (world, m/s); omega (body, rad/s); qdot (rad/s)] (6+n).
// Equations of motion (Kane): M(q) udot + b(q, u) = g(q) + Q_applied.

#include <array>

#include "coflow/scenario/scenario.hpp"
#include "coflow/sim/sim_config.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

struct AgentParams {
  int rotor_count{4};
  int arm_dof{2};
  double body_mass_kg{1.5};                                    // [kg]
  Eigen::Vector3d body_inertia_kgm2{0.03, 0.03, 0.05};         // [kg m^2; body] principal
  std::array<Eigen::Vector3d, kMaxRotors> rotor_position_m{};  // [m; body]
  std::array<double, kMaxRotors> rotor_spin{};                 // +1 CCW from above, -1 CW
  double k_f{8.5e-6};                                          // [N/(rad/s)^2]
  double k_m{1.4e-7};                                          // [N m/(rad/s)^2]
  double omega_min_rad_s{100.0};                               // [rad/s]
  double omega_max_rad_s{1100.0};                              // [rad/s]
  double rotor_time_constant_s{0.02};                          // [s]
  JointVector link_length_m{JointVector::Zero()};              // [m]
  JointVector link_mass_kg{JointVector::Zero()};               // [kg]
  JointVector joint_min_rad{JointVector::Zero()};              // [rad]
  JointVector joint_max_rad{JointVector::Zero()};              // [rad]
  double joint_armature_kgm2{1e-4};                            // [kg m^2]
  double total_mass_kg{1.7};                                   // [kg] body + links
};

AgentParams make_agent_params(const scenario::Manipulator& m, const SimConfig& c);

// Allocation matrix: [thrust; tau_x; tau_y; tau_z] (body) = A * (w_k^2).
Eigen::Matrix<double, 4, kMaxRotors> rotor_allocation(const AgentParams& p);

// Kinematic quantities at one state, reused by the grasp and the dynamics.
struct AgentKinematics {
  Eigen::Matrix3d rotation;                                  // body -> world
  std::array<double, kMaxArmDof> theta_rad{};                // absolute link angles
  std::array<double, kMaxArmDof> theta_rate_rad_s{};         // their rates
  std::array<Eigen::Vector3d, kMaxArmDof> link_dir_b{};      // u(theta_k) [body]
  std::array<Eigen::Vector3d, kMaxArmDof> joint_origin_b{};  // [m; body] joint k position
  std::array<Eigen::Vector3d, kMaxArmDof> link_com_b{};      // [m; body] link k mass point
  Eigen::Vector3d ee_b{Eigen::Vector3d::Zero()};             // [m; body] end-effector
  Eigen::Matrix<double, 3, kMaxArmDof> ee_jacobian_b{};      // d ee_b / dq [m/rad; body]
  Eigen::Vector3d ee_position_m{Eigen::Vector3d::Zero()};    // [m; world]
  Eigen::Vector3d ee_velocity_mps{Eigen::Vector3d::Zero()};  // [m/s; world]
  Eigen::Matrix3d ee_rotation;                               // end-effector -> world
  Eigen::Vector3d ee_angular_velocity_rad_s{Eigen::Vector3d::Zero()};  // [rad/s; world]
};

void compute_kinematics(const AgentParams& p, const AgentState& s, AgentKinematics& k);

// External loads on one agent, besides gravity.
struct AgentLoads {
  Eigen::Vector3d body_force_n{
      Eigen::Vector3d::Zero()};  // [N; world] at the body origin (drag, wind)
  Eigen::Vector3d rotor_force_n{Eigen::Vector3d::Zero()};    // [N; body] total rotor force
  Eigen::Vector3d rotor_torque_nm{Eigen::Vector3d::Zero()};  // [N m; body] total rotor torque
  JointVector joint_torque_nm{JointVector::Zero()};  // [N m] actuator + friction + end stops
  // Velocity-proportional part of joint_torque_nm, -d_j qdot_j [N m s/rad], which the
  // step treats linearly implicitly: (M + h diag(d)) udot = g + Q - b (already in Q).
  JointVector joint_damping_nm_s_per_rad{JointVector::Zero()};
  Wrench end_effector;  // grasp wrench on the end-effector [world]
};

// Everything in M udot + b = g + Q, first dof = 6 + arm_dof rows used.
struct AgentDynamicsTerms {
  int dof{0};
  GeneralizedMatrix mass_matrix{GeneralizedMatrix::Zero()};  // M(q)
  GeneralizedVector bias{GeneralizedVector::Zero()};  // b(q,u): Coriolis, centrifugal, gyroscopic
  GeneralizedVector gravity{GeneralizedVector::Zero()};       // g(q): generalized gravity force
  GeneralizedVector applied{GeneralizedVector::Zero()};       // Q: rotors, joints, drag, grasp
  GeneralizedVector acceleration{GeneralizedVector::Zero()};  // udot = M^-1 (g + Q - b)
};

// Full terms (for tests and for comparison with agent/core); not the hot path.
AgentDynamicsTerms compute_dynamics_terms(const AgentParams& p, const AgentState& s,
                                          const AgentKinematics& k, const AgentLoads& loads,
                                          double gravity_mps2);

// Hot path: only udot (first 6 + arm_dof entries of `acceleration`) for a step of
// step_s with the joint damping taken implicitly (step_s = 0: the continuous udot).
void compute_acceleration(const AgentParams& p, const AgentState& s, const AgentKinematics& k,
                          const AgentLoads& loads, double gravity_mps2, double step_s,
                          GeneralizedVector& acceleration);

// Kinetic energy 1/2 u^T M u [J] and linear / angular momentum (about the world origin).
double kinetic_energy_j(const AgentParams& p, const AgentState& s, const AgentKinematics& k);
Eigen::Vector3d linear_momentum(const AgentParams& p, const AgentState& s,
                                const AgentKinematics& k);
Eigen::Vector3d angular_momentum(const AgentParams& p, const AgentState& s,
                                 const AgentKinematics& k);
// Position of the agent's centre of mass (body + links) [m; world].
Eigen::Vector3d centre_of_mass_m(const AgentParams& p, const AgentState& s,
                                 const AgentKinematics& k);

}  // namespace coflow::sim
