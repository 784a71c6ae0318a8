#pragma once
// The agent's failsafe supervisor: from the ages of its inputs (the leader's setpoint, its
// own motion-capture pose, its peers' states) it picks a flight mode and the centroid
// setpoint to fly in it. Pure: the process passes receipt times in its own clock (sim
// time in lockstep, CLOCK_MONOTONIC on the wall clock).
//
// Modes, in order of severity (the values are the IDL's HEALTH_* codes):
//   nominal  follow the leader's setpoint;
//   hold     a fault: report it, and brake to rest on our own from the last setpoint the
//            whole team had (the lowest setpoint step among ours and the peers' last
//            reports, as of its receipt), so that every agent brakes along one trajectory
//            whoever noticed what first: a peer cut off from the team brakes from that same
//            setpoint, since it heard no newer one than it reported. The leader, holding too,
//            moves its setpoint to where the team stopped (planner_node.cpp). Back to
//            nominal once every input has been fresh for resume_after_s and the leader's
//            setpoint is within resume_max_jump_m of where we stopped. (Before the team
//            first flew, a hold follows the leader's setpoint at the start.)
//   land     the pose stream stayed stale for land_after_s, a peer is landing (the
//            payload is shared rigidly, so one lands, all land) or has been silent for
//            land_after_s (cut off, it is landing on its own failsafe: its poses come
//            over the same link), or a person asked for it (mission LAND or ABORT):
//            descend to land_altitude_m. Latched.
// Peers' holds are not copied (the leader coordinates them; copying would make two
// agents hold each other forever); peers' landings are.

#include <array>
#include <cstdint>

#include "coflow/agent/agent_core.hpp"

namespace coflow::agent {

enum class FlightMode : std::uint8_t { kNominal = 0, kHold = 1, kLand = 2 };
const char* to_string(FlightMode m);

enum FaultBit : std::uint32_t {
  kFaultSetpoint = 1u << 0,      // no setpoint from the leader for setpoint_timeout_s
  kFaultMocap = 1u << 1,         // own pose stale or tracking lost
  kFaultPeer = 1u << 2,          // no state from a peer for peer_timeout_s
  kFaultPeerLanding = 1u << 3,   // a peer reports landing
  kFaultSetpointJump = 1u << 4,  // the returning setpoint is far from where we held
  kFaultOperator = 1u << 5,      // a person asked the team to hold (mission HOLD)
  kFaultHardware = 1u << 6,      // the onboard hardware is not fit to follow (OnboardState
                                 // health not OK: PX4 flying itself or failing safe, a servo
                                 // not answering, the flight-controller bridge silent)
};
// "setpoint,peer" style list of the set bits ("none" when 0).
const char* fault_names(std::uint32_t faults, char* buf, std::size_t size);

struct FailsafeParams {
  // Silence before a hold: 10 periods of each 100 Hz stream. On a lossy link (Wi-Fi: 1-5 %
  // of packets lost, 5-50 ms of jitter) ten in a row go missing about once in 10^13 at 5 %
  // loss and once in 10^7 at 20 %, so that a hold means an input has really gone
  // (docs/failsafe.md, docs/deployment.md "Wi-Fi").
  double setpoint_timeout_s{0.1};  // [s] the leader's setpoint
  double mocap_timeout_s{0.1};     // [s] the own motion-capture pose
  double peer_timeout_s{0.1};      // [s] each peer's agent state (the planner holds the team
                                   //     for an agent silent as long: planner_node.cpp)
  double land_after_s{2.0};        // [s] pose stale, or a peer silent, this long -> land
  double resume_after_s{0.2};      // [s] every input fresh this long -> nominal again
  double resume_blend_s{0.5};      // [s] after a hold, the leader's setpoint is taken up over
                                   //     this long from where we stopped
  double resume_max_jump_m{0.05};  // [m] a returning setpoint farther than this from the
                                   //     self-braked hold point is not followed
  double brake_decel_mps2{1.0};    // [m/s^2] self-braking deceleration
  double land_speed_mps{0.3};      // [m/s] descent speed
  double land_accel_mps2{0.5};     // [m/s^2] of the descent's start and end
  double land_altitude_m{0.0};     // [m] centroid altitude where the descent ends
  bool monitor_mocap{true};        // false: no pose stream to watch (lockstep)
  // Wall clock: the setpoint is flown carried to now, and the agents notice a silent leader
  // at different cycles. Each then brakes along one trajectory, from the last setpoint as
  // of its receipt, so that they agree whenever each noticed (a team whose agents braked
  // from the cycle each noticed in, 45 ms apart, squeezed its bar with 5.4 N). false
  // (lockstep, setpoints flown as they came): from the cycle the last one was flown in.
  bool brake_from_receipt{false};
};

// Returns nullptr when usable, else the name of the first bad field.
const char* validate(const FailsafeParams& p);

struct FailsafeInputs {
  FailsafeInputs() {
    peer_heard_ns.fill(-1);
    peer_mode.fill(FlightMode::kNominal);
    peer_setpoint_step.fill(-1);
  }
  std::int64_t now_ns{0};
  // The instant the setpoint flown this cycle is of (-1: now_ns): the wall-clock agent
  // carries the leader's setpoint to its onboard state's instant, a few ms before now, and
  // a braking setpoint must be of that same instant, or it steps by its speed times the
  // difference when the hold begins (up to 15 mm at 0.8 m/s).
  std::int64_t at_ns{-1};
  std::int64_t setpoint_heard_ns{-1};  // receipt of the newest setpoint; -1: never
  // The instant it stands for when braking from it: its receipt as of the stream's fastest
  // delivery (wall: ArrivalClock), so that agents whose copies came with different delays
  // brake from one instant (-1: the raw receipt). Freshness is the raw receipt's.
  std::int64_t setpoint_settled_ns{-1};
  CentroidSetpoint setpoint;        // the newest setpoint (used when heard)
  std::int64_t mocap_heard_ns{-1};  // receipt of the newest valid own pose; -1: never
  std::array<std::int64_t, kMaxAgents> peer_heard_ns{};  // by agent index; -1: never
  std::array<FlightMode, kMaxAgents> peer_mode{};        // as the peer last reported it
  bool operator_hold{false};                             // mission HOLD in force (until GO)
  bool operator_land{false};                             // mission LAND or ABORT received
  std::uint8_t onboard_health{0};                        // HEALTH_* of the onboard hardware (0: OK)
  std::int64_t setpoint_step{-1};                        // the leader's step of `setpoint`
  std::int64_t own_reported_step{-1};  // the setpoint step of our last AgentState (-1: none)
  // By agent index: the setpoint step each peer last reported flying (or braking from); -1
  // unknown (never heard, or lockstep, where every agent flies the same one).
  std::array<std::int64_t, kMaxAgents> peer_setpoint_step{};
};

struct FailsafeOutput {
  FlightMode mode{FlightMode::kHold};
  std::uint32_t faults{0};    // FaultBit, this cycle
  bool changed{false};        // the mode changed this cycle
  bool have_setpoint{false};  // false: nothing to fly yet (no setpoint ever)
  bool self_braking{false};   // flying our own braking setpoint, not the leader's
  bool landed{false};         // the descent reached land_altitude_m
  // Why it lands, kept from the cycle it began (the faults go on changing: once one agent
  // lands, every peer sees kFaultPeerLanding): a person's LAND or ABORT, or the faults then.
  bool land_by_operator{false};
  std::uint32_t land_faults{0};
  CentroidSetpoint setpoint;       // what to fly
  std::int64_t setpoint_step{-1};  // the leader's step flown, or braked from (AgentState's)
};

// The position the controller flies from: the motion-capture pose while it is fresh
// (heard within mocap_timeout_s; `pose_m` null when there is none, as in lockstep, where
// the onboard state of tick k is the position), else the onboard estimate, which stands
// in only while the failsafe holds or lands. Returns whether the pose was used.
// The pose says where the body was at its exposure, `pose_age_s` before now: it is carried
// forward to now by the onboard velocity (at most `max_carry_s` of it: pose_carry_s).
// Uncompensated, the
// 5-15 ms of a 100 Hz stream with 5 ms latency are 4-12 mm at 0.8 m/s, and the agents
// holding one stiff grasp fight over the difference (docs/results.md, "Wall clock").
bool choose_position(const Eigen::Vector3d* pose_m, double pose_age_s,
                     const Eigen::Vector3d& velocity_mps, std::int64_t pose_heard_ns,
                     std::int64_t now_ns, double mocap_timeout_s, double max_carry_s,
                     Eigen::Vector3d& position_m);

class Failsafe {
 public:
  Failsafe(const FailsafeParams& params, int agents, int self_index);
  const FailsafeOutput& step(const FailsafeInputs& in, double dt_s);
  // An agent started again in flight (restart: on-failure) rejoins a team that has flown: it
  // holds where its aircraft is (`centroid` at rest: the payload centroid its own state
  // implies, AgentCore::centroid_of), not at the leader's setpoint, and resumes as after any
  // hold: inputs fresh for resume_after_s and the leader's setpoint (moved to where the team
  // stopped) within resume_max_jump_m of it. Call before the first step.
  void rejoin(const CentroidSetpoint& centroid, std::int64_t now_ns);
  const FailsafeOutput& output() const { return out_; }
  const FailsafeParams& params() const { return p_; }

 private:
  std::uint32_t detect(const FailsafeInputs& in);
  void brake(std::int64_t now_ns);
  void start_braking(const FailsafeInputs& in);
  void remember_flown(const FailsafeInputs& in);
  static std::int64_t origin_ns(const FailsafeInputs& in);
  void ease_resume(std::int64_t now_ns, CentroidSetpoint& sp);
  void descend(double dt_s);

  FailsafeParams p_;
  int agents_;
  int self_;
  FailsafeOutput out_;
  bool ever_nominal_{false};
  std::int64_t clear_since_ns_{-1};        // first fault-free cycle while holding
  std::int64_t mocap_stale_since_ns_{-1};  // first cycle of the current pose outage
  // Per peer: since when it has been silent (its last sample, or the first cycle it was
  // missed if it never came); -1 while it is heard.
  std::array<std::int64_t, kMaxAgents> peer_missed_since_ns_{};
  bool peer_gone_{false};            // a peer silent for land_after_s this cycle
  CentroidSetpoint hold_;            // self-braked setpoint
  CentroidSetpoint brake_start_;     // the setpoint braked from
  std::int64_t brake_start_ns_{-1};  // the instant it stands for
  std::int64_t flown_heard_ns_{-1};  // receipt of the setpoint flown last
  std::int64_t flown_cycle_ns_{-1};  // the cycle it was flown in
  Eigen::Vector3d resume_offset_m_{Eigen::Vector3d::Zero()};  // where we stopped - the leader
  std::int64_t resume_start_ns_{-1};  // the first nominal cycle after a hold (-1: none)
  // The setpoints flown lately, one per step (a ring: 0.64 s at 100 Hz), from which a hold
  // brakes from the team's last common one.
  struct Flown {
    std::int64_t step{-1};
    CentroidSetpoint setpoint;
    std::int64_t heard_ns{-1};
    std::int64_t cycle_ns{-1};
  };
  static constexpr std::size_t kFlownHistory = 64;
  std::array<Flown, kFlownHistory> flown_{};
  std::size_t flown_next_{0};
  double land_z_m_{0.0};
  double land_vz_mps_{0.0};
};

}  // namespace coflow::agent
