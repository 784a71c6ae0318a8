#pragma once
// The only place where planner core types and IDL types meet.
#include "coflow/dds/validate.hpp"
#include "coflow/planner/planner.hpp"

namespace coflow::planner::adapter {

std::uint8_t to_msg(Status s);
msg::CentroidSetpoint to_msg(const Setpoint& sp, const Eigen::Vector2d& desired_m, double altitude_m,
                             std::uint64_t step, std::uint64_t t_ns);

}  // namespace coflow::planner::adapter
