#include "coflow/sim/initial_state.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "coflow/sim/agent_model.hpp"
#include "rotation.hpp"

namespace coflow::sim {

InitialCondition make_initial_condition(const scenario::Scenario& s, const SimConfig& c) {
  const int n = s.team.agents;
  if (n < 2 || n > kMaxAgents)
    throw std::invalid_argument("sim: team.agents must be 2.." + std::to_string(kMaxAgents));
  const AgentParams p = make_agent_params(s.manipulator, c);
  const int dof = p.arm_dof;
  if (!c.initial_joint_rad.empty() && static_cast<int>(c.initial_joint_rad.size()) != dof)
    throw std::invalid_argument("sim.initial_joint_rad needs arm_dof entries");
  if (!(c.grasp.stiffness_n_per_m > 0.0))
    throw std::invalid_argument("sim.grasp.stiffness must be > 0");

  InitialCondition ic;
  SimState& st = ic.state;
  st.agent_count = n;
  const Eigen::Matrix3d r_o =
      Eigen::AngleAxisd(c.initial_payload_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  st.payload = RigidBodyState{};
  st.payload.position_m = Eigen::Vector3d(s.start_m.x(), s.start_m.y(), s.altitude_m);
  st.payload.orientation = Eigen::Quaterniond(r_o);

  const double radius = scenario::formation_radius_m(s.team);
  const double share_n = s.payload.mass_kg * c.gravity_mps2 / static_cast<double>(n);
  const double preload_m = share_n / c.grasp.stiffness_n_per_m;
  const Eigen::Matrix<double, 4, kMaxRotors> alloc = rotor_allocation(p);
  const int k_count = p.rotor_count;

  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    AgentState& a = st.agents[iu];
    a = AgentState{};
    for (int j = 0; j < dof; ++j) {
      a.joint_rad[j] =
          c.initial_joint_rad.empty() ? 0.0 : c.initial_joint_rad[static_cast<std::size_t>(j)];
      if (a.joint_rad[j] < p.joint_min_rad[j] || a.joint_rad[j] > p.joint_max_rad[j])
        throw std::invalid_argument("sim.initial_joint_rad outside the joint limits");
    }
    a.body.orientation = st.payload.orientation;
    AgentKinematics k;
    compute_kinematics(p, a, k);  // body at the origin: gives ee_b and the EE rotation offset
    const double phi = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    GraspPoint& g = ic.grasps[iu];
    g.offset_m = Eigen::Vector3d(radius * std::cos(phi), radius * std::sin(phi), 0.0);
    g.rest_rotation = detail::rot_y(k.theta_rad[static_cast<std::size_t>(dof - 1)]);
    const Eigen::Vector3d p_g = st.payload.position_m + r_o * g.offset_m;
    const Eigen::Vector3d p_e = p_g + Eigen::Vector3d(0.0, 0.0, preload_m);
    a.body.position_m = p_e - k.rotation * k.ee_b;
    compute_kinematics(p, a, k);

    // Static balance with the grasp carrying its share: find rotor wrench and joint torques.
    AgentLoads loads;
    loads.end_effector.force_n = Eigen::Vector3d(0.0, 0.0, -share_n);
    const AgentDynamicsTerms t = compute_dynamics_terms(p, a, k, loads, c.gravity_mps2);
    const GeneralizedVector q0 = t.gravity + t.applied;  // must be cancelled
    const Eigen::Vector3d f_needed_b = -(k.rotation.transpose() * q0.head<3>());
    Eigen::Vector4d wrench(f_needed_b.z(), -q0[3], -q0[4], -q0[5]);
    const Eigen::MatrixXd a_k = alloc.leftCols(k_count);
    const Eigen::VectorXd w2 = a_k.transpose() * (a_k * a_k.transpose()).llt().solve(wrench);
    HoverInputs& h = ic.hover[iu];
    h.thrust_n = f_needed_b.z();
    for (int r = 0; r < k_count; ++r) {
      if (!(w2[r] >= 0.0))
        throw std::invalid_argument("sim: the team cannot hover (rotor speed^2 < 0)");
      const double w = std::sqrt(w2[r]);
      if (w < p.omega_min_rad_s || w > p.omega_max_rad_s)
        throw std::invalid_argument("sim: hover rotor speed " + std::to_string(w) +
                                    " rad/s is outside [omega_min, omega_max]");
      h.rotor_speed_rad_s[r] = w;
    }
    a.rotor_speed_rad_s = h.rotor_speed_rad_s;
    for (int j = 0; j < dof; ++j) {
      h.joint_rad[j] = a.joint_rad[j];
      h.joint_torque_nm[j] = -q0[6 + j];
      // The position servo starts holding the pose: its integral carries the static torque.
      a.servo_integral_nm[j] = std::clamp(h.joint_torque_nm[j], -c.arm.servo_integral_limit_nm,
                                          c.arm.servo_integral_limit_nm);
    }
  }
  return ic;
}

}  // namespace coflow::sim
