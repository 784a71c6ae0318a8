#pragma once
// The simulator speaking PX4's side (a scenario's `px4:` section): per vehicle one PX4 stand-in
// (sim/px4_standin, PX4's commander rules) on PX4's own topics, types and QoS:
//   reads  rt/<ns>/fmu/in/offboard_control_mode, vehicle_command, and actuator_motors or
//          vehicle_thrust_setpoint + vehicle_torque_setpoint;
//   writes rt/<ns>/fmu/out/vehicle_odometry and vehicle_status[_v1] (the truth, as PX4's EKF
//          fusing motion capture would report it) every tick.
// The rotor speeds the simulator applies then come from PX4's setpoints, not from the agents'
// commands: offboard -> the setpoint (ActuatorMotors through the motor map and PX4's thrust
// curve, or thrust/torque through PX4's allocation); disarmed -> stopped; PX4 holding or
// landing -> the last offboard rotor speeds (PX4's own controllers are not modelled).
//
// Lockstep: the bridges stamp what they send with the tick's time; tick k waits for every
// vehicle's OffboardControlMode of tick k (and its setpoint, when the status of tick k said
// armed in OFFBOARD), at most run.lockstep_timeout_s.
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/node/context.hpp"
#include "coflow/px4/settings.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::sim {

class Px4Side {
 public:
  virtual ~Px4Side() = default;
  // Every vehicle's odometry and status of tick `now_ns` (stamped with it, in microseconds).
  virtual void publish(std::int64_t now_ns, const Simulator& sim) = 0;
  // Lockstep: waits (bounded) until tick `now_ns`'s inputs from every bridge are here; then
  // (both clocks) hands what arrived to the stand-ins and advances them.
  virtual void take(std::int64_t now_ns, const Simulator& sim) = 0;
  // Vehicle `agent_id`'s rotor speeds now (after take()).
  virtual const RotorVector& rotors(int agent_id) const = 0;
  // Every vehicle has been armed in OFFBOARD at least once (the team left its stand).
  virtual bool all_flying() const = 0;
  // Every bridge's endpoints are matched (discovery).
  virtual bool matched() const = 0;
  virtual std::string describe_matching() const = 0;
  virtual nlohmann::json summary() const = 0;
};

std::unique_ptr<Px4Side> make_px4_side(node::NodeContext& ctx, const px4::Px4Settings& s);

}  // namespace coflow::sim
