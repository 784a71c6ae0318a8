#include "coflow/agent/node/input_timing.hpp"

#include <array>
#include <string>

#include "coflow/agent/carry_forward.hpp"
#include "coflow/dds/topics.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/stats.hpp"

namespace coflow::agent {

namespace {

// Wall clock: an onboard state older than this means its publisher (the simulator or the
// flight-controller bridge, both at the control rate) is gone.
constexpr std::int64_t kOnboardTimeout_ns = 250'000'000;

std::size_t at(InputStream s) { return static_cast<std::size_t>(s); }

// Lockstep: exactly tick k's inputs, whatever order DDS delivered them in; ages are in sim
// time (the tick's dt), so a fault is as repeatable as the rest.
class ExactInputs final : public InputTiming {
 public:
  ExactInputs(const FailsafeParams& fp, int agents, int self_index)
      : peer_timeout_s_(fp.peer_timeout_s), agents_(agents), self_(self_index) {}

  // Exact inputs carry nothing by time: each is of the instant it came.
  std::int64_t settle(InputStream stream, std::uint64_t /*stamp_ns*/,
                      std::int64_t heard_ns) override {
    settled_ns_[at(stream)] = heard_ns;
    return heard_ns;
  }
  std::int64_t settle_setpoint(int /*source*/, std::uint64_t stamp_ns,
                               std::int64_t heard_ns) override {
    return settle(InputStream::kSetpoint, stamp_ns, heard_ns);
  }
  void settle_peer(int /*index*/, std::uint64_t /*stamp_ns*/, std::int64_t /*heard_ns*/) override {}
  std::int64_t pose_settled_ns() const override { return settled_ns_[at(InputStream::kPose)]; }

  std::int64_t begin_cycle(const node::Tick& t, bool /*state_cycle*/) override {
    at_ns_ = t.now_ns;
    return at_ns_;
  }
  std::int64_t at_ns() const override { return at_ns_; }

  // The tick waits for its onboard state: it is never silent.
  bool onboard_silent(std::int64_t /*heard_ns*/, std::int64_t /*now_ns*/) const override {
    return false;
  }
  void failsafe_peers(const PeerSamples& peers, const node::Tick& t,
                      FailsafeInputs& fin) const override {
    for (int i = 0; i < agents_; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      // Tick k sees a peer exactly as its state of k-1 says (never a faster peer's k).
      if (const PeerSample* s = peers.at_step(i, static_cast<std::int64_t>(t.step) - 1)) {
        fin.peer_heard_ns[idx] = t.now_ns;
        fin.peer_mode[idx] = s->mode;
      }
    }
  }
  // Exactly k-1's target, as every agent sees it, carried over the tick.
  bool peer_target(const PeerSamples& peers, int index, const node::Tick& t,
                   const FailsafeInputs& /*fin*/, const Eigen::Vector3d& centroid_velocity_mps,
                   Eigen::Vector3d& target_m) const override {
    if (index == self_) return false;
    const PeerSample* s = peers.at_step(index, static_cast<std::int64_t>(t.step) - 1);
    if (s == nullptr) return false;
    target_m = carry_forward(s->target_m, centroid_velocity_mps, t.dt_s, peer_timeout_s_);
    return true;
  }

  // The state and the setpoint of tick k are of its instant.
  void carry_state(ControlState& /*state*/) const override {}
  void carry_setpoint(CentroidSetpoint& /*setpoint*/, std::int64_t /*heard_ns*/) const override {}
  double core_dt_s(std::uint64_t /*onboard_stamp_ns*/, std::int64_t /*heard_ns*/,
                   const node::Tick& t) override {
    return t.dt_s;
  }

  // Every tick's state: the peers' tick k+1 waits for it.
  bool state_due(std::int64_t /*now_ns*/, bool /*changed*/) const override { return true; }
  void state_sent(std::int64_t /*now_ns*/) override {}

  // Lockstep inputs have no gaps to report: each tick waits for its own.
  void close_gaps() override {}
  void gaps_json(nlohmann::json& /*j*/) const override {}

 private:
  const double peer_timeout_s_;
  const int agents_;
  const int self_;
  std::array<std::int64_t, 3> settled_ns_{};
  std::int64_t at_ns_{0};
};

// Wall clock: every input is some time old when a cycle uses it; each is carried by its age
// to the cycle's instant (carry_forward.hpp).
class AgedInputs final : public InputTiming {
 public:
  AgedInputs(const FailsafeParams& fp, int agents, int self_index, double control_rate_hz)
      : setpoint_timeout_s_(fp.setpoint_timeout_s),
        mocap_timeout_s_(fp.mocap_timeout_s),
        peer_timeout_s_(fp.peer_timeout_s),
        peer_timeout_ns_(static_cast<std::int64_t>(fp.peer_timeout_s * 1e9)),
        max_dt_s_(4.0 * (1.0 / control_rate_hz)),
        agents_(agents),
        self_(self_index),
        gaps_{runtime::GapStats(static_cast<std::int64_t>(fp.setpoint_timeout_s * 1e9)),
              runtime::GapStats(kOnboardTimeout_ns),
              runtime::GapStats(static_cast<std::int64_t>(fp.mocap_timeout_s * 1e9))} {
    peer_gaps_.fill(runtime::GapStats(peer_timeout_ns_));
  }

  // The receipt as of the stream's fastest delivery (ArrivalClock).
  std::int64_t settle(InputStream stream, std::uint64_t stamp_ns, std::int64_t heard_ns) override {
    gaps_[at(stream)].heard(heard_ns);
    settled_ns_[at(stream)] = arrival_[at(stream)].settle(stamp_ns, heard_ns);
    return settled_ns_[at(stream)];
  }
  std::int64_t settle_setpoint(int source, std::uint64_t stamp_ns, std::int64_t heard_ns) override {
    const std::size_t s = at(InputStream::kSetpoint);
    gaps_[s].heard(heard_ns);
    ArrivalClock& clock = source == 0 ? arrival_[s] : standby_arrival_;
    settled_ns_[s] = clock.settle(stamp_ns, heard_ns);
    return settled_ns_[s];
  }
  void settle_peer(int index, std::uint64_t stamp_ns, std::int64_t heard_ns) override {
    const auto idx = static_cast<std::size_t>(index);
    peer_settled_ns_[idx] = peer_arrival_[idx].settle(stamp_ns, heard_ns);
    peer_gaps_[idx].heard(heard_ns);
  }
  std::int64_t pose_settled_ns() const override { return settled_ns_[at(InputStream::kPose)]; }

  // A cycle on a new onboard state answers that state, so its instant (the state's settled
  // receipt, the same for every agent cycling on one simulator tick or estimate); a timer
  // cycle, now. (Carried to each agent's own wake-up instead, two agents 0.1-0.5 ms apart
  // disagreed by as much at every tick: docs/results.md, "Wall clock", finding 4.)
  std::int64_t begin_cycle(const node::Tick& t, bool state_cycle) override {
    at_ns_ = state_cycle ? settled_ns_[at(InputStream::kOnboard)] : t.now_ns;
    return at_ns_;
  }
  std::int64_t at_ns() const override { return at_ns_; }

  // A bridge that went silent: nothing carries this agent's commands to the motors any more.
  bool onboard_silent(std::int64_t heard_ns, std::int64_t now_ns) const override {
    return now_ns - heard_ns > kOnboardTimeout_ns;
  }
  // Each peer as its newest sample's receipt says.
  void failsafe_peers(const PeerSamples& peers, const node::Tick& /*t*/,
                      FailsafeInputs& fin) const override {
    for (int i = 0; i < agents_; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      fin.peer_heard_ns[idx] = peers.heard_ns(i);
      if (const PeerSample* s = peers.newest(i)) {
        fin.peer_mode[idx] = s->mode;
        fin.peer_setpoint_step[idx] = s->setpoint_step;
      }
    }
  }
  // The newest fresh target, carried from when it came (as of its stream's fastest delivery).
  bool peer_target(const PeerSamples& peers, int index, const node::Tick& t,
                   const FailsafeInputs& fin, const Eigen::Vector3d& centroid_velocity_mps,
                   Eigen::Vector3d& target_m) const override {
    if (index == self_) return false;
    const PeerSample* s = peers.newest_fresh(index, t.now_ns, peer_timeout_ns_);
    if (s == nullptr) return false;
    const auto idx = static_cast<std::size_t>(index);
    const double age_s = age_at_cycle_s(peer_settled_ns_[idx]);
    const double max_s =
        fresh_carry_s(peer_timeout_s_, fin.peer_heard_ns[idx], peer_settled_ns_[idx]);
    target_m = carry_forward(s->target_m, centroid_velocity_mps, age_s, max_s);
    return true;
  }

  // A cycle on a new state carries nothing; a timer cycle, whose state did not come (the
  // stream, or our receiving thread, late), carries it by the time since it came, up to the
  // pose's time-out, after which the failsafe acts on stale measurements anyway.
  void carry_state(ControlState& state) const override {
    agent::carry_state(state, age_at_cycle_s(settled_ns_[at(InputStream::kOnboard)]),
                       mocap_timeout_s_);
  }
  void carry_setpoint(CentroidSetpoint& setpoint, std::int64_t heard_ns) const override {
    const std::int64_t settled_ns = settled_ns_[at(InputStream::kSetpoint)];
    setpoint.position_m =
        carry_forward(setpoint.position_m, setpoint.velocity_mps, age_at_cycle_s(settled_ns),
                      fresh_carry_s(setpoint_timeout_s_, heard_ns, settled_ns));
  }
  // The interval the onboard estimator's clock moved (EstimatorClock).
  double core_dt_s(std::uint64_t onboard_stamp_ns, std::int64_t heard_ns,
                   const node::Tick& t) override {
    return estimator_clock_.step(onboard_stamp_ns, heard_ns, t.now_ns, t.dt_s, max_dt_s_);
  }

  // At the topic's period (a cycle within a quarter period early counts), not at every
  // control cycle: it is most of what crosses the air for a team; at once when it changed.
  bool state_due(std::int64_t now_ns, bool changed) const override {
    return changed || now_ns - state_sent_ns_ >= state_period_ns_ - state_period_ns_ / 4;
  }
  void state_sent(std::int64_t now_ns) override { state_sent_ns_ = now_ns; }

  // A hold at the very end has its cause: the simulator's streams stop before its clock
  // says finished.
  void close_gaps() override {
    const std::int64_t end_ns = runtime::WallClock().now_ns();
    for (runtime::GapStats& g : gaps_) g.close(end_ns);
    for (auto& g : peer_gaps_) g.close(end_ns);
  }
  // The longest silence of each input, and how many silences passed its time-out: a hold
  // without one had no cause on the wire (docs/failsafe.md).
  void gaps_json(nlohmann::json& j) const override {
    auto gaps = [](const runtime::GapStats& g) {
      return nlohmann::json{{"max_s", g.max_gap_s()}, {"over_timeout", g.over_bound()}};
    };
    j["input_gaps"] = {{"setpoint", gaps(gaps_[at(InputStream::kSetpoint)])},
                       {"pose", gaps(gaps_[at(InputStream::kPose)])},
                       {"onboard", gaps(gaps_[at(InputStream::kOnboard)])}};
    nlohmann::json peers = nlohmann::json::object();
    for (int i = 0; i < agents_; ++i) {
      if (i != self_) peers[std::to_string(i + 1)] = gaps(peer_gaps_[static_cast<std::size_t>(i)]);
    }
    j["input_gaps"]["peers"] = peers;
  }

 private:
  // [s] how old, at the cycle's instant, an input received (settled) at `since_ns` is.
  double age_at_cycle_s(std::int64_t since_ns) const {
    return 1e-9 * static_cast<double>(at_ns_ - since_ns);
  }

  const double setpoint_timeout_s_, mocap_timeout_s_, peer_timeout_s_;
  const std::int64_t peer_timeout_ns_;
  const double max_dt_s_;  // the estimator clock's longest step: four control periods
  const int agents_;
  const int self_;
  // Each stream's receipts as of its fastest delivery, by InputStream.
  std::array<ArrivalClock, 3> arrival_{};
  ArrivalClock standby_arrival_;  // the standby planner's setpoints
  std::array<std::int64_t, 3> settled_ns_{};
  std::array<ArrivalClock, kMaxAgents> peer_arrival_{};
  std::array<std::int64_t, kMaxAgents> peer_settled_ns_{};
  std::int64_t at_ns_{0};  // the instant this cycle's inputs are carried to
  EstimatorClock estimator_clock_;
  const std::int64_t state_period_ns_{
      static_cast<std::int64_t>(dds::kAgentStateTopic.info.period_s * 1e9)};
  std::int64_t state_sent_ns_{0};
  // Each input's longest silence and how often it passed its time-out, by InputStream.
  std::array<runtime::GapStats, 3> gaps_;
  std::array<runtime::GapStats, kMaxAgents> peer_gaps_{};
};

}  // namespace

std::unique_ptr<InputTiming> make_input_timing(const config::RunLayout& layout,
                                               const FailsafeParams& fp, int agents, int self_index,
                                               double control_rate_hz) {
  if (layout.lockstep()) return std::make_unique<ExactInputs>(fp, agents, self_index);
  return std::make_unique<AgedInputs>(fp, agents, self_index, control_rate_hz);
}

}  // namespace coflow::agent
