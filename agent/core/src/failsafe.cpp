#include "coflow/agent/failsafe.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "coflow/agent/carry_forward.hpp"

namespace coflow::agent {

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
}  // namespace

const char* to_string(FlightMode m) {
  switch (m) {
    case FlightMode::kNominal:
      return "nominal";
    case FlightMode::kHold:
      return "hold";
    case FlightMode::kLand:
      return "land";
  }
  return "?";
}

const char* fault_names(std::uint32_t faults, char* buf, std::size_t size) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kFaultSetpoint, "setpoint"},
      {kFaultMocap, "mocap"},
      {kFaultPeer, "peer"},
      {kFaultPeerLanding, "peer_landing"},
      {kFaultSetpointJump, "setpoint_jump"},
      {kFaultOperator, "operator"},
      {kFaultHardware, "hardware"}};
  if (size == 0) return buf;
  buf[0] = '\0';
  for (const auto& [bit, name] : kNames) {
    if ((faults & bit) == 0) continue;
    if (buf[0] != '\0') std::strncat(buf, ",", size - std::strlen(buf) - 1);
    std::strncat(buf, name, size - std::strlen(buf) - 1);
  }
  if (buf[0] == '\0') std::strncat(buf, "none", size - 1);
  return buf;
}

const char* validate(const FailsafeParams& p) {
  if (!positive(p.setpoint_timeout_s)) return "setpoint_timeout_s";
  if (!positive(p.mocap_timeout_s)) return "mocap_timeout_s";
  if (!positive(p.peer_timeout_s)) return "peer_timeout_s";
  if (!positive(p.land_after_s)) return "land_after_s";
  if (!(std::isfinite(p.resume_after_s) && p.resume_after_s >= 0.0)) return "resume_after_s";
  if (!positive(p.resume_max_jump_m)) return "resume_max_jump_m";
  if (!(std::isfinite(p.resume_blend_s) && p.resume_blend_s >= 0.0)) return "resume_blend_s";
  if (!positive(p.brake_decel_mps2)) return "brake_decel_mps2";
  if (!positive(p.land_speed_mps)) return "land_speed_mps";
  if (!positive(p.land_accel_mps2)) return "land_accel_mps2";
  if (!std::isfinite(p.land_altitude_m)) return "land_altitude_m";
  return nullptr;
}

bool choose_position(const Eigen::Vector3d* pose_m, double pose_age_s,
                     const Eigen::Vector3d& velocity_mps, std::int64_t pose_heard_ns,
                     std::int64_t now_ns, double mocap_timeout_s, double max_carry_s,
                     Eigen::Vector3d& position_m) {
  const bool fresh = pose_m != nullptr &&
                     now_ns - pose_heard_ns <= static_cast<std::int64_t>(mocap_timeout_s * 1e9);
  if (!fresh) return false;
  position_m = carry_forward(*pose_m, velocity_mps, pose_age_s, max_carry_s);
  return true;
}

Failsafe::Failsafe(const FailsafeParams& params, int agents, int self_index)
    : p_(params), agents_(std::clamp(agents, 1, kMaxAgents)), self_(self_index) {
  peer_missed_since_ns_.fill(-1);
}

std::uint32_t Failsafe::detect(const FailsafeInputs& in) {
  auto stale = [&](std::int64_t heard_ns, double timeout_s) {
    return heard_ns < 0 || in.now_ns - heard_ns > to_ns(timeout_s);
  };
  std::uint32_t f = 0;
  if (stale(in.setpoint_heard_ns, p_.setpoint_timeout_s)) f |= kFaultSetpoint;
  if (p_.monitor_mocap && stale(in.mocap_heard_ns, p_.mocap_timeout_s)) f |= kFaultMocap;
  if (in.operator_hold) f |= kFaultOperator;
  if (in.onboard_health != 0) f |= kFaultHardware;
  peer_gone_ = false;
  for (int i = 0; i < agents_; ++i) {
    if (i == self_) continue;
    const auto idx = static_cast<std::size_t>(i);
    if (stale(in.peer_heard_ns[idx], p_.peer_timeout_s)) {
      f |= kFaultPeer;
      // Silent since its last sample (or, never heard, since we first missed it).
      const std::int64_t since = in.peer_heard_ns[idx] >= 0        ? in.peer_heard_ns[idx]
                                 : peer_missed_since_ns_[idx] >= 0 ? peer_missed_since_ns_[idx]
                                                                   : in.now_ns;
      if (peer_missed_since_ns_[idx] < 0) peer_missed_since_ns_[idx] = since;
      if (in.now_ns - since >= to_ns(p_.land_after_s)) peer_gone_ = true;
    } else {
      peer_missed_since_ns_[idx] = -1;
      if (in.peer_mode[idx] == FlightMode::kLand) f |= kFaultPeerLanding;
    }
  }
  // Only a leader that is back, and far from where we braked to, is a jump.
  if ((f & kFaultSetpoint) == 0 && out_.self_braking &&
      (in.setpoint.position_m - hold_.position_m).head<2>().norm() > p_.resume_max_jump_m) {
    f |= kFaultSetpointJump;
  }
  if ((f & kFaultMocap) != 0) {
    if (mocap_stale_since_ns_ < 0) mocap_stale_since_ns_ = in.now_ns;
  } else {
    mocap_stale_since_ns_ = -1;
  }
  return f;
}

void Failsafe::rejoin(const CentroidSetpoint& centroid, std::int64_t now_ns) {
  brake_start_ = centroid;
  brake_start_.velocity_mps.setZero();
  brake_start_.acceleration_mps2.setZero();
  brake_start_.jerk_mps3.setZero();
  brake_start_ns_ = now_ns;
  hold_ = brake_start_;
  ever_nominal_ = true;  // the team has flown: its holds brake on their own, its landings count
  out_.mode = FlightMode::kHold;
  out_.self_braking = true;
  out_.setpoint = hold_;
  out_.have_setpoint = true;
  out_.setpoint_step = -1;
}

void Failsafe::brake(std::int64_t now_ns) {
  // From brake_start_ at brake_start_ns_ to rest, in closed form: the same at every cycle
  // whenever it is evaluated. The speed falls as 1 - s(tau / T), s the smoothstep 3x^2 - 2x^3
  // (the leader's hold ramp too), over T = 1.5 v / brake_decel_mps2, so that the deceleration
  // rises from 0 to brake_decel_mps2 and back: a deceleration that stepped to its full value
  // at once threw the payload forward (2.5 N and 0.2 m/s over the team's speed, agent cut off
  // for 1 s). Wall clock: carried on at its velocity for setpoint_timeout_s first, which is
  // when an agent notices a silence of that setpoint (or of the peer that last reported it):
  // braking from the instant it came, one that noticed 100 ms later jumped 5 mm and 0.1 m/s
  // back onto the common trajectory; from there, a few tenths of a millimetre.
  Eigen::Vector3d v0 = brake_start_.velocity_mps;
  v0.z() = 0.0;
  const double speed = v0.norm();
  const double elapsed_s =
      1e-9 * static_cast<double>(std::max<std::int64_t>(0, now_ns - brake_start_ns_));
  const double coast_s = std::min(elapsed_s, p_.brake_from_receipt ? p_.setpoint_timeout_s : 0.0);
  hold_ = brake_start_;
  hold_.jerk_mps3.setZero();
  hold_.velocity_mps.setZero();
  hold_.acceleration_mps2.setZero();
  if (speed <= 0.0) return;
  const Eigen::Vector3d u = v0 / speed;
  const double ramp_s = 1.5 * speed / p_.brake_decel_mps2;
  const double x = std::min(1.0, (elapsed_s - coast_s) / ramp_s);
  // Distance: v (coast + tau - T (x^3 - x^4 / 2)); speed v (1 - 3x^2 + 2x^3); deceleration
  // v 6x (1 - x) / T.
  const double tau_s = x * ramp_s;
  const double travel_m = speed * (coast_s + tau_s - ramp_s * (x * x * x - 0.5 * x * x * x * x));
  hold_.position_m += travel_m * u;
  if (x < 1.0) {
    hold_.velocity_mps = speed * (1.0 - x * x * (3.0 - 2.0 * x)) * u;
    hold_.acceleration_mps2 = -speed * 6.0 * x * (1.0 - x) / ramp_s * u;
  }
}

// The first resume_blend_s after a hold: the leader's setpoint plus what is left of the
// offset from where we stopped, fading by a smoothstep (its rate goes into the velocity).
void Failsafe::ease_resume(std::int64_t now_ns, CentroidSetpoint& sp) {
  const double w_s = p_.resume_blend_s;
  const double x = w_s > 0.0 ? 1e-9 * static_cast<double>(now_ns - resume_start_ns_) / w_s : 1.0;
  if (!(x < 1.0)) {
    resume_start_ns_ = -1;
    return;
  }
  const double left = 1.0 - x * x * (3.0 - 2.0 * x);
  sp.position_m += left * resume_offset_m_;
  sp.velocity_mps -= (6.0 * x * (1.0 - x) / w_s) * resume_offset_m_;
}

std::int64_t Failsafe::origin_ns(const FailsafeInputs& in) {
  return in.setpoint_settled_ns >= 0 ? in.setpoint_settled_ns : in.setpoint_heard_ns;
}

void Failsafe::remember_flown(const FailsafeInputs& in) {
  if (in.setpoint_step < 0) return;
  Flown& newest = flown_[(flown_next_ + kFlownHistory - 1) % kFlownHistory];
  if (in.setpoint_step == newest.step) {
    newest.cycle_ns = in.now_ns;  // flown again: as of the last cycle it was flown in
    return;
  }
  flown_[flown_next_] = {in.setpoint_step, in.setpoint, origin_ns(in), in.now_ns};
  flown_next_ = (flown_next_ + 1) % kFlownHistory;
}

// From the team's last common setpoint: the lowest step among the one we flew last and the
// ones the peers last reported, as of its receipt (wall) or its cycle (lockstep). When it
// is not in the history (the steps unknown, or older than the ring), from the setpoint flown
// last, where it was flown.
void Failsafe::start_braking(const FailsafeInputs& in) {
  brake_start_ = out_.have_setpoint ? out_.setpoint : in.setpoint;
  const std::int64_t flown_ns = p_.brake_from_receipt ? flown_heard_ns_ : flown_cycle_ns_;
  brake_start_ns_ = out_.have_setpoint && flown_ns >= 0 ? flown_ns : in.now_ns;

  // What we last told the peers we flew (what a peer cut off from us knows of us), and
  // what they last told us. A link cut silences every stream of the agent cut off at once:
  // when it notices the first (100 ms on), the others have been quiet for over half that,
  // while its peers hear everything but it. So: with the leader quiet to us, the reports of
  // the peers still heard (the quiet ones are cut off with us, or gone); with the leader
  // heard, the reports of the quiet peers (a peer cut off brakes from what it told us
  // last), or of all when none is. Both sides of a cut then pick the step the cut one
  // reported last. (The lowest of every report, quiet or not, gave the cut one its peer's
  // report as delayed in flight: 2-8 steps, 8-30 mm apart, 3 of 4 cuts over 20 ms jitter.)
  const auto quiet = [&](std::int64_t heard_ns, double timeout_s) {
    return heard_ns < 0 || in.now_ns - heard_ns > std::llround(0.5 * timeout_s * 1e9);
  };
  const bool leader_quiet = quiet(in.setpoint_heard_ns, p_.setpoint_timeout_s);
  bool any_quiet_peer = false;
  for (int i = 0; i < agents_; ++i) {
    if (i != self_ && quiet(in.peer_heard_ns[static_cast<std::size_t>(i)], p_.peer_timeout_s))
      any_quiet_peer = true;
  }
  std::int64_t common = in.own_reported_step >= 0
                            ? std::min(in.own_reported_step, out_.setpoint_step)
                            : out_.setpoint_step;
  for (int i = 0; i < agents_ && common >= 0; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    const std::int64_t s = in.peer_setpoint_step[idx];
    if (i == self_ || s < 0) continue;
    const bool peer_quiet = quiet(in.peer_heard_ns[idx], p_.peer_timeout_s);
    const bool counts = leader_quiet ? !peer_quiet : (peer_quiet || !any_quiet_peer);
    if (counts) common = std::min(common, s);
  }
  if (common >= 0 && common < out_.setpoint_step) {
    // The newest of the history at or before it.
    const Flown* best = nullptr;
    for (const Flown& f : flown_) {
      if (f.step >= 0 && f.step <= common && (best == nullptr || f.step > best->step)) best = &f;
    }
    if (best != nullptr) {
      brake_start_ = best->setpoint;
      brake_start_ns_ = p_.brake_from_receipt ? best->heard_ns : best->cycle_ns;
      out_.setpoint_step = best->step;
    }
  }
  out_.self_braking = true;
}

void Failsafe::descend(double dt_s) {
  // The fastest of speed up / keep / slow down after which stopping at land_accel_mps2
  // still ends above land_altitude_m: |dv| <= land_accel_mps2 * dt_s, no overshoot.
  const double remaining_m = std::max(0.0, land_z_m_ - p_.land_altitude_m);
  const double dv = p_.land_accel_mps2 * dt_s;
  const double v = land_vz_mps_;
  const double options[] = {std::max(-p_.land_speed_mps, v - dv), std::max(-p_.land_speed_mps, v),
                            std::min(0.0, v + dv)};
  double vz = options[2];
  for (double c : options) {
    const double travel_m = -0.5 * (v + c) * dt_s;
    if (travel_m + c * c / (2.0 * p_.land_accel_mps2) <= remaining_m + 1e-12) {
      vz = c;
      break;
    }
  }
  double az = (vz - land_vz_mps_) / dt_s;
  land_z_m_ += 0.5 * (land_vz_mps_ + vz) * dt_s;
  land_vz_mps_ = vz;
  if (land_z_m_ <= p_.land_altitude_m || (vz == 0.0 && remaining_m < dv * dt_s)) {
    land_z_m_ = p_.land_altitude_m;
    az = -land_vz_mps_ / dt_s;
    land_vz_mps_ = 0.0;
    out_.landed = true;
  }
  out_.setpoint.position_m.z() = land_z_m_;
  out_.setpoint.velocity_mps.z() = land_vz_mps_;
  out_.setpoint.acceleration_mps2.z() = az;
}

const FailsafeOutput& Failsafe::step(const FailsafeInputs& in, double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return out_;
  const std::uint32_t faults = detect(in);
  const FlightMode before = out_.mode;
  FlightMode mode = before;
  if (mode != FlightMode::kLand) {
    const bool pose_gone =
        mocap_stale_since_ns_ >= 0 && in.now_ns - mocap_stale_since_ns_ >= to_ns(p_.land_after_s);
    // Before the team first flew, nothing lands: it waits (in hold) for its inputs.
    // A person's LAND is obeyed whenever it comes.
    // A peer silent for land_after_s lands: cut off from the team, it has lost its poses
    // as long (they come over the same link) and its own failsafe is landing it; the
    // payload is shared rigidly, so its peers land with it, not hold above it.
    if (in.operator_land ||
        (ever_nominal_ && ((faults & kFaultPeerLanding) != 0 || pose_gone || peer_gone_))) {
      mode = FlightMode::kLand;
    } else if (faults != 0) {
      mode = FlightMode::kHold;
      clear_since_ns_ = -1;
    } else if (mode == FlightMode::kHold) {
      if (clear_since_ns_ < 0) clear_since_ns_ = in.now_ns;
      if (!ever_nominal_ || in.now_ns - clear_since_ns_ >= to_ns(p_.resume_after_s))
        mode = FlightMode::kNominal;
    }
  }
  if (mode == FlightMode::kNominal) {
    ever_nominal_ = true;
    clear_since_ns_ = -1;
  }
  if (mode == FlightMode::kLand && before != FlightMode::kLand) {
    out_.land_by_operator = in.operator_land;
    out_.land_faults = faults;
  }
  out_.mode = mode;
  out_.changed = mode != before;
  out_.faults = faults;

  // What to fly.
  const bool heard = in.setpoint_heard_ns >= 0;
  if (!heard && !out_.have_setpoint) return out_;  // nothing yet: the process waits
  const bool leader_silent = (faults & kFaultSetpoint) != 0 || !heard;
  // Every hold of a team that has flown brakes on its own (the header says why); a silent
  // leader or a jump brakes even before the first flight.
  const bool brake_now = leader_silent || (faults & kFaultSetpointJump) != 0 ||
                         (ever_nominal_ && mode != FlightMode::kNominal);
  if (brake_now) {
    if (!out_.self_braking) start_braking(in);
    brake(in.at_ns >= 0 ? in.at_ns : in.now_ns);
  } else {
    if (out_.self_braking) {
      // Back from where we stopped: the leader's setpoint is within resume_max_jump_m of it,
      // and is taken up over resume_blend_s, not at once (agents that stopped a few
      // millimetres apart each stepped that far onto the leader's setpoint, 2 N).
      resume_offset_m_ = hold_.position_m - in.setpoint.position_m;
      resume_offset_m_.z() = 0.0;
      resume_start_ns_ = in.now_ns;
    }
    out_.self_braking = false;
    flown_heard_ns_ = origin_ns(in);
    flown_cycle_ns_ = in.now_ns;
    remember_flown(in);
    out_.setpoint_step = in.setpoint_step;
  }
  CentroidSetpoint fly = out_.self_braking ? hold_ : in.setpoint;
  if (!out_.self_braking && resume_start_ns_ >= 0) ease_resume(in.now_ns, fly);
  if (mode == FlightMode::kLand && out_.changed) {
    land_z_m_ = out_.have_setpoint ? out_.setpoint.position_m.z() : fly.position_m.z();
    land_vz_mps_ = out_.have_setpoint ? out_.setpoint.velocity_mps.z() : 0.0;
  }
  out_.setpoint = fly;
  out_.have_setpoint = true;
  if (mode == FlightMode::kLand) descend(dt_s);
  return out_;
}

}  // namespace coflow::agent
