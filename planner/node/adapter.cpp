#include "adapter.hpp"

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

msg::CentroidSetpoint to_msg(const Setpoint& sp, const Eigen::Vector2d& desired_m,
                             double altitude_m, std::uint64_t step, std::uint64_t t_ns) {
  msg::CentroidSetpoint m;
  m.sample_time_ns(t_ns);
  m.step(step);
  m.position_m(dds::to_msg(Eigen::Vector3d(sp.position_m.x(), sp.position_m.y(), altitude_m)));
  m.velocity_mps(dds::to_msg(Eigen::Vector3d(sp.velocity_mps.x(), sp.velocity_mps.y(), 0.0)));
  m.acceleration_mps2(
      dds::to_msg(Eigen::Vector3d(sp.acceleration_mps2.x(), sp.acceleration_mps2.y(), 0.0)));
  // The payload keeps its heading: the team carries it like a rigid body in formation.
  m.payload_yaw_rad(0.0);
  m.kappa_per_m(sp.kappa_per_m);
  m.status(to_msg(sp.status));
  m.desired_position_m(dds::to_msg(desired_m));
  m.jerk_mps3(dds::to_msg(Eigen::Vector3d(sp.jerk_mps3.x(), sp.jerk_mps3.y(), 0.0)));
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
