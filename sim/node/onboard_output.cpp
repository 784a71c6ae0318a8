#include "coflow/sim/node/onboard_output.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/px4/settings.hpp"
#include "coflow/sim/node/adapter.hpp"
#include "coflow/sim/node/px4_side.hpp"
#include "coflow/sim/position_hold.hpp"

namespace coflow::sim {

namespace {

// The simulator is each aircraft's flight controller: it publishes each onboard state on the
// aircraft's topic and takes the agents' rotor commands. Where the agents read the onboard
// state is the clock's, picked once: TickOnboard or TopicOnboard below.
class SimulatedOnboard : public OnboardOutput {
 public:
  SimulatedOnboard(node::NodeContext& ctx, Simulator& sim)
      : sim_(sim),
        n_(sim.agent_count()),
        // Each aircraft's onboard state is its flight controller's: that side's participant.
        writers_(dds::instance_writers(ctx.flight_controller_participant(), dds::kOnboardTopic, 1,
                                       n_)) {}

  int processes() const override { return n_; }

  std::uint64_t command(int agent_id, const RotorVector& rotors, const ArmCommand& arm) override {
    return sim_.apply_command(agent_id, rotors, arm) != CommandResult::kOk ? 1 : 0;
  }

 protected:
  // Agent i's onboard state of tick k, written on its topic.
  msg::OnboardState write(int i, std::uint64_t k) {
    msg::OnboardState o = adapter::onboard(sim_, i, k);
    writers_[static_cast<std::size_t>(i - 1)]->write(o);
    return o;
  }
  bool writers_matched() const {
    return std::all_of(writers_.begin(), writers_.end(),
                       [](const auto& w) { return w->matched() >= 1; });
  }
  int agents() const { return n_; }

 private:
  Simulator& sim_;
  const int n_;
  std::vector<std::unique_ptr<dds::Writer<decltype(dds::kOnboardTopic)>>> writers_;
};

// Lockstep: the agents take their onboard state from the tick's sample (one sample a tick,
// not one per agent), so no agent's reader has to match; the topic too, for the tools.
class TickOnboard final : public SimulatedOnboard {
 public:
  using SimulatedOnboard::SimulatedOnboard;
  bool matched() const override { return true; }
  void publish(std::uint64_t k, std::int64_t /*run_ns*/, msg::Clock& tick) override {
    tick.onboard().resize(static_cast<std::size_t>(agents()));
    for (int i = 1; i <= agents(); ++i)
      tick.onboard()[static_cast<std::size_t>(i - 1)] = write(i, k);
  }
};

// Wall clock: each agent reads its aircraft's topic, as from a flight controller. An aircraft
// whose agent sent no command for `offboard_loss_s` holds where it is on the flight
// controller's own loops (position_hold.hpp, PX4's offboard-loss Hold) until commands come
// again (a restarted agent: the flight controller takes offboard back, as the bridge asks PX4).
class TopicOnboard final : public SimulatedOnboard {
 public:
  TopicOnboard(node::NodeContext& ctx, Simulator& sim, double offboard_loss_s, double gravity_mps2)
      : SimulatedOnboard(ctx, sim),
        sim_(sim),
        loss_ns_(static_cast<std::int64_t>(std::llround(offboard_loss_s * 1e9))) {
    for (int i = 1; i <= agents(); ++i)
      holds_.emplace_back(sim.params(), sim.hover(i), gravity_mps2);
    commanded_.fill(false);
    last_command_ns_.fill(-1);
    holding_.fill(false);
  }
  bool matched() const override { return writers_matched(); }
  void publish(std::uint64_t k, std::int64_t /*run_ns*/, msg::Clock& tick) override {
    tick.onboard().resize(0);
    for (int i = 1; i <= agents(); ++i) write(i, k);
  }
  std::uint64_t command(int agent_id, const RotorVector& rotors, const ArmCommand& arm) override {
    if (agent_id >= 1 && agent_id <= agents()) {
      commanded_[static_cast<std::size_t>(agent_id - 1)] = true;
      arm_[static_cast<std::size_t>(agent_id - 1)] = arm;
    }
    return SimulatedOnboard::command(agent_id, rotors, arm);
  }
  std::uint64_t answered(std::int64_t run_ns) override {
    std::uint64_t refused = 0;
    for (int i = 1; i <= agents(); ++i) {
      const auto x = static_cast<std::size_t>(i - 1);
      if (commanded_[x]) last_command_ns_[x] = run_ns;
      commanded_[x] = false;
      // Before the first command the aircraft rests at its hover inputs (the simulator's).
      const bool lost =
          loss_ns_ > 0 && last_command_ns_[x] >= 0 && run_ns - last_command_ns_[x] > loss_ns_;
      if (lost != holding_[x]) change(i, lost, run_ns);
      if (lost && sim_.apply_command(i, holds_[x].rotor_speeds(sim_.agent(i).body), arm_[x]) !=
                      CommandResult::kOk)
        ++refused;
    }
    return refused;
  }
  void summary(nlohmann::json& j, double /*stood_s*/) const override {
    j["offboard_loss"] = {{"timeout_s", 1e-9 * static_cast<double>(loss_ns_)},
                          {"holds", holds_entered_},
                          {"events", events_}};
  }

 private:
  void change(int i, bool lost, std::int64_t run_ns) {
    const auto x = static_cast<std::size_t>(i - 1);
    holding_[x] = lost;
    if (lost) {
      holds_[x].engage(sim_.agent(i).body);
      ++holds_entered_;
      const Eigen::Vector3d& p = holds_[x].hold_position_m();
      spdlog::warn(
          "aircraft {}: no command for {:.2f} s: its flight controller holds at ({:.3f}, "
          "{:.3f}, {:.3f}) t_ns={}",
          i, 1e-9 * static_cast<double>(loss_ns_), p.x(), p.y(), p.z(), run_ns);
    } else {
      spdlog::warn("aircraft {}: commands again: offboard t_ns={}", i, run_ns);
    }
    events_.push_back({{"aircraft", i}, {"hold", lost}, {"t_ns", run_ns}});
  }
  Simulator& sim_;
  const std::int64_t loss_ns_;
  std::vector<PositionHold> holds_;
  std::array<bool, kMaxAgents> commanded_{}, holding_{};
  std::array<std::int64_t, kMaxAgents> last_command_ns_{};
  std::array<ArmCommand, kMaxAgents> arm_{};
  int holds_entered_{0};
  nlohmann::json events_ = nlohmann::json::array();
};

// PX4 is each aircraft's flight controller, behind its bridge.
class Px4Onboard final : public OnboardOutput {
 public:
  Px4Onboard(node::NodeContext& ctx, Simulator& sim)
      : sim_(sim),
        n_(sim.agent_count()),
        settings_(px4::load_px4_settings(ctx.config_root())),
        px4_(make_px4_side(ctx, settings_)),
        // The arm's joints for the bridges (standing in for the arm bridge).
        arm_state_w_(dds::instance_writers(ctx.flight_controller_participant(), dds::kArmStateTopic,
                                           1, n_)) {}

  // The PX4 path: the bridges read the clock too, and take the onboard state's place.
  int processes() const override { return 2 * n_; }
  bool matched() const override {
    return px4_->matched() && std::all_of(arm_state_w_.begin(), arm_state_w_.end(),
                                          [](const auto& w) { return w->matched() >= 1; });
  }
  std::string describe_matching() const override { return px4_->describe_matching(); }
  double answer_window(double /*configured*/) const override { return 0.0; }

  void publish(std::uint64_t k, std::int64_t run_ns, msg::Clock& tick) override {
    // Through PX4 the onboard state is the bridges' (from PX4's odometry), not ours.
    tick.onboard().resize(0);
    // PX4's odometry and status of tick k, and the arm's joints (the arm bridge's part).
    px4_->publish(run_ns, sim_);
    for (int i = 1; i <= n_; ++i)
      arm_state_w_[static_cast<std::size_t>(i - 1)]->write(adapter::onboard(sim_, i, k));
  }

  // The rotor speeds go through the bridge and PX4; the arm is commanded directly.
  std::uint64_t command(int agent_id, const RotorVector& /*rotors*/,
                        const ArmCommand& arm) override {
    const auto idx = static_cast<std::size_t>(agent_id - 1);
    if (idx < arm_cmd_.size()) arm_cmd_[idx] = arm;
    return 0;
  }

  // PX4 streams its topics (best effort): tick k's again while the tick waits, for a bridge
  // whose reader matched after the first.
  std::function<void()> while_waiting(std::int64_t run_ns) override {
    return [this, run_ns] { px4_->publish(run_ns, sim_); };
  }

  // The rotors follow PX4's setpoints (from the bridges), the arms the agents' commands.
  std::uint64_t answered(std::int64_t run_ns) override {
    px4_->take(run_ns, sim_);
    std::uint64_t faults = 0;
    for (int i = 1; i <= n_; ++i) {
      if (sim_.apply_command(i, px4_->rotors(i), arm_cmd_[static_cast<std::size_t>(i - 1)]) !=
          CommandResult::kOk) {
        ++faults;
      }
    }
    return faults;
  }

  bool on_stand() const override { return !px4_->all_flying(); }
  std::string stand_expired(double stood_s) const override {
    return stood_s > settings_.arm_within_s ? "PX4 not armed in offboard within px4.arm_within_s"
                                            : std::string();
  }
  bool landing_ends_run() const override { return false; }
  void summary(nlohmann::json& j, double stood_s) const override {
    j["px4"] = px4_->summary();
    j["preflight_s"] = stood_s;
  }

 private:
  Simulator& sim_;
  const int n_;
  const px4::Px4Settings settings_;
  std::unique_ptr<Px4Side> px4_;
  std::vector<std::unique_ptr<dds::Writer<decltype(dds::kArmStateTopic)>>> arm_state_w_;
  std::array<ArmCommand, kMaxAgents> arm_cmd_{};
};

}  // namespace

std::unique_ptr<OnboardOutput> make_onboard_output(node::NodeContext& ctx, Simulator& sim,
                                                   const SimSettings& settings) {
  if (ctx.layout().through_px4()) return std::make_unique<Px4Onboard>(ctx, sim);
  if (ctx.layout().onboard_in_tick()) return std::make_unique<TickOnboard>(ctx, sim);
  return std::make_unique<TopicOnboard>(ctx, sim, settings.offboard_loss_s,
                                        settings.sim.gravity_mps2);
}

}  // namespace coflow::sim
