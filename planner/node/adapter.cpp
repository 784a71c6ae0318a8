#include "coflow/planner/node/adapter.hpp"

#include <cmath>

namespace coflow::planner::adapter {

std::uint8_t to_msg(Status s) {
  switch (s) {
    case Status::kStarting:
      return msg::PLAN_STARTING;
    case Status::kCruising:
      return msg::PLAN_CRUISING;
    case Status::kArriving:
      return msg::PLAN_ARRIVING;
    case Status::kArrived:
      return msg::PLAN_ARRIVED;
    case Status::kHolding:
      return msg::PLAN_HOLDING;
    case Status::kFailed:
      return msg::PLAN_FAILED;
  }
  return msg::PLAN_FAILED;
}

namespace {
// A horizontal vector of the planner's plane on the wire's Vec3 (z = `z`).
msg::Vec3 xy_to_msg(const Eigen::Vector2d& v, double z = 0.0) {
  return dds::to_msg(Eigen::Vector3d(v.x(), v.y(), z));
}
}  // namespace

msg::CentroidSetpoint to_msg(const Setpoint& sp, const Eigen::Vector2d& desired_m,
                             double altitude_m, std::uint64_t step, std::uint64_t t_ns) {
  msg::CentroidSetpoint m;
  m.sample_time_ns(t_ns);
  m.step(step);
  m.position_m(xy_to_msg(sp.position_m, altitude_m));
  m.velocity_mps(xy_to_msg(sp.velocity_mps));
  m.acceleration_mps2(xy_to_msg(sp.acceleration_mps2));
  // The payload keeps its heading: the team carries it like a rigid body in formation.
  m.payload_yaw_rad(0.0);
  m.kappa_per_m(sp.kappa_per_m);
  m.status(to_msg(sp.status));
  m.desired_position_m(dds::to_msg(desired_m));
  m.jerk_mps3(xy_to_msg(sp.jerk_mps3));
  return m;
}

scenario::Obstacle from_msg(const msg::Obstacle& m) {
  return {dds::to_eigen(m.center_m()), m.radius_m()};
}

AgentHealth health_of(std::uint8_t health) {
  switch (health) {
    case msg::HEALTH_OK:
      return AgentHealth::kNominal;
    case msg::HEALTH_HOLD:
      return AgentHealth::kHold;
    case msg::HEALTH_LANDING:
      return AgentHealth::kLanding;
    default:
      return AgentHealth::kFault;
  }
}

OperatorCommand command_of(const msg::Mission& m) {
  switch (m.command()) {
    case msg::MISSION_GO:
      return OperatorCommand::kGo;
    case msg::MISSION_LAND:
      return OperatorCommand::kLand;
    case msg::MISSION_ABORT:
      return OperatorCommand::kAbort;
    default:
      return OperatorCommand::kHold;  // MISSION_HOLD (validate.cpp drops unknown codes)
  }
}

Eigen::Vector2d position_xy(const msg::MocapPose& m) {
  return dds::to_eigen(m.position_m()).head<2>();
}

}  // namespace coflow::planner::adapter
