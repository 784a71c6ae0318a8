#pragma once
// What an aircraft's flight controller does when its offboard commands stop: PX4, after
// COM_OF_LOSS_T without offboard setpoints, takes COM_OBL_RC_ACT (Hold by default) and holds
// the aircraft where it is with its own position and attitude loops. The simulator stands in
// for that controller while an agent is gone (restart: on-failure, docs/failsafe.md), so that
// a test of a restarted agent flies what a real aircraft would, not the last rotor speeds
// forever. A cascaded PD: position -> thrust vector (the aircraft's hover thrust, its share of
// the payload included, as feed-forward) -> attitude about the yaw it had -> body moments
// (the hover inputs' static moment as feed-forward) -> rotor speeds through the allocation.
// Pure, fixed size.

#include "coflow/sim/agent_model.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

struct PositionHoldGains {
  double position_per_s2{4.0};  // [1/s^2] 2 rad/s: soft beside the grasp, as a hold is
  double velocity_per_s{3.2};   // [1/s] damping ratio 0.8
  double attitude_per_s2{150.0};
  double rate_per_s{22.0};
};

class PositionHold {
 public:
  PositionHold(const AgentParams& params, const HoverInputs& hover, double gravity_mps2,
               const PositionHoldGains& gains = {});
  // Holds from here: the body's position now and its yaw.
  void engage(const RigidBodyState& body);
  // The rotor speeds that hold it, for the body's state now (within the rotor limits).
  RotorVector rotor_speeds(const RigidBodyState& body) const;
  const Eigen::Vector3d& hold_position_m() const { return hold_m_; }

 private:
  AgentParams p_;
  PositionHoldGains g_;
  double gravity_mps2_;
  Eigen::Vector4d hover_wrench_{Eigen::Vector4d::Zero()};  // [N, N m; body]
  Eigen::Matrix<double, kMaxRotors, 4> allocation_pinv_;
  Eigen::Vector3d hold_m_{Eigen::Vector3d::Zero()};
  double yaw_rad_{0.0};
};

}  // namespace coflow::sim
