#include "coflow/agent/carry_forward.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace coflow::agent {

Eigen::Vector3d carry_forward(const Eigen::Vector3d& position_m,
                              const Eigen::Vector3d& velocity_mps, double age_s, double max_age_s) {
  if (!std::isfinite(age_s) || !velocity_mps.allFinite() || !(age_s > 0.0)) return position_m;
  return position_m + std::min(age_s, std::max(0.0, max_age_s)) * velocity_mps;
}

double fresh_carry_s(double timeout_s, std::int64_t heard_ns, std::int64_t settled_ns) {
  return timeout_s + 1e-9 * static_cast<double>(std::max<std::int64_t>(0, heard_ns - settled_ns));
}

double pose_carry_s(double latency_s, double timeout_s, std::int64_t heard_ns,
                    std::int64_t settled_ns) {
  const double latency = std::isfinite(latency_s) ? std::clamp(latency_s, 0.0, timeout_s) : 0.0;
  return latency + fresh_carry_s(timeout_s, heard_ns, settled_ns);
}

void carry_state(ControlState& state, double age_s, double max_age_s) {
  if (!std::isfinite(age_s) || !(age_s > 0.0)) return;
  const double t = std::min(age_s, std::max(0.0, max_age_s));
  state.position_m = carry_forward(state.position_m, state.velocity_mps, t, max_age_s);
  const Eigen::Vector3d turn = state.angular_velocity_rad_s * t;  // body frame
  if (turn.allFinite() && turn.norm() > 0.0) {
    state.rotation =
        state.rotation * Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix();
  }
  const int n = static_cast<int>(std::min(state.joints_rad.size(), state.joint_rates_rad_s.size()));
  for (int j = 0; j < n; ++j) {
    if (std::isfinite(state.joint_rates_rad_s[j]))
      state.joints_rad[j] += state.joint_rates_rad_s[j] * t;
  }
}

double pose_age_s(std::uint64_t exposure_ns, std::uint64_t published_ns, std::int64_t heard_ns,
                  std::int64_t now_ns) {
  const double latency_ns = static_cast<double>(published_ns) - static_cast<double>(exposure_ns);
  return 1e-9 * (latency_ns + static_cast<double>(now_ns - heard_ns));
}

std::int64_t ArrivalClock::settle(std::uint64_t stamp_ns, std::int64_t heard_ns) {
  if (stamp_ns == 0) return heard_ns;
  const std::int64_t offset_ns = heard_ns - static_cast<std::int64_t>(stamp_ns);
  if (in_block_ == 0 || offset_ns < current_min_ns_) current_min_ns_ = offset_ns;
  if (++in_block_ == kBlock) {
    previous_min_ns_ = current_min_ns_;
    have_previous_ = true;
    in_block_ = 0;
  }
  // The current block is empty right after it rolled over: then the previous one alone.
  std::int64_t min_ns = current_min_ns_;
  if (have_previous_)
    min_ns = in_block_ == 0 ? previous_min_ns_ : std::min(min_ns, previous_min_ns_);
  const std::int64_t late_ns = std::clamp(offset_ns - min_ns, std::int64_t{0}, kMaxLate_ns);
  return heard_ns - late_ns;
}

double EstimatorClock::step(std::uint64_t sample_ns, std::int64_t heard_ns, std::int64_t now_ns,
                            double first_dt_s, double max_dt_s) {
  const std::int64_t est_ns = static_cast<std::int64_t>(sample_ns) + (now_ns - heard_ns);
  const std::int64_t last_ns = last_ns_;
  if (last_ns < 0) {
    last_ns_ = est_ns;
    return first_dt_s;
  }
  const double max_s = std::max(0.0, max_dt_s);
  const double step_s = 1e-9 * static_cast<double>(est_ns - last_ns);
  // A little behind the last estimate: a timer cycle carried the last sample's stamp past
  // where the next (late) sample puts it. Keep the mark: restarting from the lower estimate
  // counted that stretch twice, and the formation target ran ahead of its peers' by speed
  // times the overlap (2-6 mm at 0.8 m/s in wall runs, rung by the grasp into 1-2 N).
  if (step_s < 0.0 && -step_s <= max_s) return 0.0;
  last_ns_ = est_ns;
  return std::clamp(step_s, 0.0, max_s);
}

}  // namespace coflow::agent
