#pragma once
// Physical parameters of one aerial manipulator as the agent core uses them: copied once
// from coflow::scenario (std::vector -> fixed arrays) so that the hot path never
// allocates. Conventions (shared with the simulator, see docs/agent.md):
//  - body frame FLU, origin at the multirotor's centre of mass; the arm's first joint
//    sits at that origin;
//  - joint j turns about body y (right-handed); link j points along
//    rot_y(phi_j) [0, 0, -1] = [-sin phi_j, 0, -cos phi_j] with phi_j = q_1 + ... + q_j:
//    all joints 0 hangs the arm straight down, phi = -pi/2 points it along body +x
//    (the simulator's convention, sim/core/agent_model.hpp);
//  - link j is a point mass at its midpoint; the end effector is the tip of the last link,
//    its frame is the body frame turned by phi_n about y, its approach axis is -z of
//    that frame (the link direction);
//  - the rotors are coflow's rotor model (coflow/vehicle/rotors.hpp: positions, spins,
//    constants), shared with the PX4 core.

#include <array>

#include "coflow/agent/types.hpp"
#include "coflow/scenario/scenario.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace coflow::agent {

constexpr double kDefaultGravityMps2 = 9.81;  // [m/s^2]

struct ArmParams {
  int dof{0};
  std::array<double, kMaxArmDof> link_length_m{};  // [m]
  std::array<double, kMaxArmDof> link_mass_kg{};   // [kg] point mass at the link's midpoint
  std::array<double, kMaxArmDof> joint_min_rad{};  // [rad]
  std::array<double, kMaxArmDof> joint_max_rad{};  // [rad]
  double joint_armature_kgm2{0.0};  // [kg m^2] reflected actuator inertia per joint (diagonal of D)
  double mass_kg() const;
};

using vehicle::rotor_params_from;
using vehicle::RotorParams;

struct ManipulatorParams {
  double body_mass_kg{1.5};                             // [kg]
  Eigen::Vector3d body_inertia_kgm2{0.03, 0.03, 0.05};  // [kg m^2; body] principal
  ArmParams arm;
  RotorParams rotors;
  double gravity_mps2{kDefaultGravityMps2};  // [m/s^2]
  double total_mass_kg() const { return body_mass_kg + arm.mass_kg(); }
  int dof() const { return 6 + arm.dof; }
};

// The payload share one agent carries (paper (4), c_i = 1/N): mass and inertia scaled
// by c_i, rigidly attached to the end effector (rigid grasp). By default the share's
// mass sits at the grasp point: the force distribution of (4) (minimum internal wrench,
// Erhart & Hirche) gives each agent c_i of the payload's force at its grasp and no
// lever-arm moment; putting c_i m_o at the payload centre instead would make every
// agent hold c_i m_o g rho of moment against the others (an internal wrench).
struct PayloadShare {
  double share{0.5};                                      // c_i
  double mass_kg{0.25};                                   // [kg] c_i m_o
  Eigen::Matrix3d inertia_kgm2{Eigen::Matrix3d::Zero()};  // [kg m^2; end-effector frame] c_i J_o
  Eigen::Vector3d com_in_ee_m{Eigen::Vector3d::Zero()};   // [m; end-effector frame] share's centre
};

ManipulatorParams manipulator_params_from(const scenario::Manipulator& m,
                                          double gravity_mps2 = kDefaultGravityMps2);

// Payload share of one of N agents: c_i m_o at the grasp point and c_i J_o with the
// payload frame turned by payload_yaw_in_ee_rad about z from the end-effector frame
// (the arm points at the centroid, so that angle is fixed by the formation vertex).
PayloadShare payload_share_from(const scenario::Payload& p, const scenario::Team& team,
                                double payload_yaw_in_ee_rad);

}  // namespace coflow::agent
