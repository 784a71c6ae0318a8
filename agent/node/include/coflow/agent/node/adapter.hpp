#pragma once
// The only place where agent core types and IDL types meet.
#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/failsafe.hpp"
#include "coflow/dds/eigen.hpp"
#include "coflow/dds/validate.hpp"

namespace coflow::agent::adapter {

CentroidSetpoint from_msg(const msg::CentroidSetpoint& m);
ControlState from_msg(const msg::OnboardState& m, int arm_dof);
Eigen::Vector3d target_of(const msg::AgentState& m);
// A peer's answer as the lockstep clock carries it (the same target as its agent state).
Eigen::Vector3d target_of(const msg::TeamAnswer& a);
Eigen::Vector3d position_of(const msg::MocapPose& m);
// A peer's reported health as the failsafe's mode, and ours for the wire.
FlightMode mode_of(std::uint8_t health);
std::uint8_t health_of(FlightMode m);
// A person's mission command: HOLD sets the hold, GO lifts it, LAND and ABORT land.
void apply_mission(const msg::Mission& m, bool& operator_hold, bool& operator_land);
msg::ActuatorCommand to_msg(const ActuatorCommand& c, std::uint32_t id, std::uint64_t step,
                            std::uint64_t t_ns, std::uint8_t health);
msg::AgentState state_msg(const ActuatorCommand& c, std::uint32_t id, std::uint64_t step,
                          std::uint64_t t_ns, std::uint8_t health);

}  // namespace coflow::agent::adapter
