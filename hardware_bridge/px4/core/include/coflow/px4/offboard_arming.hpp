#pragma once
// The bridge's offboard and arming state machine (pure; time comes in).
//
// Rules (docs/hardware.md):
//  - OffboardControlMode is streamed (proof of life) whenever coflow's agent commands are
//    fresh; when they stop, the stream stops and PX4's own offboard-loss failsafe
//    (COM_OF_LOSS_T, COM_OBL_RC_ACT) takes over.
//  - Control setpoints go out only while PX4 is armed in OFFBOARD: in any other mode PX4's
//    own controllers publish the same uORB topics and must not be fought.
//  - The switch to offboard and arming are sent ONLY on an operator's arm request (coflow's
//    Mission topic), never by the bridge itself; an arm request is refused (and the reason
//    reported) unless PX4's status and odometry are fresh, its pre-flight checks pass, no
//    failsafe is active, PX4 has a reader of the mode's setpoints, coflow's commands are fresh
//    and healthy, and the proof-of-life stream has run for offboard_warmup_s (PX4 wants more
//    than 1 s). A request older than
//    request_max_age_s is ignored (a transient-local replay of yesterday's "arm").
//  - Sequence: DO_SET_MODE offboard until PX4 reports OFFBOARD, then ARM until armed, each
//    re-sent every resend_period_s for at most attempt_timeout_s; stale odometry or commands
//    abort the attempt.
//  - Disarm only when landed: after a landing intent (operator land request, or the agent
//    reporting HEALTH_LANDING) the bridge disarms once the land detector says landed; an
//    operator disarm request in the air is refused.

#include <array>
#include <cstdint>

#include "coflow/px4/px4_types.hpp"
#include "coflow/px4/status.hpp"

namespace coflow::px4 {

enum class OperatorCommand : std::uint8_t { kNone, kArm, kDisarm, kLand };

// The newest operator request seen (coflow's Mission topic, mapped by the node: sequence =
// Mission.sequence_number, issued_ns = Mission.sample_time_ns). A request acts once: the same
// sequence number seen again is the same request.
struct OperatorRequest {
  bool valid{false};          // a request has been seen
  std::uint32_t sequence{0};  // changes with every new command
  OperatorCommand command{OperatorCommand::kNone};
  std::int64_t issued_ns{0};  // [ns; run clock] when the operator issued it
};

struct ArmingParams {
  double status_timeout_s{2.0};    // [s] VehicleStatus older than this: PX4 unknown
  double odometry_timeout_s{0.1};  // [s] valid odometry older than this: stale
  double command_timeout_s{0.1};   // [s] coflow agent command older than this: stale
  double offboard_warmup_s{1.5};   // [s] proof of life before asking for offboard (PX4: > 1 s)
  double resend_period_s{0.25};    // [s] a VehicleCommand is re-sent this often ...
  double attempt_timeout_s{3.0};   // [s] ... until PX4 follows, or the attempt fails
  double request_max_age_s{2.0};   // [s] older operator requests are ignored
};

struct ArmingInputs {
  std::int64_t now_ns{0};        // [ns; run clock]
  bool status_seen{false};       // a valid VehicleStatus has arrived
  Px4Status status{};            // the newest valid one
  std::int64_t status_rx_ns{0};  // [ns] when it arrived
  bool odometry_seen{false};
  std::int64_t odometry_rx_ns{0};  // [ns] arrival of the newest VALID odometry
  bool command_seen{false};
  std::int64_t command_rx_ns{0};           // [ns] arrival of the newest valid agent command
  std::uint8_t agent_health{health::kOk};  // that command's HEALTH_*
  OperatorRequest request{};
  bool landed{false};  // LandDetector
  // PX4 has a reader of every setpoint topic of the mode (its uXRCE-DDS client creates one per
  // entry of its dds_topics.yaml: stock 1.14 has none for thrust and torque). Armed without
  // one, PX4 would sit in OFFBOARD with nothing to fly.
  bool px4_reads_setpoints{true};
};

enum class ArmingPhase : std::uint8_t {
  kNoPx4,  // no fresh VehicleStatus
  kDisarmed,
  kSwitchingToOffboard,  // operator asked to arm: DO_SET_MODE offboard sent
  kArming,               // PX4 in OFFBOARD: ARM sent
  kFlying,               // armed, OFFBOARD: coflow's setpoints go out
  kPx4Flying,            // armed, another mode (failsafe, pilot): setpoints withheld
  kDisarming,            // landed: DISARM sent
};
const char* to_string(ArmingPhase p);

enum class Px4Request : std::uint8_t { kNone, kSetOffboard, kArm, kDisarm };

enum class Refusal : std::uint8_t {
  kNone,
  kRequestTooOld,
  kBusy,  // an attempt is already running
  kPx4StatusStale,
  kAlreadyArmed,
  kNotArmed,
  kPreflightChecksFail,
  kPx4Failsafe,
  kOdometryStale,
  kAgentCommandStale,
  kAgentNotOk,
  kStreamTooShort,
  kPx4ReadsNoSetpoints,
  kNotLanded,
  kPx4DidNotSwitch,  // PX4 did not enter (or left) OFFBOARD in time
  kPx4DidNotArm,
  kPx4DidNotDisarm,
};
const char* to_string(Refusal r);

// Bits of ArmingOutput::faults.
namespace fault {
constexpr std::uint32_t kPx4StatusStale = 1U << 0;
constexpr std::uint32_t kOdometryStale = 1U << 1;
constexpr std::uint32_t kAgentCommandStale = 1U << 2;
constexpr std::uint32_t kPx4Failsafe = 1U << 3;
constexpr std::uint32_t kPx4InControl = 1U << 4;
}  // namespace fault

// What the bridge answers the operator about a request (coflow/mission/reply): taken and
// under way, done as asked, or refused (at once, or when the attempt failed).
enum class ReplyOutcome : std::uint8_t { kAccepted, kDone, kRefused };

struct RequestReply {
  std::uint32_t sequence{0};  // the request's
  OperatorCommand command{OperatorCommand::kNone};
  ReplyOutcome outcome{ReplyOutcome::kAccepted};
  Refusal why{Refusal::kNone};  // kRefused: the reason
};

struct ArmingOutput {
  ArmingPhase phase{ArmingPhase::kNoPx4};
  bool stream_offboard_mode{false};     // publish OffboardControlMode this tick
  bool publish_setpoints{false};        // publish ActuatorMotors or thrust + torque this tick
  Px4Request send{Px4Request::kNone};   // publish this VehicleCommand this tick
  std::uint8_t health{health::kFault};  // coflow HEALTH_*
  std::uint32_t faults{0};              // fault::k* bits
  Refusal refusal{Refusal::kNone};      // set on the tick a request is refused or fails
  bool armed_event{false};              // PX4 became armed this tick (take the ground height)
  // Answers to the operator this tick (an attempt's end and a new request: at most two).
  std::array<RequestReply, 2> replies{};
  int reply_count{0};
  void reply(const RequestReply& r) {
    if (reply_count < static_cast<int>(replies.size()))
      replies[static_cast<std::size_t>(reply_count++)] = r;
  }
};

struct ArmingCounters {
  std::uint64_t requests_accepted{0};
  std::uint64_t requests_refused{0};
  std::uint64_t requests_too_old{0};
  std::uint64_t commands_sent{0};
  std::uint64_t attempts_failed{0};
};

class OffboardArming {
 public:
  explicit OffboardArming(const ArmingParams& p = {}) : p_(p) {}
  ArmingOutput step(const ArmingInputs& in);
  ArmingPhase phase() const { return phase_; }
  const ArmingCounters& counters() const { return counters_; }

 private:
  void follow_px4(const ArmingInputs& in, bool fresh_status, ArmingOutput& out);
  void handle_request(const ArmingInputs& in, bool fresh_status, bool fresh_odometry,
                      bool fresh_command, ArmingOutput& out);
  Refusal arm_refusal(const ArmingInputs& in, bool fresh_status, bool fresh_odometry,
                      bool fresh_command) const;
  void start(ArmingPhase phase, std::int64_t now_ns);
  void fail(Refusal why, ArmingPhase back_to, ArmingOutput& out);
  bool older_than(std::int64_t now_ns, std::int64_t then_ns, double seconds) const {
    return static_cast<double>(now_ns - then_ns) * 1e-9 > seconds;
  }

  ArmingParams p_;
  ArmingPhase phase_{ArmingPhase::kNoPx4};
  ArmingCounters counters_;
  bool have_sequence_{false};
  std::uint32_t last_sequence_{0};
  bool streaming_{false};
  std::int64_t stream_since_ns_{0};
  std::int64_t next_send_ns_{0};
  std::int64_t deadline_ns_{0};
  bool landing_intent_{false};
  // The operator's arm or disarm under way, answered when it ends.
  bool pending_{false};
  RequestReply pending_reply_{};
  void end_pending(ReplyOutcome outcome, Refusal why, ArmingOutput& out);
};

}  // namespace coflow::px4
