#pragma once
// How the agent's inputs are timed, picked once in its constructor from the run layout
// (make_input_timing), so that its cycle calls the same steps on either clock and never
// asks which one it runs on (docs/layout.md, "How a process is shaped").
//
//   ExactInputs (lockstep): tick k is answered from exactly the inputs of tick k (the
//     setpoint and the onboard state of k, each peer's state of k-1); every age is the
//     tick's dt, nothing is carried by time, the state goes out every cycle.
//   AgedInputs (wall clock): each stream's receipts are settled to its fastest delivery
//     (ArrivalClock), every input is carried by its age to the cycle's instant, peers are
//     their newest fresh sample, a silent onboard state is a fault, the state goes out at
//     its topic's period, the core steps by the estimator's clock, and each input's gaps
//     are kept for the summary.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/failsafe.hpp"
#include "coflow/config/run_layout.hpp"
#include "coflow/node/ticks.hpp"
#include "coflow/runtime/peer_buffer.hpp"

namespace coflow::agent {

// What an agent keeps of a peer's state.
struct PeerSample {
  Eigen::Vector3d target_m{Eigen::Vector3d::Zero()};  // [m; world] its formation target x_k^d
  FlightMode mode{FlightMode::kNominal};              // as it reported it
  std::int64_t setpoint_step{-1};  // the leader's step it flies or brakes from (-1: lockstep)
};
using PeerSamples = runtime::PeerBuffer<PeerSample, kMaxAgents>;

// The agent's own input streams (the peers' are by index).
enum class InputStream : std::uint8_t { kSetpoint, kOnboard, kPose };

class InputTiming {
 public:
  virtual ~InputTiming() = default;

  // A sample of `stream` (stamped `stamp_ns` by its sender) received at `heard_ns`: returns
  // the instant it is carried from (its settled receipt; lockstep: as it came). Whether an
  // input is fresh stays its raw receipt's: a sender's stamps never decide a failsafe.
  virtual std::int64_t settle(InputStream stream, std::uint64_t stamp_ns,
                              std::int64_t heard_ns) = 0;
  // The same for the leader's setpoint from planner `source` (0 the primary, 1 the standby):
  // each planner's stamps are settled apart, its computer's clock being its own.
  virtual std::int64_t settle_setpoint(int source, std::uint64_t stamp_ns,
                                       std::int64_t heard_ns) = 0;
  // The same for peer `index`'s state, received by the peer reader.
  virtual void settle_peer(int index, std::uint64_t stamp_ns, std::int64_t heard_ns) = 0;
  // The settled receipt of the newest own pose.
  virtual std::int64_t pose_settled_ns() const = 0;

  // A cycle begins (`state_cycle`: on a new onboard state): returns the instant every input
  // is carried to, which at_ns() then returns.
  virtual std::int64_t begin_cycle(const node::Tick& t, bool state_cycle) = 0;
  virtual std::int64_t at_ns() const = 0;

  // The failsafe's view: whether the onboard state (received at `heard_ns`) has gone silent,
  // and each peer's receipt, mode and setpoint step.
  virtual bool onboard_silent(std::int64_t heard_ns, std::int64_t now_ns) const = 0;
  virtual void failsafe_peers(const PeerSamples& peers, const node::Tick& t,
                              FailsafeInputs& fin) const = 0;
  // Peer `index`'s formation target as of the cycle's instant, carried along
  // `centroid_velocity_mps`; false (and `target_m` untouched) when there is none to use.
  virtual bool peer_target(const PeerSamples& peers, int index, const node::Tick& t,
                           const FailsafeInputs& fin, const Eigen::Vector3d& centroid_velocity_mps,
                           Eigen::Vector3d& target_m) const = 0;

  // The onboard state and the leader's setpoint (received at `heard_ns`) as of the cycle's
  // instant.
  virtual void carry_state(ControlState& state) const = 0;
  virtual void carry_setpoint(CentroidSetpoint& setpoint, std::int64_t heard_ns) const = 0;
  // [s] the interval the core steps by, from the onboard state stamped `onboard_stamp_ns`
  // and received at `heard_ns`.
  virtual double core_dt_s(std::uint64_t onboard_stamp_ns, std::int64_t heard_ns,
                           const node::Tick& t) = 0;

  // Whether the agent state goes out this cycle (`changed`: its first, or its health or
  // setpoint step changed), and that it went out at `now_ns`.
  virtual bool state_due(std::int64_t now_ns, bool changed) const = 0;
  virtual void state_sent(std::int64_t now_ns) = 0;

  // Each input's silence until the run ended, and the gaps into the summary.
  virtual void close_gaps() = 0;
  virtual void gaps_json(nlohmann::json& j) const = 0;
};

// Lockstep: ExactInputs; wall clock: AgedInputs. `self_index`: this agent's (id - 1).
std::unique_ptr<InputTiming> make_input_timing(const config::RunLayout& layout,
                                               const FailsafeParams& fp, int agents, int self_index,
                                               double control_rate_hz);

}  // namespace coflow::agent
