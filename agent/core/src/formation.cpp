#include "coflow/agent/formation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace coflow::agent {

Formation::Formation(const FormationParams& params) : params_(params) {
  params_.agent_count = std::clamp(params_.agent_count, 2, kMaxAgents);
  params_.agent_index = std::clamp(params_.agent_index, 0, params_.agent_count - 1);
  const double n = static_cast<double>(params_.agent_count);
  radius_m_ = params_.grasp_distance_m / (2.0 * std::sin(M_PI / n));
  double max_d2 = 0.0;
  for (int k = 0; k < params_.agent_count; ++k) {
    const double d = (offset_m(params_.agent_index, 0.0) - offset_m(k, 0.0)).norm();
    distance_m_[static_cast<std::size_t>(k)] = d;
    max_d2 = std::max(max_d2, d * d);
  }
  // Hessian of (|x|^2 - d^2)^2 at |x| = d is 8 d^2 along the bond; one such term per peer.
  gain_bound_per_s_ =
      params_.distance_gain_per_m2_s * 8.0 * max_d2 * (n - 1.0) + params_.centroid_gain_per_s;
}

Eigen::Vector3d Formation::offset_m(int agent_index, double formation_yaw_rad) const {
  const double a =
      2.0 * M_PI * static_cast<double>(agent_index) / static_cast<double>(params_.agent_count) +
      formation_yaw_rad;
  return {radius_m_ * std::cos(a), radius_m_ * std::sin(a), 0.0};
}

double Formation::grasp_distance_between_m(int i, int k) const {
  return (offset_m(i, 0.0) - offset_m(k, 0.0)).norm();
}

void Formation::reset(const Eigen::Vector3d& target_m) {
  target_m_ = target_m;
  initialised_ = true;
  relative_set_ = false;  // taken against the centroid of the next step
}

FormationOutput Formation::step(const FormationInput& in, double dt_s) {
  const int me = params_.agent_index;
  const Eigen::Vector3d offset = offset_m(me, in.formation_yaw_rad);
  if (!initialised_) reset(in.centroid_position_m + offset);

  // The target rides on the centroid setpoint: what the step keeps is its place relative
  // to the centroid, which the descent alone moves. (Integrating the feed-forward v_c dt
  // instead made the target the sum of the agent's own cycle intervals: it led the
  // centroid by v dt, and a late cycle, or a stall longer than the core's step cap, left
  // one agent's target millimetres off its peers', which the grasp turned into 1 N of
  // internal force for half a second; docs/results.md, "Wall clock".)
  if (!relative_set_) {
    relative_m_ = target_m_ - in.centroid_position_m;
    relative_set_ = true;
  }
  target_m_ = in.centroid_position_m + relative_m_;

  FormationOutput out;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  // dJ_i/dx_i
  double cost = 0.0;
  for (int k = 0; k < params_.agent_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (k == me || !in.peer_valid[i]) continue;
    const Eigen::Vector3d delta = target_m_ - in.peer_target_m[i];
    const double err_m2 = delta.squaredNorm() - distance_m_[i] * distance_m_[i];
    cost += params_.distance_gain_per_m2_s * err_m2 * err_m2;
    gradient += params_.distance_gain_per_m2_s * 4.0 * err_m2 * delta;
  }
  const Eigen::Vector3d centroid_err = target_m_ - offset - in.centroid_position_m;
  cost += 0.5 * params_.centroid_gain_per_s * centroid_err.squaredNorm();
  gradient += params_.centroid_gain_per_s * centroid_err;
  out.cost = cost;

  // Step guard: explicit descent is stable for dt * curvature < 2; stay below 1.
  double scale = 1.0;
  if (dt_s > 0.0 && dt_s * gain_bound_per_s_ > 1.0) scale = 1.0 / (dt_s * gain_bound_per_s_);
  Eigen::Vector3d correction = -scale * gradient;
  const double speed = correction.norm();
  if (speed > params_.max_correction_mps) correction *= params_.max_correction_mps / speed;

  out.target_velocity_mps = in.centroid_velocity_mps + correction;
  out.correction_speed_mps = correction.norm();
  if (dt_s > 0.0) relative_m_ += dt_s * correction;
  target_m_ = in.centroid_position_m + relative_m_;
  out.target_m = target_m_;
  return out;
}

bool Formation::centroid_of_targets(const std::array<Eigen::Vector3d, kMaxAgents>& target_m,
                                    const std::array<bool, kMaxAgents>& valid,
                                    double formation_yaw_rad, Eigen::Vector3d& centroid_m) const {
  Eigen::Vector3d sum_m = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < params_.agent_count && k < kMaxAgents; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!valid[i]) continue;
    sum_m += target_m[i] - offset_m(k, formation_yaw_rad);
    ++n;
  }
  if (n == 0) return false;
  centroid_m = sum_m / n;
  return true;
}

}  // namespace coflow::agent
