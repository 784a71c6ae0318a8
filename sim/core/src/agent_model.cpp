#include "coflow/sim/agent_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "rotation.hpp"

namespace coflow::sim {

using detail::ey_cross;
using detail::skew;

AgentParams make_agent_params(const scenario::Manipulator& m, const SimConfig& c) {
  AgentParams p;
  p.rotor_count = m.rotor_count();
  p.arm_dof = m.arm_dof;
  if (p.arm_dof < 1 || p.arm_dof > kMaxArmDof)
    throw std::invalid_argument("sim: manipulator.arm_dof must be 1..6");
  if (static_cast<int>(m.link_length_m.size()) != p.arm_dof ||
      static_cast<int>(m.link_mass_kg.size()) != p.arm_dof ||
      static_cast<int>(m.joint_min_rad.size()) != p.arm_dof ||
      static_cast<int>(m.joint_max_rad.size()) != p.arm_dof)
    throw std::invalid_argument("sim: manipulator arm lists need arm_dof entries");
  p.body_mass_kg = m.body_mass_kg;
  p.body_inertia_kgm2 = m.body_inertia_kgm2;
  const double k_count = static_cast<double>(p.rotor_count);
  for (int k = 0; k < p.rotor_count; ++k) {
    const double angle = M_PI / k_count + 2.0 * M_PI * static_cast<double>(k) / k_count;
    p.rotor_position_m[static_cast<std::size_t>(k)] =
        Eigen::Vector3d(m.rotor_arm_m * std::cos(angle), m.rotor_arm_m * std::sin(angle), 0.0);
    p.rotor_spin[static_cast<std::size_t>(k)] = (k % 2 == 0) ? 1.0 : -1.0;
  }
  p.k_f = m.k_f;
  p.k_m = m.k_m;
  p.omega_min_rad_s = m.omega_min_rad_s;
  p.omega_max_rad_s = m.omega_max_rad_s;
  p.rotor_time_constant_s = m.rotor_time_constant_s;
  for (int j = 0; j < p.arm_dof; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    p.link_length_m[j] = m.link_length_m[ju];
    p.link_mass_kg[j] = m.link_mass_kg[ju];
    p.joint_min_rad[j] = m.joint_min_rad[ju];
    p.joint_max_rad[j] = m.joint_max_rad[ju];
  }
  p.joint_armature_kgm2 = c.arm.joint_armature_kgm2;
  p.total_mass_kg = m.total_mass_kg();
  return p;
}

Eigen::Matrix<double, 4, kMaxRotors> rotor_allocation(const AgentParams& p) {
  Eigen::Matrix<double, 4, kMaxRotors> a = Eigen::Matrix<double, 4, kMaxRotors>::Zero();
  for (int k = 0; k < p.rotor_count; ++k) {
    const Eigen::Vector3d& r = p.rotor_position_m[static_cast<std::size_t>(k)];
    a(0, k) = p.k_f;
    a(1, k) = p.k_f * r.y();  // r x (0, 0, T) = (y T, -x T, 0)
    a(2, k) = -p.k_f * r.x();
    a(3, k) = -p.rotor_spin[static_cast<std::size_t>(k)] * p.k_m;
  }
  return a;
}

void compute_kinematics(const AgentParams& p, const AgentState& s, AgentKinematics& k) {
  k.rotation = s.body.orientation.toRotationMatrix();
  double theta = 0.0;
  double theta_rate = 0.0;
  double sin_n = 0.0;
  double cos_n = 1.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const int n = p.arm_dof;
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    theta += s.joint_rad[j];
    theta_rate += s.joint_rate_rad_s[j];
    k.theta_rad[ju] = theta;
    k.theta_rate_rad_s[ju] = theta_rate;
    sin_n = std::sin(theta);
    cos_n = std::cos(theta);
    const Eigen::Vector3d u(-sin_n, 0.0, -cos_n);
    k.link_dir_b[ju] = u;
    k.joint_origin_b[ju] = origin;
    k.link_com_b[ju] = origin + 0.5 * p.link_length_m[j] * u;
    origin += p.link_length_m[j] * u;
  }
  k.ee_b = origin;
  k.ee_jacobian_b.setZero();
  Eigen::Vector3d ee_rel_vel_b = Eigen::Vector3d::Zero();
  for (int j = 0; j < n; ++j) {
    k.ee_jacobian_b.col(j) = ey_cross(k.ee_b - k.joint_origin_b[static_cast<std::size_t>(j)]);
    ee_rel_vel_b += s.joint_rate_rad_s[j] * k.ee_jacobian_b.col(j);
  }
  const Eigen::Vector3d& w = s.body.angular_velocity_rad_s;
  k.ee_position_m = s.body.position_m + k.rotation * k.ee_b;
  k.ee_velocity_mps = s.body.velocity_mps + k.rotation * (w.cross(k.ee_b) + ee_rel_vel_b);
  Eigen::Matrix3d rot_y;
  rot_y << cos_n, 0.0, sin_n, 0.0, 1.0, 0.0, -sin_n, 0.0, cos_n;
  k.ee_rotation = k.rotation * rot_y;
  k.ee_angular_velocity_rad_s =
      k.rotation *
      (w + Eigen::Vector3d(0.0, k.theta_rate_rad_s[static_cast<std::size_t>(n - 1)], 0.0));
}

namespace {

// The equations in blocks, with the translational rows in the body frame (where they do
// not depend on the attitude): with R^T v_dot =: a_b and r = [omega; qdot],
//   m a_b + A r_dot = F_v,   A^T a_b + B r_dot = F_r,   A = [-S(s), sum m_k C_k],
// s the links' first moment. Fixed sizes (kN joints) so that the hot path unrolls.
template <int kN>
struct Blocks {
  static constexpr int kR = 3 + kN;
  double m{0.0};
  Eigen::Matrix<double, 3, kR> a;
  Eigen::Matrix<double, kR, kR> b;
  Eigen::Vector3d bias_v;  // body frame
  Eigen::Matrix<double, kR, 1> bias_r;
  Eigen::Vector3d gravity_v;  // body frame
  Eigen::Matrix<double, kR, 1> gravity_r;
  Eigen::Vector3d applied_v;  // body frame
  Eigen::Matrix<double, kR, 1> applied_r;
};

template <int kN>
void assemble(const AgentParams& p, const AgentState& s, const AgentKinematics& k,
              const AgentLoads& loads, double gravity_mps2, Blocks<kN>& t) {
  using MatN = Eigen::Matrix<double, 3, kN>;
  const Eigen::Matrix3d& r = k.rotation;
  const Eigen::Vector3d& w = s.body.angular_velocity_rad_s;
  const Eigen::Matrix<double, kN, 1> qd = s.joint_rate_rad_s.template head<kN>();
  const Eigen::Vector3d g_b = r.transpose() * Eigen::Vector3d(0.0, 0.0, -gravity_mps2);

  Eigen::Matrix3d m_w_w = Eigen::Vector3d(p.body_inertia_kgm2).asDiagonal();
  MatN m_v_q = MatN::Zero();
  MatN m_w_q = MatN::Zero();
  Eigen::Matrix<double, kN, kN> m_q_q =
      Eigen::Matrix<double, kN, kN>::Identity() * p.joint_armature_kgm2;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_w = w.cross(Eigen::Vector3d(p.body_inertia_kgm2.cwiseProduct(w)));
  Eigen::Matrix<double, kN, 1> bias_q = Eigen::Matrix<double, kN, 1>::Zero();
  Eigen::Matrix<double, kN, 1> grav_q = Eigen::Matrix<double, kN, 1>::Zero();

  // Centripetal acceleration of the chain itself: sum of -l theta_dot^2 u along it.
  Eigen::Vector3d chain_accel = Eigen::Vector3d::Zero();
  for (int i = 0; i < kN; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const double mass = p.link_mass_kg[i];
    const Eigen::Vector3d& c = k.link_com_b[iu];
    const double thd = k.theta_rate_rad_s[iu];
    const Eigen::Vector3d& u = k.link_dir_b[iu];
    MatN jac = MatN::Zero();  // d c / d q (body)
    Eigen::Vector3d c_rel_vel = Eigen::Vector3d::Zero();
    for (int j = 0; j <= i; ++j) {
      jac.col(j) = ey_cross(c - k.joint_origin_b[static_cast<std::size_t>(j)]);
      c_rel_vel += qd[j] * jac.col(j);
    }
    const Eigen::Vector3d c_bias_rel = chain_accel - 0.5 * p.link_length_m[i] * thd * thd * u;
    chain_accel -= p.link_length_m[i] * thd * thd * u;
    const Eigen::Vector3d beta = w.cross(w.cross(c)) + 2.0 * w.cross(c_rel_vel) + c_bias_rel;

    first_moment += mass * c;
    // -S(c)^2 = |c|^2 I - c c^T;  S(c) C = columns c x C_j.
    m_w_w += mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    m_v_q += mass * jac;
    for (int j = 0; j <= i; ++j) m_w_q.col(j) += mass * c.cross(jac.col(j));
    m_q_q.noalias() += mass * jac.transpose() * jac;
    bias_v += mass * beta;
    bias_w += mass * c.cross(beta);
    bias_q.noalias() += mass * jac.transpose() * beta;
    grav_q.noalias() += mass * jac.transpose() * g_b;
  }

  t.m = p.total_mass_kg;
  t.a.template leftCols<3>() = -skew(first_moment);
  t.a.template rightCols<kN>() = m_v_q;
  t.b.template topLeftCorner<3, 3>() = m_w_w;
  t.b.template topRightCorner<3, kN>() = m_w_q;
  t.b.template bottomLeftCorner<kN, 3>() = m_w_q.transpose();
  t.b.template bottomRightCorner<kN, kN>() = m_q_q;

  t.bias_v = bias_v;
  t.bias_r.template head<3>() = bias_w;
  t.bias_r.template tail<kN>() = bias_q;
  t.gravity_v = t.m * g_b;
  t.gravity_r.template head<3>() = first_moment.cross(g_b);
  t.gravity_r.template tail<kN>() = grav_q;

  // Applied: body force at the origin, rotor wrench (body), joint torques, grasp wrench at the EE.
  const Eigen::Vector3d f_ee_b = r.transpose() * loads.end_effector.force_n;
  const Eigen::Vector3d t_ee_b = r.transpose() * loads.end_effector.torque_nm;
  t.applied_v = r.transpose() * loads.body_force_n + loads.rotor_force_n + f_ee_b;
  t.applied_r.template head<3>() = loads.rotor_torque_nm + k.ee_b.cross(f_ee_b) + t_ee_b;
  const Eigen::Matrix<double, 3, kN> ee_jac = k.ee_jacobian_b.template leftCols<kN>();
  t.applied_r.template tail<kN>() = loads.joint_torque_nm.template head<kN>() +
                                    ee_jac.transpose() * f_ee_b +
                                    Eigen::Matrix<double, kN, 1>::Constant(t_ee_b.y());
}

// Full world-frame M (v rows/columns rotated back) and vectors, for the public terms.
template <int kN>
void to_terms(const Blocks<kN>& t, const Eigen::Matrix3d& r, AgentDynamicsTerms& out) {
  constexpr int kD = 6 + kN;
  out = AgentDynamicsTerms{};
  out.dof = kD;
  auto m = out.mass_matrix.template topLeftCorner<kD, kD>();
  m.template topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * t.m;
  m.template block<3, 3 + kN>(0, 3) = r * t.a;
  m.template block<3 + kN, 3>(3, 0) = (r * t.a).transpose();
  m.template bottomRightCorner<3 + kN, 3 + kN>() = t.b;
  out.bias.template head<3>() = r * t.bias_v;
  out.bias.template segment<3 + kN>(3) = t.bias_r;
  out.gravity.template head<3>() = r * t.gravity_v;
  out.gravity.template segment<3 + kN>(3) = t.gravity_r;
  out.applied.template head<3>() = r * t.applied_v;
  out.applied.template segment<3 + kN>(3) = t.applied_r;
}

// In-place Cholesky factorisation and solve of a small SPD system with compile-time size
// (Eigen's LLT runs generic loops at these sizes; this one unrolls).
template <int kR>
void cholesky_solve(Eigen::Matrix<double, kR, kR>& a, Eigen::Matrix<double, kR, 1>& b) {
  Eigen::Matrix<double, kR, 1> inv_diag;
  for (int j = 0; j < kR; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    inv_diag[j] = 1.0 / std::sqrt(d);
    for (int i = j + 1; i < kR; ++i) {
      double sum = a(i, j);
      for (int k = 0; k < j; ++k) sum -= a(i, k) * a(j, k);
      a(i, j) = sum * inv_diag[j];
    }
  }
  for (int i = 0; i < kR; ++i) {
    double sum = b[i];
    for (int k = 0; k < i; ++k) sum -= a(i, k) * b[k];
    b[i] = sum * inv_diag[i];
  }
  for (int i = kR - 1; i >= 0; --i) {
    double sum = b[i];
    for (int k = i + 1; k < kR; ++k) sum -= a(k, i) * b[k];
    b[i] = sum * inv_diag[i];
  }
}

// udot by eliminating the translational block (Schur complement, a (3+kN) Cholesky):
// (B - A^T A / m) r_dot = F_r - A^T F_v / m,  v_dot = R (F_v - A r_dot) / m.
template <int kN>
void solve(const Blocks<kN>& t, const Eigen::Matrix3d& r, const AgentLoads& loads, double step_s,
           GeneralizedVector& acc) {
  const double inv_m = 1.0 / t.m;
  const Eigen::Matrix<double, 3, 3 + kN> a_scaled = inv_m * t.a;
  Eigen::Matrix<double, 3 + kN, 3 + kN> reduced = t.b;
  reduced.noalias() -= t.a.transpose() * a_scaled;
  for (int j = 0; j < kN; ++j)
    reduced(3 + j, 3 + j) += step_s * loads.joint_damping_nm_s_per_rad[j];
  const Eigen::Vector3d f_v = t.gravity_v + t.applied_v - t.bias_v;
  Eigen::Matrix<double, 3 + kN, 1> f_r = t.gravity_r + t.applied_r - t.bias_r;
  f_r.noalias() -= a_scaled.transpose() * f_v;
  cholesky_solve<3 + kN>(reduced, f_r);  // f_r becomes r_dot
  acc.template head<3>() = r * (inv_m * f_v - a_scaled * f_r);
  acc.template segment<3 + kN>(3) = f_r;
}

template <int kN>
void acceleration_impl(const AgentParams& p, const AgentState& s, const AgentKinematics& k,
                       const AgentLoads& loads, double gravity_mps2, double step_s,
                       GeneralizedVector& acc) {
  Blocks<kN> t;
  assemble<kN>(p, s, k, loads, gravity_mps2, t);
  solve<kN>(t, k.rotation, loads, step_s, acc);
}

template <int kN>
void terms_impl(const AgentParams& p, const AgentState& s, const AgentKinematics& k,
                const AgentLoads& loads, double gravity_mps2, AgentDynamicsTerms& out) {
  Blocks<kN> t;
  assemble<kN>(p, s, k, loads, gravity_mps2, t);
  to_terms<kN>(t, k.rotation, out);
  constexpr int kD = 6 + kN;
  const Eigen::Matrix<double, kD, kD> m = out.mass_matrix.template topLeftCorner<kD, kD>();
  out.acceleration.template head<kD>() =
      m.llt().solve(out.gravity.template head<kD>() + out.applied.template head<kD>() -
                    out.bias.template head<kD>());
}

template <int kN>
double kinetic_impl(const AgentParams& p, const AgentState& s, const AgentKinematics& k) {
  AgentDynamicsTerms terms;
  terms_impl<kN>(p, s, k, AgentLoads{}, 0.0, terms);
  Eigen::Matrix<double, 6 + kN, 1> u;
  u << s.body.velocity_mps, s.body.angular_velocity_rad_s, s.joint_rate_rad_s.template head<kN>();
  return 0.5 * u.dot(terms.mass_matrix.template topLeftCorner<6 + kN, 6 + kN>() * u);
}

}  // namespace

#define COFLOW_SIM_DISPATCH(CALL) \
  switch (p.arm_dof) {            \
    case 1:                       \
      CALL(1);                    \
      break;                      \
    case 2:                       \
      CALL(2);                    \
      break;                      \
    case 3:                       \
      CALL(3);                    \
      break;                      \
    case 4:                       \
      CALL(4);                    \
      break;                      \
    case 5:                       \
      CALL(5);                    \
      break;                      \
    default:                      \
      CALL(6);                    \
      break;                      \
  }

void compute_acceleration(const AgentParams& p, const AgentState& s, const AgentKinematics& k,
                          const AgentLoads& loads, double gravity_mps2, double step_s,
                          GeneralizedVector& acceleration){
#define COFLOW_SIM_ACC(N) acceleration_impl<N>(p, s, k, loads, gravity_mps2, step_s, acceleration)
    COFLOW_SIM_DISPATCH(COFLOW_SIM_ACC)
#undef COFLOW_SIM_ACC
}

AgentDynamicsTerms
    compute_dynamics_terms(const AgentParams& p, const AgentState& s, const AgentKinematics& k,
                           const AgentLoads& loads, double gravity_mps2) {
  AgentDynamicsTerms out;
#define COFLOW_SIM_TERMS(N) terms_impl<N>(p, s, k, loads, gravity_mps2, out)
  COFLOW_SIM_DISPATCH(COFLOW_SIM_TERMS)
#undef COFLOW_SIM_TERMS
  return out;
}

double kinetic_energy_j(const AgentParams& p, const AgentState& s, const AgentKinematics& k) {
  double e = 0.0;
#define COFLOW_SIM_KE(N) e = kinetic_impl<N>(p, s, k)
  COFLOW_SIM_DISPATCH(COFLOW_SIM_KE)
#undef COFLOW_SIM_KE
  return e;
}

#undef COFLOW_SIM_DISPATCH

namespace {
// World velocity of link i's mass point.
Eigen::Vector3d link_velocity(const AgentState& s, const AgentKinematics& k, int i) {
  const Eigen::Vector3d& c = k.link_com_b[static_cast<std::size_t>(i)];
  Eigen::Vector3d rel = Eigen::Vector3d::Zero();
  for (int j = 0; j <= i; ++j)
    rel += s.joint_rate_rad_s[j] * ey_cross(c - k.joint_origin_b[static_cast<std::size_t>(j)]);
  return s.body.velocity_mps + k.rotation * (s.body.angular_velocity_rad_s.cross(c) + rel);
}
}  // namespace

Eigen::Vector3d linear_momentum(const AgentParams& p, const AgentState& s,
                                const AgentKinematics& k) {
  Eigen::Vector3d l = p.body_mass_kg * s.body.velocity_mps;
  for (int i = 0; i < p.arm_dof; ++i) l += p.link_mass_kg[i] * link_velocity(s, k, i);
  return l;
}

Eigen::Vector3d angular_momentum(const AgentParams& p, const AgentState& s,
                                 const AgentKinematics& k) {
  const Eigen::Vector3d& x = s.body.position_m;
  Eigen::Vector3d h = p.body_mass_kg * x.cross(s.body.velocity_mps) +
                      k.rotation * p.body_inertia_kgm2.cwiseProduct(s.body.angular_velocity_rad_s);
  for (int i = 0; i < p.arm_dof; ++i) {
    const Eigen::Vector3d xi = x + k.rotation * k.link_com_b[static_cast<std::size_t>(i)];
    h += p.link_mass_kg[i] * xi.cross(link_velocity(s, k, i));
  }
  // The armature term 1/2 J_a qdot^2 of M does not depend on the body's rotation, so the
  // momentum conjugate to a world rotation (conserved by the model) does not include it.
  return h;
}

Eigen::Vector3d centre_of_mass_m(const AgentParams& p, const AgentState& s,
                                 const AgentKinematics& k) {
  Eigen::Vector3d acc = p.body_mass_kg * s.body.position_m;
  for (int i = 0; i < p.arm_dof; ++i)
    acc += p.link_mass_kg[i] *
           (s.body.position_m + k.rotation * k.link_com_b[static_cast<std::size_t>(i)]);
  return acc / p.total_mass_kg;
}

}  // namespace coflow::sim
