#include "coflow/sim/node/px4_side.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/px4/io/convert.hpp"
#include "coflow/px4/io/topics.hpp"
#include "coflow/px4/motor_map.hpp"
#include "coflow/px4/odometry.hpp"
#include "coflow/px4/rotor_normalisation.hpp"
#include "coflow/px4/wrench_normalisation.hpp"
#include "coflow/px4_standin/px4_standin.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace coflow::sim {

namespace {

using px4::Release;
namespace io = px4::io;

OffboardLossAction loss_action(px4::LossAction a) {
  switch (a) {
    case px4::LossAction::kLand:
      return OffboardLossAction::kLand;
    case px4::LossAction::kHold:
      return OffboardLossAction::kHold;
    case px4::LossAction::kPosition:
      break;
  }
  return OffboardLossAction::kPosition;
}

const char* to_string(StandInControl c) {
  switch (c) {
    case StandInControl::kStopped:
      return "stopped";
    case StandInControl::kOffboardMotors:
      return "offboard_motors";
    case StandInControl::kOffboardThrustTorque:
      return "offboard_thrust_torque";
    case StandInControl::kHold:
      return "hold";
    case StandInControl::kLand:
      return "land";
  }
  return "?";
}

// How a tick waits for the bridges' answers to it, picked once from the run layout:
//   BoundedAnswerWait (lockstep): until every vehicle's answer of the tick is here, draining as
//     it comes, at most run.lockstep_timeout_s;
//   NoAnswerWait (wall clock): not at all: the stand-ins take what has come, as PX4 would.
class AnswerWait {
 public:
  virtual ~AnswerWait() = default;
  // Waits until `answered()`, calling `drain()` on every wake-up; true when it waited (so
  // that whoever has not answered counts a timed-out wait).
  virtual bool wait(const std::function<bool()>& answered, const std::function<void()>& drain) = 0;
};

class BoundedAnswerWait final : public AnswerWait {
 public:
  explicit BoundedAnswerWait(node::NodeContext& ctx)
      : ctx_(ctx), timeout_(static_cast<int>(ctx.run().lockstep_timeout_s * 1000)) {}

  bool wait(const std::function<bool()>& answered, const std::function<void()>& drain) override {
    const auto until = std::chrono::steady_clock::now() + timeout_;
    dds::Waiter& w = ctx_.waiter();
    while (!answered() && std::chrono::steady_clock::now() < until && !ctx_.stop_requested()) {
      const auto seen = w.generation();
      drain();
      if (answered()) break;
      w.wait_until(seen, until);
    }
    return true;
  }

 private:
  node::NodeContext& ctx_;
  const std::chrono::milliseconds timeout_;
};

class NoAnswerWait final : public AnswerWait {
 public:
  bool wait(const std::function<bool()>& /*answered*/,
            const std::function<void()>& /*drain*/) override {
    return false;
  }
};

std::unique_ptr<AnswerWait> make_answer_wait(node::NodeContext& ctx) {
  if (ctx.layout().lockstep()) return std::make_unique<BoundedAnswerWait>(ctx);
  return std::make_unique<NoAnswerWait>();
}

template <Release R>
class Px4SideImpl final : public Px4Side {
  using W = io::Wire<R>;
  using P = io::Px4Topics<R>;

  struct Vehicle {
    Vehicle(dds::Participant& p, const std::string& ns, const Px4StandInParams& sp, dds::Waiter* w,
            bool direct_actuator)
        : standin(sp),
          odometry_w(p, P::VehicleOdometry::in(ns)),
          status_w(p, P::VehicleStatus::in(ns)),
          mode_r(p, P::OffboardControlMode::in(ns), w),
          command_r(p, P::VehicleCommand::in(ns), w) {
      if (direct_actuator) {
        motors_r = std::make_unique<dds::Reader<typename P::ActuatorMotors>>(
            p, P::ActuatorMotors::in(ns), w);
      } else {
        thrust_r = std::make_unique<dds::Reader<typename P::VehicleThrustSetpoint>>(
            p, P::VehicleThrustSetpoint::in(ns), w);
        torque_r = std::make_unique<dds::Reader<typename P::VehicleTorqueSetpoint>>(
            p, P::VehicleTorqueSetpoint::in(ns), w);
      }
    }
    Px4StandIn standin;
    dds::Writer<typename P::VehicleOdometry> odometry_w;
    dds::Writer<typename P::VehicleStatus> status_w;
    dds::Reader<typename P::OffboardControlMode> mode_r;
    dds::Reader<typename P::VehicleCommand> command_r;
    std::unique_ptr<dds::Reader<typename P::ActuatorMotors>> motors_r;
    std::unique_ptr<dds::Reader<typename P::VehicleThrustSetpoint>> thrust_r;
    std::unique_ptr<dds::Reader<typename P::VehicleTorqueSetpoint>> torque_r;

    std::uint64_t mode_us{0};      // stamp of the newest OffboardControlMode
    std::uint64_t setpoint_us{0};  // stamp of the newest setpoint (thrust and torque: both)
    std::uint64_t thrust_us{0}, torque_us{0};
    bool expect_setpoint{false};  // the status just published said armed in OFFBOARD
    bool have_setpoint{false};
    px4::MotorSetpoint motors{};
    px4::ThrustTorqueSetpoint tt{};
    RotorVector rotors{RotorVector::Zero()};
    StandInControl control{StandInControl::kStopped};
    bool ever_offboard{false};
    std::uint64_t modes{0}, setpoints{0}, commands{0}, commands_rejected{0},
        lockstep_waits_timed_out{0};
    std::int64_t last_signal_ns{-1}, first_offboard_ns{-1}, failsafe_ns{-1}, hold_ns{-1};
    nlohmann::json events = nlohmann::json::array();
  };

 public:
  Px4SideImpl(node::NodeContext& ctx, const px4::Px4Settings& s)
      : s_(s),
        rotors_(vehicle::rotor_params_from(ctx.scenario().manipulator)),
        normaliser_(rotors_),
        answers_(make_answer_wait(ctx)) {
    const bool motors = s.mode == px4::ControlMode::kDirectActuator;
    if (motors) {
      const px4::MotorMapResult m = px4::make_motor_map(
          rotors_,
          px4::with_reversed_spins(px4::px4_default_geometry(ctx.scenario().manipulator.airframe)));
      map_ = m.map;
    }
    for (int i = 1; i <= ctx.scenario().team.agents; ++i) {
      Px4StandInParams p;
      p.release = R;
      p.com_of_loss_t_s = s.com_of_loss_t_s;
      p.loss_action = loss_action(s.loss_action);
      p.system_id = static_cast<std::uint8_t>(i);
      vehicles_.push_back(std::make_unique<Vehicle>(ctx.participant(), s.vehicle_namespace(i), p,
                                                    &ctx.waiter(), motors));
    }
    spdlog::info("speaking PX4 {} ({}) for {} vehicles on rt/{}_<i>/fmu/...", px4::to_string(R),
                 s.mode_text, vehicles_.size(), s.namespace_prefix);
  }

  void publish(std::int64_t now_ns, const Simulator& sim) override {
    const auto us = static_cast<std::uint64_t>(now_ns / 1000);
    for (std::size_t v = 0; v < vehicles_.size(); ++v) {
      Vehicle& veh = *vehicles_[v];
      const AgentState& a = sim.agent(static_cast<int>(v) + 1);
      px4::OnboardEstimate e;
      e.position_m = a.body.position_m;
      e.velocity_mps = a.body.velocity_mps;
      e.orientation = a.body.orientation.normalized();
      e.angular_velocity_rad_s = a.body.angular_velocity_rad_s;
      px4::Px4Odometry o = px4::from_onboard(e, us);
      o.timestamp_sample_us = us;
      typename W::VehicleOdometry om;
      io::from_core(o, om);
      veh.odometry_w.write(om);
      px4::Px4Status st = veh.standin.status(now_ns);
      st.timestamp_us = us;
      typename W::VehicleStatus sm;
      io::from_core(st, sm);
      veh.status_w.write(sm);
      veh.expect_setpoint = st.armed() && st.nav_state == px4::nav::kOffboard;
    }
  }

  void take(std::int64_t now_ns, const Simulator& sim) override {
    const auto us = static_cast<std::uint64_t>(now_ns / 1000);
    drain(now_ns);
    // Tick 0 has no answer to wait for: a bridge streams once it has the agent's command of
    // the tick before.
    const bool first = first_take_;
    first_take_ = false;
    if (!first && answers_->wait([&] { return answered(us); }, [&] { drain(now_ns); })) {
      for (auto& vp : vehicles_) {
        if (!answered_one(*vp, us)) ++vp->lockstep_waits_timed_out;
      }
    }
    for (std::size_t v = 0; v < vehicles_.size(); ++v) {
      Vehicle& veh = *vehicles_[v];
      const int id = static_cast<int>(v) + 1;
      veh.standin.step(now_ns, landed(sim, id));
      const StandInControl c = veh.standin.control(now_ns);
      if (c != veh.control) {
        spdlog::warn("PX4 stand-in {}: {} -> {} (nav_state {}, failsafe {}) t_ns={}", id,
                     to_string(veh.control), to_string(c),
                     static_cast<int>(veh.standin.nav_state()), veh.standin.failsafe(), now_ns);
        veh.events.push_back(
            {{"t_ns", now_ns}, {"control", to_string(c)}, {"failsafe", veh.standin.failsafe()}});
        if (c == StandInControl::kHold || c == StandInControl::kLand) veh.hold_ns = now_ns;
        if (veh.standin.failsafe() && veh.failsafe_ns < 0) veh.failsafe_ns = now_ns;
        veh.control = c;
      }
      switch (c) {
        case StandInControl::kStopped:
          veh.rotors.setZero();
          break;
        case StandInControl::kOffboardMotors:
        case StandInControl::kOffboardThrustTorque:
          if (!veh.ever_offboard) {
            veh.ever_offboard = true;
            veh.first_offboard_ns = now_ns;
          }
          if (veh.have_setpoint) veh.rotors = rotors_of(veh, c);
          break;
        case StandInControl::kHold:
        case StandInControl::kLand:
          break;  // PX4's controllers are not modelled: the last offboard speeds stay
      }
    }
  }

  const RotorVector& rotors(int agent_id) const override {
    return vehicles_[static_cast<std::size_t>(agent_id - 1)]->rotors;
  }

  bool all_flying() const override {
    for (const auto& v : vehicles_) {
      if (!v->ever_offboard) return false;
    }
    return true;
  }

  bool matched() const override {
    for (const auto& v : vehicles_) {
      if (v->mode_r.matched() < 1 || v->odometry_w.matched() < 1 || v->status_w.matched() < 1)
        return false;
    }
    return true;
  }

  std::string describe_matching() const override {
    std::string s;
    for (std::size_t v = 0; v < vehicles_.size(); ++v) {
      s += ", PX4 " + std::to_string(v + 1) + ": " +
           std::to_string(vehicles_[v]->mode_r.matched()) + " bridges";
    }
    return s;
  }

  nlohmann::json summary() const override {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& vp : vehicles_) {
      const Vehicle& v = *vp;
      auto s_of = [](std::int64_t ns) { return ns < 0 ? -1.0 : 1e-9 * static_cast<double>(ns); };
      a.push_back({{"offboard_control_modes", v.modes},
                   {"setpoints", v.setpoints},
                   {"vehicle_commands", v.commands},
                   {"vehicle_commands_rejected", v.commands_rejected},
                   {"lockstep_waits_timed_out", v.lockstep_waits_timed_out},
                   {"armed", v.standin.armed()},
                   {"nav_state", v.standin.nav_state()},
                   {"failsafe", v.standin.failsafe()},
                   {"offboard_losses", v.standin.offboard_losses()},
                   {"first_offboard_t_s", s_of(v.first_offboard_ns)},
                   {"last_offboard_signal_t_s", s_of(v.last_signal_ns)},
                   {"offboard_failsafe_t_s", s_of(v.failsafe_ns)},
                   {"com_of_loss_t_s", s_.com_of_loss_t_s},
                   {"final_control", to_string(v.control)},
                   {"events", v.events}});
    }
    return nlohmann::json{{"release", s_.release_text}, {"mode", s_.mode_text}, {"vehicles", a}};
  }

 private:
  static bool landed(const Simulator& sim, int id) {
    // Near the ground and slow: the stand-in's auto-disarm input.
    const AgentState& a = sim.agent(id);
    return a.body.position_m.z() < 0.15 && a.body.velocity_mps.norm() < 0.25;
  }

  bool answered_one(const Vehicle& v, std::uint64_t us) const {
    if (v.mode_us < us) return false;
    return !v.expect_setpoint || v.setpoint_us >= us;
  }
  bool answered(std::uint64_t us) const {
    for (const auto& v : vehicles_) {
      if (!answered_one(*v, us)) return false;
    }
    return true;
  }

  void drain(std::int64_t now_ns) {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      Vehicle& v = *vehicles_[i];
      typename W::VehicleCommand cm;
      while (v.command_r.take(cm)) {
        px4::Px4Command c;
        io::to_core(cm, c);
        const Px4CommandResult r = v.standin.on_vehicle_command(now_ns, c);
        ++v.commands;
        if (r != Px4CommandResult::kAccepted && r != Px4CommandResult::kNotForUs)
          ++v.commands_rejected;
        spdlog::info("PX4 stand-in {}: command {} param1 {} -> result {}", i + 1, c.command,
                     c.param1, static_cast<int>(r));
      }
      if (v.motors_r) {
        typename W::ActuatorMotors m;
        while (v.motors_r->take(m)) {
          io::to_core(m, v.motors);
          v.setpoint_us = std::max<std::uint64_t>(v.setpoint_us, m.timestamp_());
          v.have_setpoint = true;
          ++v.setpoints;
        }
      } else {
        typename W::VehicleThrustSetpoint th;
        typename W::VehicleTorqueSetpoint tq;
        while (v.thrust_r->take(th)) {
          v.tt.thrust_frd = {th.xyz_()[0], th.xyz_()[1], th.xyz_()[2]};
          v.thrust_us = std::max<std::uint64_t>(v.thrust_us, th.timestamp_());
        }
        while (v.torque_r->take(tq)) {
          v.tt.torque_frd = {tq.xyz_()[0], tq.xyz_()[1], tq.xyz_()[2]};
          v.torque_us = std::max<std::uint64_t>(v.torque_us, tq.timestamp_());
        }
        if (std::min(v.thrust_us, v.torque_us) > v.setpoint_us) {
          v.setpoint_us = std::min(v.thrust_us, v.torque_us);
          v.have_setpoint = true;
          ++v.setpoints;
        }
      }
      // Last: a mode sample means the tick's setpoint was written before it.
      typename W::OffboardControlMode om;
      while (v.mode_r.take(om)) {
        px4::OffboardModeFlags f;
        io::to_core(om, f);
        v.standin.on_offboard_control_mode(now_ns, f);
        v.mode_us = std::max<std::uint64_t>(v.mode_us, om.timestamp_());
        v.last_signal_ns = now_ns;
        ++v.modes;
      }
    }
  }

  RotorVector rotors_of(const Vehicle& v, StandInControl c) const {
    RotorVector w = RotorVector::Zero();
    if (c == StandInControl::kOffboardMotors) {
      for (int k = 0; k < rotors_.count; ++k) {
        const float u =
            v.motors
                .control[static_cast<std::size_t>(map_.px4_of_coflow[static_cast<std::size_t>(k)])];
        w[k] = std::isfinite(u) ? px4::omega_from_relative_thrust(
                                      std::clamp(static_cast<double>(u), 0.0, 1.0), rotors_)
                                : 0.0;  // NaN: PX4 stops the motor
      }
    } else {
      const vehicle::VectorR u = normaliser_.relative_thrusts(v.tt);
      for (int k = 0; k < rotors_.count && k < u.size(); ++k)
        w[k] = px4::omega_from_relative_thrust(u[k], rotors_);
    }
    return w;
  }

  const px4::Px4Settings s_;
  const vehicle::RotorParams rotors_;
  const px4::WrenchNormaliser normaliser_;
  std::unique_ptr<AnswerWait> answers_;
  px4::MotorMap map_{};
  std::vector<std::unique_ptr<Vehicle>> vehicles_;
  bool first_take_{true};
};

}  // namespace

std::unique_ptr<Px4Side> make_px4_side(node::NodeContext& ctx, const px4::Px4Settings& s) {
  switch (s.release) {
    case Release::kV1_14:
      return std::make_unique<Px4SideImpl<Release::kV1_14>>(ctx, s);
    case Release::kV1_15:
      return std::make_unique<Px4SideImpl<Release::kV1_15>>(ctx, s);
    case Release::kV1_16:
      break;
  }
  return std::make_unique<Px4SideImpl<Release::kV1_16>>(ctx, s);
}

}  // namespace coflow::sim
