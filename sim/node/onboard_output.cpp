#include "coflow/sim/node/onboard_output.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/px4/settings.hpp"
#include "coflow/sim/node/adapter.hpp"
#include "coflow/sim/node/px4_side.hpp"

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

// Wall clock: each agent reads its aircraft's topic, as from a flight controller.
class TopicOnboard final : public SimulatedOnboard {
 public:
  using SimulatedOnboard::SimulatedOnboard;
  bool matched() const override { return writers_matched(); }
  void publish(std::uint64_t k, std::int64_t /*run_ns*/, msg::Clock& tick) override {
    tick.onboard().resize(0);
    for (int i = 1; i <= agents(); ++i) write(i, k);
  }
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

std::unique_ptr<OnboardOutput> make_onboard_output(node::NodeContext& ctx, Simulator& sim) {
  if (ctx.layout().through_px4()) return std::make_unique<Px4Onboard>(ctx, sim);
  if (ctx.layout().onboard_in_tick()) return std::make_unique<TickOnboard>(ctx, sim);
  return std::make_unique<TopicOnboard>(ctx, sim);
}

}  // namespace coflow::sim
