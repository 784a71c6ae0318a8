#pragma once
// The start of every run: the team hovering in formation with the payload at
// `altitude`, grasped and at rest, and the inputs that keep it exactly there.
//
// Formation: grasp point of agent i (i = 1..N) at angle 2 pi (i-1)/N on the circle of
// radius formation_radius_m(team) around the payload CoM, in the payload's xy plane
// (N = 2: a bar along payload x, agent 1 at +x). Payload yaw = initial_payload_yaw_rad;
// every agent has the payload's attitude, its arm at initial_joint_rad, and its
// end-effector on its grasp point, raised by the spring preload m_o g / (N k) so that each
// grasp carries exactly m_o g / N with zero internal force.

#include <array>

#include "coflow/scenario/scenario.hpp"
#include "coflow/sim/grasp.hpp"
#include "coflow/sim/sim_config.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

struct InitialCondition {
  SimState state;
  std::array<GraspPoint, kMaxAgents> grasps{};
  std::array<HoverInputs, kMaxAgents> hover{};  // index = agent id - 1
};

// Throws std::invalid_argument when the team cannot hover there (a rotor would need a
// speed outside [omega_min, omega_max]) or the config does not fit the scenario.
InitialCondition make_initial_condition(const scenario::Scenario& s, const SimConfig& c);

}  // namespace coflow::sim
