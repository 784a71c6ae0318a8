#pragma once
// The only place where agent core types and IDL types meet.
#include "coflow/agent/agent_core.hpp"
#include "coflow/dds/validate.hpp"

namespace coflow::agent::adapter {

CentroidSetpoint from_msg(const msg::CentroidSetpoint& m);
ControlState from_msg(const msg::OnboardState& m, int arm_dof);
Eigen::Vector3d target_of(const msg::AgentState& m);
msg::ActuatorCommand to_msg(const ActuatorCommand& c, std::uint32_t id, std::uint64_t step,
                            std::uint64_t t_ns, std::uint8_t health);
msg::AgentState state_msg(const ActuatorCommand& c, const ControlState& s, std::uint32_t id,
                          std::uint64_t step, std::uint64_t t_ns, std::uint8_t health);

}  // namespace coflow::agent::adapter
