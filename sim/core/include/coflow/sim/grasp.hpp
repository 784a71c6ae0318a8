#pragma once
// Rigid grasp as a stiff 6-DOF spring-damper between each end-effector frame and its
// grasp frame on the payload, and the internal-force decomposition of the grasp wrenches.

#include <array>

#include "coflow/sim/agent_model.hpp"
#include "coflow/sim/sim_config.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

// Where agent i holds the payload.
struct GraspPoint {
  Eigen::Vector3d offset_m{Eigen::Vector3d::Zero()};  // [m; payload] from the payload's CoM
  Eigen::Matrix3d rest_rotation{
      Eigen::Matrix3d::Identity()};  // end-effector frame in payload frame
};

struct GraspEval {
  Wrench on_payload;  // at the grasp point [world]; the EE gets the opposite
  Eigen::Vector3d position_error_m{Eigen::Vector3d::Zero()};  // [m; world] EE - grasp point
  double rotation_trace{3.0};                                 // [-] tr(R_d^T R_ee); 3 when aligned
  double potential_energy_j{0.0};  // [J] stored in the spring (damping excluded)
  // [rad] angle of the EE frame relative to its rest (computed on demand: acos).
  double rotation_error_rad() const;
};

// F_ee = -k (p_ee - p_g) - d (v_ee - v_g);
// tau_ee = -k_r R_ee vee(skew(R_d^T R_ee)) - d_r (w_ee - w_payload), R_d = R_o * rest_rotation;
// the payload gets -F_ee at p_g and -tau_ee.
GraspEval evaluate_grasp(const GraspConfig& c, const GraspPoint& g, const RigidBodyState& payload,
                         const Eigen::Matrix3d& payload_rotation, const AgentKinematics& k);

// Splits grasp wrenches into the part that accelerates the payload and the internal part
// (null space of the grasp map G = [E_1 ... E_N], E_i = [I 0; S(r_i) I], the paper's (3)):
// w_int = (I - G^+ G) w, with G^+ the Moore-Penrose pseudo-inverse (which is the paper's
// force distribution c_i E_i^+ with c_i = 1/N when the grasp points are centred on the CoM).
// Computed in the payload frame, where G is constant.
class InternalForceProjector {
 public:
  InternalForceProjector() = default;
  InternalForceProjector(const std::array<GraspPoint, kMaxAgents>& grasps, int agent_count);

  struct Result {
    double force_norm_n{0.0};               // [N] norm of the stacked internal forces
    double torque_norm_nm{0.0};             // [N m] norm of the stacked internal torques
    Vector6d net_wrench{Vector6d::Zero()};  // [N, N m; payload frame] G w, about the CoM
  };
  // wrenches[i]: wrench of agent i+1 on the payload at its grasp point [world].
  Result project(const Eigen::Matrix3d& payload_rotation,
                 const std::array<Wrench, kMaxAgents>& wrenches,
                 std::array<Wrench, kMaxAgents>* internal_world = nullptr) const;

 private:
  int n_{0};
  std::array<Eigen::Vector3d, kMaxAgents> offsets_{};
  Eigen::Matrix<double, 6 * kMaxAgents, 6> pinv_{Eigen::Matrix<double, 6 * kMaxAgents, 6>::Zero()};
};

}  // namespace coflow::sim
