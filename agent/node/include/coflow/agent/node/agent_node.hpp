#pragma once
// coflow_agent: formation with the peers, IK, control and mixing for one manipulator,
// under the failsafe supervisor, driven by the tick protocol (coflow/node/ticks.hpp).
//
// Lockstep: tick k is answered from exactly the inputs of tick k (the setpoint and the
// onboard state of k, each peer's state of k-1), whatever order DDS delivered them in;
// input ages are in sim time, so a fault is as repeatable as the rest.
// Wall clock: the agent's own period on CLOCK_MONOTONIC, phase-locked to its motion-
// capture pose: a new pose is acted on at once (the latency that matters on hardware),
// and the period runs from there. The simulator's clock only says when a run is over.
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/carry_forward.hpp"
#include "coflow/agent/failsafe.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"
#include "coflow/node/ticks.hpp"
#include "coflow/runtime/peer_buffer.hpp"
#include "coflow/runtime/stats.hpp"

namespace coflow::agent {

// What an agent keeps of a peer's state.
struct PeerSample {
  Eigen::Vector3d target_m{Eigen::Vector3d::Zero()};  // [m; world] its formation target x_k^d
  FlightMode mode{FlightMode::kNominal};              // as it reported it
  std::int64_t setpoint_step{-1};  // the leader's step it flies or brakes from (-1: lockstep)
};

// How the inputs of a cycle are read, fixed when the process starts from the run layout
// (run_layout.hpp), so that the cycle itself never asks which clock or side it runs on.
struct InputPolicy {
  bool exact_previous_step{true};  // peers: exactly their state of k-1 (lockstep) or the newest
  bool watch_mocap{false};  // a pose stream to read and watch (wall; lockstep flies the onboard)
  // Lockstep: the peers' answers to k-1 and (when the simulator is the onboard source) the
  // own onboard state come in the tick's sample: one sample a tick, not one per agent.
  bool peers_from_clock{true};
  bool onboard_from_clock{true};

  static InputPolicy of(const config::RunLayout& layout);
};

class AgentNode final : public node::TickSteps {
 public:
  explicit AgentNode(node::NodeContext& ctx);
  int run();

  void take_tick(const msg::Clock& tick) override;
  void take_inputs(std::int64_t now_ns) override;
  bool inputs_complete(const node::Tick& t) const override;
  std::string missing_inputs(const node::Tick& t) const override;
  bool answer(const node::Tick& t) override;
  // Wall clock: a cycle as soon as the onboard state (the flight controller's estimate) or
  // a pose is new, so that the command answers the newest state (docs/results.md, "Wall
  // clock": a timer's free phase against the estimator's decided the internal force).
  bool due_early() override { return new_onboard_; }
  void keep_alive() override;

 private:
  using ClockTopic = decltype(dds::kClockTopic);
  void take_peers(std::int64_t now_ns);
  void read_failsafe_inputs(const node::Tick& t);
  void log_faults(const FailsafeOutput& fs, const node::Tick& t);
  double core_dt_s(const node::Tick& t);
  void read_peer_targets(const node::Tick& t, const Eigen::Vector3d& centroid_velocity_mps);
  void publish(const ActuatorCommand& c, const FailsafeOutput& fs, const node::Tick& t,
               bool pose_used);
  nlohmann::json summary(const node::FollowStats& follow) const;

  node::NodeContext& ctx_;
  const int id_;
  const int n_;
  const InputPolicy policy_;
  const FailsafeParams fp_;
  Failsafe failsafe_;
  AgentCore core_;
  const int arm_dof_;

  dds::Reader<decltype(dds::kSetpointTopic)> setpoint_r_;
  std::unique_ptr<dds::Reader<decltype(dds::kOnboardTopic)>>
      onboard_r_;  // none when onboard_from_clock
  std::unique_ptr<dds::Reader<decltype(dds::kMocapPoseTopic)>> mocap_r_;
  std::unique_ptr<dds::Reader<decltype(dds::kAgentStateTopic)>>
      peers_r_;  // none when peers_from_clock
  dds::Reader<decltype(dds::kMissionTopic)> mission_r_;
  dds::Writer<decltype(dds::kAgentStateTopic)> state_w_;
  dds::Writer<decltype(dds::kCommandTopic)> command_w_;

  msg::CentroidSetpoint sp_msg_;
  msg::OnboardState onboard_msg_;
  msg::MocapPose own_pose_;
  std::int64_t onboard_heard_ns_{0};
  bool have_sp_{false}, have_onboard_{false}, have_pose_{false}, new_pose_{false},
      new_onboard_{false};
  EstimatorClock estimator_clock_;  // wall: the interval each cycle steps the core by
  // Wall: each stream's receipts as of its fastest delivery (ArrivalClock), from which
  // inputs are carried. Whether an input is fresh is always its raw receipt's (above, and
  // the peer buffer's): a sender's stamps never decide a failsafe.
  std::int64_t settle(ArrivalClock& c, std::uint64_t stamp_ns, std::int64_t heard_ns);
  ArrivalClock onboard_arrival_, setpoint_arrival_, pose_arrival_;
  std::array<ArrivalClock, kMaxAgents> peer_arrival_{};
  std::int64_t onboard_settled_ns_{0}, setpoint_settled_ns_{0}, pose_settled_ns_{0};
  std::array<std::int64_t, kMaxAgents> peer_settled_ns_{};
  std::int64_t at_ns_{0};  // the instant this cycle's inputs are carried to
  // [s] how old, at that instant, an input received (settled) at `since_ns` is.
  double age_at_cycle_s(std::int64_t since_ns) const {
    return 1e-9 * static_cast<double>(at_ns_ - since_ns);
  }
  runtime::PeerBuffer<PeerSample, kMaxAgents> peers_;
  AgentInput in_;
  FailsafeInputs fin_;

  std::uint64_t dropped_other_ids_{0}, saturated_ticks_{0}, cycles_{0};
  // Wall clock: the agent state goes out at its topic's period (peers carry it by its age),
  // not at every control cycle: it is most of what crosses the air for a team.
  const std::int64_t state_period_ns_{
      static_cast<std::int64_t>(dds::kAgentStateTopic.info.period_s * 1e9)};
  std::int64_t state_sent_ns_{0};
  std::uint64_t states_sent_{0};
  std::uint8_t last_state_health_{0};
  std::uint32_t logged_faults_{0};
  std::int64_t faults_logged_ns_;
  std::vector<double> pose_to_command_s_;
  // Wall clock: each input's longest silence and how often it passed its time-out.
  runtime::GapStats setpoint_gaps_, pose_gaps_, onboard_gaps_;
  std::array<runtime::GapStats, kMaxAgents> peer_gaps_{};
  nlohmann::json events_ = nlohmann::json::array();
};

}  // namespace coflow::agent
