#pragma once
// Formation of the grasp points about the payload centroid (paper (26)-(27) with
// erratum 7 of paper-notes.md). Agent i descends
//   J_i = k_d sum_{k != i} (|x_i - x_k|^2 - d_ik^2)^2 + k_c/2 |x_i - o_i - x_c^f|^2
// where x_k are the peers' targets as of this step (the agent node carries each peer's
// last one over its age: lockstep one tick, wall clock the time since it came), d_ik the
// grasp distances of the formation shape and o_i agent i's offset about the common
// centroid (regular polygon of side grasp_distance; vertex k at angle 2 pi k / N from
// the formation's x axis, as in the simulator; N = 2 is a bar, agent 0 at +x). The offset term
// generalises the paper's pairwise midpoint to N > 2 and fixes the formation's heading to the
// payload yaw. The target moves with the centroid setpoint (feed-forward) plus the descent
// direction, and that correction is capped at max_correction_mps, so |x_i^d'| <= |v_c| +
// max_correction_mps at every step. The feed-forward is the centroid's own motion, not
// v_c dt summed: the step keeps the target relative to the centroid, so that it does not
// depend on when, or how regularly, the agent cycles (integrating x_i^d' = v_c - grad J_i
// as x_i^d - x_c, exact where the paper's law is continuous).

#include <array>

#include "coflow/agent/types.hpp"

namespace coflow::agent {

struct FormationParams {
  int agent_count{2};                  // N >= 2
  int agent_index{0};                  // 0 .. N-1, this agent's vertex of the polygon
  double grasp_distance_m{1.2};        // [m] between neighbouring grasp points
  double distance_gain_per_m2_s{0.5};  // k_d [1/(m^2 s)]
  double centroid_gain_per_s{2.0};     // k_c [1/s]
  double max_correction_mps{0.3};      // [m/s] cap on the descent (correction) speed
};

struct FormationInput {
  FormationInput() {
    for (auto& p : peer_target_m) p.setZero();
  }
  Eigen::Vector3d centroid_position_m{Eigen::Vector3d::Zero()};    // [m; world] x_c^f, z = altitude
  Eigen::Vector3d centroid_velocity_mps{Eigen::Vector3d::Zero()};  // [m/s; world]
  double formation_yaw_rad{0.0};  // [rad; world] heading of the formation (payload yaw)
  std::array<Eigen::Vector3d, kMaxAgents> peer_target_m{};  // [m; world] by agent index, as of now
  std::array<bool, kMaxAgents> peer_valid{};                // false: not heard yet / stale
};

struct FormationOutput {
  Eigen::Vector3d target_m{Eigen::Vector3d::Zero()};             // [m; world] x_i^d
  Eigen::Vector3d target_velocity_mps{Eigen::Vector3d::Zero()};  // [m/s; world]
  double correction_speed_mps{0.0};  // [m/s] |descent step| / dt after the cap
  double cost{0.0};                  // J_i before the step (distance part in m^4 times k_d)
};

class Formation {
 public:
  explicit Formation(const FormationParams& params);

  // Places the target (e.g. at the measured grasp point); otherwise the first step puts
  // it on its vertex of the formation.
  void reset(const Eigen::Vector3d& target_m);
  FormationOutput step(const FormationInput& in, double dt_s);

  // Offset o_k of agent k about the centroid [m; world] for a formation heading.
  Eigen::Vector3d offset_m(int agent_index, double formation_yaw_rad) const;
  // [m; world] The centroid the valid targets say (each less its agent's offset, averaged);
  // false when none is valid. A restarted agent holds there (Failsafe::rejoin).
  bool centroid_of_targets(const std::array<Eigen::Vector3d, kMaxAgents>& target_m,
                           const std::array<bool, kMaxAgents>& valid, double formation_yaw_rad,
                           Eigen::Vector3d& centroid_m) const;
  double grasp_distance_between_m(int i, int k) const;
  const FormationParams& params() const { return params_; }
  const Eigen::Vector3d& target_m() const { return target_m_; }

 private:
  FormationParams params_;
  double radius_m_{0.0};
  std::array<double, kMaxAgents> distance_m_{};  // d_ik for this agent i
  double gain_bound_per_s_{0.0};                 // largest curvature of J_i, for the step guard
  Eigen::Vector3d target_m_{Eigen::Vector3d::Zero()};    // [m; world] as of the last step
  Eigen::Vector3d relative_m_{Eigen::Vector3d::Zero()};  // [m] target - centroid, the state
  bool initialised_{false};
  bool relative_set_{false};
};

}  // namespace coflow::agent
