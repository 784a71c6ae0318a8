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
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/failsafe.hpp"
#include "coflow/agent/node/input_timing.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"
#include "coflow/node/ticks.hpp"

namespace coflow::agent {

// Which inputs the agent reads and where from, fixed when the process starts from the run
// layout (run_layout.hpp); how they are timed is its InputTiming (input_timing.hpp), so that
// the cycle itself never asks which clock or side it runs on.
struct InputPolicy {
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
  void take_peer(const msg::AgentState& m, std::int64_t now_ns);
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
  const std::unique_ptr<InputTiming> timing_;  // lockstep: exact inputs; wall: carried by age
  Failsafe failsafe_;
  AgentCore core_;
  const int arm_dof_;

  dds::Reader<decltype(dds::kSetpointTopic)> setpoint_r_;
  std::unique_ptr<dds::Reader<decltype(dds::kOnboardTopic)>>
      onboard_r_;  // none when onboard_from_clock
  std::unique_ptr<dds::Reader<decltype(dds::kMocapPoseTopic)>> mocap_r_;
  // Each peer's own topic; none when peers_from_clock.
  std::vector<std::unique_ptr<dds::Reader<const decltype(dds::kAgentStateTopic)>>> peers_r_;
  std::uint64_t peers_dropped_invalid() const;
  dds::Reader<decltype(dds::kMissionTopic)> mission_r_;
  dds::Writer<decltype(dds::kAgentStateTopic)> state_w_;
  dds::Writer<decltype(dds::kCommandTopic)> command_w_;

  msg::CentroidSetpoint sp_msg_;
  // The previous setpoint as of its settled receipt, and the jumps and planner changes seen.
  struct HeardSetpoint {
    CentroidSetpoint setpoint;
    std::int64_t settled_ns{0};
    std::uint8_t planner_id{0};
  };
  HeardSetpoint prev_sp_{};
  double setpoint_jump_max_m_{0.0};
  bool rejoined_{false};   // life > 1: Failsafe::rejoin done
  bool rejoining_{false};  // and holding at the team's centroid, until nominal
  std::int64_t rejoin_since_ns_{-1};
  static constexpr std::int64_t kRejoinWait_ns = 1'000'000'000;  // for the peers' targets
  std::uint64_t setpoint_source_changes_{0};
  void watch_setpoint(std::int64_t settled_ns);
  bool rejoin(const node::Tick& t);
  msg::OnboardState onboard_msg_;
  msg::MocapPose own_pose_;
  std::int64_t onboard_heard_ns_{0};
  bool have_sp_{false}, have_onboard_{false}, have_pose_{false}, new_pose_{false},
      new_onboard_{false};
  PeerSamples peers_;
  AgentInput in_;
  FailsafeInputs fin_;

  std::uint64_t dropped_other_ids_{0}, saturated_ticks_{0}, cycles_{0};
  std::uint64_t states_sent_{0};
  std::uint8_t last_state_health_{0};
  std::uint32_t logged_faults_{0};
  std::int64_t faults_logged_ns_;
  std::vector<double> pose_to_command_s_;
  nlohmann::json events_ = nlohmann::json::array();
};

}  // namespace coflow::agent
