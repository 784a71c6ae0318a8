#pragma once
// The only place where planner core types and IDL types meet.
#include "coflow/dds/eigen.hpp"
#include "coflow/dds/validate.hpp"
#include "coflow/planner/planner.hpp"
#include "coflow/planner/team_watch.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::planner::adapter {

std::uint8_t to_msg(Status s);
msg::CentroidSetpoint to_msg(const Setpoint& sp, const Eigen::Vector2d& desired_m,
                             double altitude_m, std::uint64_t step, std::uint64_t t_ns);
// A sensed obstacle (physical radius; the node inflates it for the scenario).
scenario::Obstacle from_msg(const msg::Obstacle& m);
// An agent's reported health (HEALTH_*) and a person's command (MISSION_*), for TeamWatch.
AgentHealth health_of(std::uint8_t health);
OperatorCommand command_of(const msg::Mission& m);
// Where a tracked body is, in the plane.
Eigen::Vector2d position_xy(const msg::MocapPose& m);

}  // namespace coflow::planner::adapter
