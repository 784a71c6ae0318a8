#include "coflow/px4/offboard_arming.hpp"

namespace coflow::px4 {

const char* to_string(ArmingPhase p) {
  switch (p) {
    case ArmingPhase::kNoPx4:
      return "no_px4";
    case ArmingPhase::kDisarmed:
      return "disarmed";
    case ArmingPhase::kSwitchingToOffboard:
      return "switching_to_offboard";
    case ArmingPhase::kArming:
      return "arming";
    case ArmingPhase::kFlying:
      return "flying";
    case ArmingPhase::kPx4Flying:
      return "px4_flying";
    case ArmingPhase::kDisarming:
      return "disarming";
  }
  return "?";
}

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::kNone:
      return "none";
    case Refusal::kRequestTooOld:
      return "operator request too old";
    case Refusal::kBusy:
      return "an arming or disarming attempt is running";
    case Refusal::kPx4StatusStale:
      return "no fresh VehicleStatus from PX4";
    case Refusal::kAlreadyArmed:
      return "already armed";
    case Refusal::kNotArmed:
      return "not armed";
    case Refusal::kPreflightChecksFail:
      return "PX4 pre-flight checks fail";
    case Refusal::kPx4Failsafe:
      return "PX4 failsafe active";
    case Refusal::kOdometryStale:
      return "odometry stale or invalid";
    case Refusal::kAgentCommandStale:
      return "no fresh coflow agent command";
    case Refusal::kAgentNotOk:
      return "coflow agent health not OK";
    case Refusal::kStreamTooShort:
      return "offboard proof of life not yet long enough";
    case Refusal::kPx4ReadsNoSetpoints:
      return "PX4 reads none of the mode's setpoints (not in its dds_topics.yaml)";
    case Refusal::kNotLanded:
      return "not landed";
    case Refusal::kPx4DidNotSwitch:
      return "PX4 did not enter or left offboard";
    case Refusal::kPx4DidNotArm:
      return "PX4 did not arm";
    case Refusal::kPx4DidNotDisarm:
      return "PX4 did not disarm";
  }
  return "?";
}

void OffboardArming::start(ArmingPhase phase, std::int64_t now_ns) {
  phase_ = phase;
  next_send_ns_ = now_ns;
  deadline_ns_ = now_ns + static_cast<std::int64_t>(p_.attempt_timeout_s * 1e9);
}

void OffboardArming::fail(Refusal why, ArmingPhase back_to, ArmingOutput& out) {
  out.refusal = why;
  ++counters_.attempts_failed;
  phase_ = back_to;
  end_pending(ReplyOutcome::kRefused, why, out);
}

void OffboardArming::end_pending(ReplyOutcome outcome, Refusal why, ArmingOutput& out) {
  if (!pending_) return;
  pending_ = false;
  RequestReply r = pending_reply_;
  r.outcome = outcome;
  r.why = why;
  out.reply(r);
}

void OffboardArming::follow_px4(const ArmingInputs& in, bool fresh_status, ArmingOutput& out) {
  const bool attempt =
      phase_ == ArmingPhase::kSwitchingToOffboard || phase_ == ArmingPhase::kArming;
  if (!fresh_status) {
    // An attempt without PX4's answers cannot go on; in the air the last state is kept (the
    // vehicle does not stop because a status sample is late), and health reports it.
    if (attempt) fail(Refusal::kPx4StatusStale, ArmingPhase::kNoPx4, out);
    if (phase_ == ArmingPhase::kDisarmed) phase_ = ArmingPhase::kNoPx4;
    return;
  }
  const bool armed = in.status.armed();
  const bool offboard = in.status.nav_state == nav::kOffboard;
  const ArmingPhase flying = offboard ? ArmingPhase::kFlying : ArmingPhase::kPx4Flying;
  const bool past_deadline = in.now_ns > deadline_ns_;
  switch (phase_) {
    case ArmingPhase::kNoPx4:
    case ArmingPhase::kDisarmed:
      // Armed by someone else (a pilot's switch): follow, never command.
      phase_ = armed ? flying : ArmingPhase::kDisarmed;
      out.armed_event = armed;
      break;
    case ArmingPhase::kSwitchingToOffboard:
      if (armed) {
        phase_ = flying;
        out.armed_event = true;
        end_pending(ReplyOutcome::kDone, Refusal::kNone, out);
      } else if (offboard) {
        start(ArmingPhase::kArming, in.now_ns);
      } else if (past_deadline) {
        fail(Refusal::kPx4DidNotSwitch, ArmingPhase::kDisarmed, out);
      }
      break;
    case ArmingPhase::kArming:
      if (armed) {
        phase_ = flying;
        out.armed_event = true;
        end_pending(ReplyOutcome::kDone, Refusal::kNone, out);
      } else if (!offboard) {
        fail(Refusal::kPx4DidNotSwitch, ArmingPhase::kDisarmed, out);
      } else if (past_deadline) {
        fail(Refusal::kPx4DidNotArm, ArmingPhase::kDisarmed, out);
      }
      break;
    case ArmingPhase::kFlying:
    case ArmingPhase::kPx4Flying:
      phase_ = armed ? flying : ArmingPhase::kDisarmed;
      // Disarmed by PX4 itself while the operator's disarm waited for the landing.
      if (!armed) end_pending(ReplyOutcome::kDone, Refusal::kNone, out);
      break;
    case ArmingPhase::kDisarming:
      if (!armed) {
        phase_ = ArmingPhase::kDisarmed;
        end_pending(ReplyOutcome::kDone, Refusal::kNone, out);
      } else if (past_deadline) {
        fail(Refusal::kPx4DidNotDisarm, flying, out);
      }
      break;
  }
  if (phase_ == ArmingPhase::kDisarmed) landing_intent_ = false;
}

Refusal OffboardArming::arm_refusal(const ArmingInputs& in, bool fresh_status, bool fresh_odometry,
                                    bool fresh_command) const {
  if (!fresh_status) return Refusal::kPx4StatusStale;
  if (phase_ == ArmingPhase::kSwitchingToOffboard || phase_ == ArmingPhase::kArming ||
      phase_ == ArmingPhase::kDisarming)
    return Refusal::kBusy;
  if (phase_ != ArmingPhase::kDisarmed || in.status.armed()) return Refusal::kAlreadyArmed;
  if (in.status.arming == ArmingState::kError || !in.status.pre_flight_checks_pass)
    return Refusal::kPreflightChecksFail;
  if (in.status.failsafe) return Refusal::kPx4Failsafe;
  if (!in.px4_reads_setpoints) return Refusal::kPx4ReadsNoSetpoints;
  if (!fresh_odometry) return Refusal::kOdometryStale;
  if (!fresh_command) return Refusal::kAgentCommandStale;
  if (in.agent_health != health::kOk) return Refusal::kAgentNotOk;
  if (!streaming_ ||
      static_cast<double>(in.now_ns - stream_since_ns_) * 1e-9 < p_.offboard_warmup_s)
    return Refusal::kStreamTooShort;
  return Refusal::kNone;
}

void OffboardArming::handle_request(const ArmingInputs& in, bool fresh_status, bool fresh_odometry,
                                    bool fresh_command, ArmingOutput& out) {
  const OperatorRequest& r = in.request;
  if (!r.valid || (have_sequence_ && r.sequence == last_sequence_)) return;
  have_sequence_ = true;
  last_sequence_ = r.sequence;
  if (r.command == OperatorCommand::kNone) return;
  const double age_s = static_cast<double>(in.now_ns - r.issued_ns) * 1e-9;
  RequestReply reply{r.sequence, r.command, ReplyOutcome::kAccepted, Refusal::kNone};
  if (age_s > p_.request_max_age_s || age_s < -p_.request_max_age_s) {
    out.refusal = Refusal::kRequestTooOld;
    ++counters_.requests_too_old;
    reply.outcome = ReplyOutcome::kRefused;
    reply.why = Refusal::kRequestTooOld;
    out.reply(reply);
    return;
  }
  Refusal why = Refusal::kNone;
  switch (r.command) {
    case OperatorCommand::kArm:
      why = arm_refusal(in, fresh_status, fresh_odometry, fresh_command);
      if (why == Refusal::kNone) {
        landing_intent_ = false;
        start(ArmingPhase::kSwitchingToOffboard, in.now_ns);
      }
      break;
    case OperatorCommand::kLand:
      landing_intent_ = true;
      break;
    case OperatorCommand::kDisarm:
      if (phase_ == ArmingPhase::kSwitchingToOffboard || phase_ == ArmingPhase::kArming) {
        phase_ = ArmingPhase::kDisarmed;  // cancel: nothing was armed yet
        end_pending(ReplyOutcome::kRefused, Refusal::kNotArmed, out);  // the arm's end
        reply.outcome = ReplyOutcome::kDone;
      } else if (phase_ == ArmingPhase::kFlying || phase_ == ArmingPhase::kPx4Flying) {
        if (in.landed) {
          start(ArmingPhase::kDisarming, in.now_ns);
        } else {
          why = Refusal::kNotLanded;
        }
      } else if (phase_ != ArmingPhase::kDisarming) {
        why = Refusal::kNotArmed;
      }
      break;
    case OperatorCommand::kNone:
      break;
  }
  if (why == Refusal::kNone) {
    ++counters_.requests_accepted;
    if (reply.outcome == ReplyOutcome::kAccepted && r.command != OperatorCommand::kLand &&
        (phase_ == ArmingPhase::kSwitchingToOffboard || phase_ == ArmingPhase::kDisarming)) {
      pending_ = true;  // answered again when PX4 has followed, or not
      pending_reply_ = reply;
    }
  } else {
    out.refusal = why;
    ++counters_.requests_refused;
    reply.outcome = ReplyOutcome::kRefused;
    reply.why = why;
  }
  out.reply(reply);
}

ArmingOutput OffboardArming::step(const ArmingInputs& in) {
  ArmingOutput out;
  const bool fresh_status =
      in.status_seen && !older_than(in.now_ns, in.status_rx_ns, p_.status_timeout_s);
  const bool fresh_odometry =
      in.odometry_seen && !older_than(in.now_ns, in.odometry_rx_ns, p_.odometry_timeout_s);
  const bool fresh_command =
      in.command_seen && !older_than(in.now_ns, in.command_rx_ns, p_.command_timeout_s);

  // Proof of life follows coflow's command stream: if the agent stops, so does the stream,
  // and PX4's offboard-loss failsafe acts.
  if (fresh_command && !streaming_) stream_since_ns_ = in.now_ns;
  streaming_ = fresh_command;
  out.stream_offboard_mode = streaming_;

  follow_px4(in, fresh_status, out);
  // Never go on arming with a stale estimate or without commands to fly.
  if ((phase_ == ArmingPhase::kSwitchingToOffboard || phase_ == ArmingPhase::kArming) &&
      (!fresh_odometry || !fresh_command)) {
    fail(fresh_odometry ? Refusal::kAgentCommandStale : Refusal::kOdometryStale,
         ArmingPhase::kDisarmed, out);
  }
  handle_request(in, fresh_status, fresh_odometry, fresh_command, out);

  if (in.agent_health == health::kLanding && fresh_command) landing_intent_ = true;
  if (phase_ == ArmingPhase::kFlying && landing_intent_ && in.landed) {
    start(ArmingPhase::kDisarming, in.now_ns);
  }

  const Px4Request pending = phase_ == ArmingPhase::kSwitchingToOffboard ? Px4Request::kSetOffboard
                             : phase_ == ArmingPhase::kArming            ? Px4Request::kArm
                             : phase_ == ArmingPhase::kDisarming         ? Px4Request::kDisarm
                                                                         : Px4Request::kNone;
  if (pending != Px4Request::kNone && in.now_ns >= next_send_ns_) {
    out.send = pending;
    next_send_ns_ = in.now_ns + static_cast<std::int64_t>(p_.resend_period_s * 1e9);
    ++counters_.commands_sent;
  }

  const bool offboard_now = fresh_status && in.status.nav_state == nav::kOffboard;
  out.publish_setpoints = fresh_command && (phase_ == ArmingPhase::kFlying ||
                                            (phase_ == ArmingPhase::kDisarming && offboard_now));

  if (!fresh_status) out.faults |= fault::kPx4StatusStale;
  if (!fresh_odometry) out.faults |= fault::kOdometryStale;
  if (!fresh_command) out.faults |= fault::kAgentCommandStale;
  if (fresh_status && in.status.failsafe) out.faults |= fault::kPx4Failsafe;
  switch (phase_) {
    case ArmingPhase::kNoPx4:
      out.health = health::kFault;
      break;
    case ArmingPhase::kPx4Flying:
      out.faults |= fault::kPx4InControl;
      out.health = fresh_status ? health_when_px4_flies(in.status) : health::kFault;
      break;
    case ArmingPhase::kFlying:
      out.health = !fresh_status || !fresh_odometry ? health::kFault
                   : in.status.failsafe             ? health::kHold
                                                    : health::kOk;
      break;
    default:
      out.health = health::kOk;
      break;
  }
  out.phase = phase_;
  return out;
}

}  // namespace coflow::px4
