#pragma once
// The only place where simulator core types and IDL types meet.
#include "coflow/dds/eigen.hpp"
#include "coflow/dds/validate.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::sim::adapter {

msg::MocapPose to_msg(const MocapFrame& frame, const MocapSample& s);
msg::Obstacle to_msg(const ObstacleDetection& d);
msg::OnboardState onboard(const Simulator& sim, int agent_id, std::uint64_t step);
msg::Truth truth(const Simulator& sim, std::uint64_t step);
// Rotor speeds and arm commands of one agent's command (position servo + feed-forward).
void from_msg(const msg::ActuatorCommand& c, RotorVector& rotors, ArmCommand& arm);
// The leader's flown centroid x_c^f and its raw desired centroid x_c^d, in the plane.
Eigen::Vector2d position_xy(const msg::CentroidSetpoint& m);
Eigen::Vector2d desired_xy(const msg::CentroidSetpoint& m);

}  // namespace coflow::sim::adapter
