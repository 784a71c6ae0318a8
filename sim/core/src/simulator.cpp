#include "coflow/sim/simulator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rotation.hpp"

namespace coflow::sim {

namespace {

// Independent, reproducible seeds for the RNG streams (wind, mocap) from one seed.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

std::int64_t checked_step_ns(const SimConfig& c) {
  if (!(c.step_s > 0.0) || c.step_s > 0.001 + 1e-15)
    throw std::invalid_argument("sim.step_s must be in (0, 0.001] (1 kHz or finer)");
  const std::int64_t ns = std::llround(c.step_s * 1e9);
  if (ns < 1) throw std::invalid_argument("sim.step_s must be at least 1 ns");
  return ns;
}

bool finite_body(const RigidBodyState& b) {
  return b.position_m.allFinite() && b.velocity_mps.allFinite() &&
         b.angular_velocity_rad_s.allFinite() && b.orientation.coeffs().allFinite();
}

}  // namespace

Simulator::Simulator(const scenario::Scenario& scenario, const SimConfig& config)
    : scenario_(scenario),
      config_(config),
      n_(scenario.team.agents),
      params_(make_agent_params(scenario.manipulator, config)),
      initial_(make_initial_condition(scenario, config)),
      projector_(initial_.grasps, n_),
      step_ns_(checked_step_ns(config)),
      h_(1e-9 * static_cast<double>(step_ns_)),
      wake_radius_m_(config.downwash.wake_radius_m >= 0.0 ? config.downwash.wake_radius_m
                                                          : scenario.team.robot_radius_m),
      tan_spread_(std::tan(config.downwash.spread_rad)),
      state_(initial_.state),
      wind_(config.wind, 1e-9 * static_cast<double>(step_ns_),
            splitmix64(config.seed ^ 0x57494E44ULL)),
      mocap_(config.mocap, scenario.team.agents, splitmix64(config.seed ^ 0x4D4F4341ULL)),
      obstacles_(scenario.obstacles, scenario.sensing_range_m) {
  if (1e9 / config.mocap.rate_hz < static_cast<double>(step_ns_))
    throw std::invalid_argument("sim.mocap.rate_hz must not exceed the integration rate");
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const HoverInputs& hv = initial_.hover[iu];
    rotor_cmd_[iu] = hv.rotor_speed_rad_s;
    arm_cmd_[iu].mode = ArmCommandMode::kPosition;
    arm_cmd_[iu].value = hv.joint_rad;
    arm_cmd_[iu].feedforward_nm = hv.joint_torque_nm - state_.agents[iu].servo_integral_nm;
  }
  wind_velocity_ = wind_.velocity_mps();
  evaluate_loads(state_, scratch_);
  grasp_ = scratch_.grasp;
  internal_ = projector_.project(scratch_.payload_rotation, scratch_.on_payload);
  mocap_.on_step(time_ns_, state_);  // frame 0 is exposed at t = 0
  obstacles_.update(time_ns_, state_.payload.position_m);
  compute_stability_number();
  // Substeps from the stability number: the fewest that bring it to kSubstepTarget
  // (1 for every default team: then a step is exactly the single-step scheme).
  if (config.substeps < 0) throw std::invalid_argument("sim.substeps must be >= 0 (0: automatic)");
  substeps_ = config.substeps > 0 ? config.substeps : 1;
  const auto number_at = [this](int s) {
    const double k = static_cast<double>(s);
    return stability_.grasp_stiffness / (k * k) + stability_.grasp_damping / k;
  };
  while (config.substeps == 0 && number_at(substeps_) > kSubstepTarget && substeps_ < kMaxSubsteps)
    ++substeps_;
  if (config.substeps == 0 && number_at(substeps_) > kSubstepTarget)
    throw std::invalid_argument(
        "sim: the grasp (sim.grasp.*) is too stiff for the payload's inertia even at " +
        std::to_string(kMaxSubsteps) + " substeps of sim.step_s (stability number " +
        std::to_string(stability_number_) + " per step)");
  h_sub_ = h_ / static_cast<double>(substeps_);
  rotor_blend_ = 1.0 - std::exp(-h_sub_ / params_.rotor_time_constant_s);
  substep_number_ = number_at(substeps_);
}

std::size_t Simulator::index(int agent_id) const {
  if (agent_id < 1 || agent_id > n_) throw std::out_of_range("sim: agent id must be 1..N");
  return static_cast<std::size_t>(agent_id - 1);
}

CommandResult Simulator::apply_command(int agent_id, const RotorVector& rotor_speed_cmd_rad_s,
                                       const ArmCommand& arm_command) {
  if (agent_id < 1 || agent_id > n_) return CommandResult::kUnknownAgent;
  const int k = params_.rotor_count;
  const int dof = params_.arm_dof;
  if (!rotor_speed_cmd_rad_s.head(k).allFinite() || !arm_command.value.head(dof).allFinite() ||
      !arm_command.feedforward_nm.head(dof).allFinite())
    return CommandResult::kNonFinite;
  const auto iu = static_cast<std::size_t>(agent_id - 1);
  rotor_cmd_[iu].setZero();
  rotor_cmd_[iu].head(k) = rotor_speed_cmd_rad_s.head(k)
                               .cwiseMax(params_.omega_min_rad_s)
                               .cwiseMin(params_.omega_max_rad_s);
  arm_cmd_[iu] = arm_command;
  return CommandResult::kOk;
}

void Simulator::evaluate_loads(const SimState& s, Scratch& w) const {
  w.payload_rotation = s.payload.orientation.toRotationMatrix();
  const ArmConfig& arm = config_.arm;
  const int dof = params_.arm_dof;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    compute_kinematics(params_, s.agents[iu], w.kin[iu]);
    w.grasp[iu] = evaluate_grasp(config_.grasp, initial_.grasps[iu], s.payload, w.payload_rotation,
                                 w.kin[iu]);
    w.on_payload[iu] = w.grasp[iu].on_payload;
  }
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const AgentState& a = s.agents[iu];
    AgentLoads& l = w.loads[iu];
    l.body_force_n = config_.body_drag_n_s_per_m * (wind_velocity_ - a.body.velocity_mps);
    double factor = 1.0;
    if (config_.downwash.enabled) {
      for (int j = 0; j < n_; ++j)
        if (j != i)
          factor *= downwash_thrust_factor(config_.downwash, wake_radius_m_, tan_spread_,
                                           s.agents[static_cast<std::size_t>(j)].body.position_m,
                                           a.body.position_m);
    }
    double thrust = 0.0;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    for (int r = 0; r < params_.rotor_count; ++r) {
      const auto ru = static_cast<std::size_t>(r);
      const double w2 = a.rotor_speed_rad_s[r] * a.rotor_speed_rad_s[r];
      const double t_r = factor * params_.k_f * w2;
      thrust += t_r;
      torque.x() += params_.rotor_position_m[ru].y() * t_r;
      torque.y() -= params_.rotor_position_m[ru].x() * t_r;
      torque.z() -= params_.rotor_spin[ru] * params_.k_m * w2;
    }
    l.rotor_force_n = Eigen::Vector3d(0.0, 0.0, thrust);
    l.rotor_torque_nm = torque;
    const ArmCommand& cmd = arm_cmd_[iu];
    l.joint_torque_nm.setZero();
    l.joint_damping_nm_s_per_rad.setZero();
    for (int j = 0; j < dof; ++j) {
      const double q = a.joint_rad[j];
      const double qd = a.joint_rate_rad_s[j];
      double actuator = 0.0;
      double damping = arm.joint_viscous_damping_nm_s_per_rad;
      if (cmd.mode == ArmCommandMode::kPosition) {
        actuator = arm.servo_kp_nm_per_rad * (cmd.value[j] - q) - arm.servo_kd_nm_s_per_rad * qd +
                   a.servo_integral_nm[j] + cmd.feedforward_nm[j];
      } else {
        actuator = cmd.value[j];
      }
      const double limited = std::clamp(actuator, -arm.torque_limit_nm, arm.torque_limit_nm);
      // The servo's kd acts (and is taken implicitly) only while it is not saturated.
      if (cmd.mode == ArmCommandMode::kPosition && limited == actuator)
        damping += arm.servo_kd_nm_s_per_rad;
      double passive = -arm.joint_viscous_damping_nm_s_per_rad * qd;
      if (q > params_.joint_max_rad[j] || q < params_.joint_min_rad[j]) {
        const double edge =
            q > params_.joint_max_rad[j] ? params_.joint_max_rad[j] : params_.joint_min_rad[j];
        passive -=
            arm.limit_stiffness_nm_per_rad * (q - edge) + arm.limit_damping_nm_s_per_rad * qd;
        damping += arm.limit_damping_nm_s_per_rad;
      }
      l.joint_torque_nm[j] = limited + passive;
      l.joint_damping_nm_s_per_rad[j] = damping;
    }
    l.end_effector.force_n = -w.on_payload[iu].force_n;
    l.end_effector.torque_nm = -w.on_payload[iu].torque_nm;
  }
}

Vector6d Simulator::payload_acceleration(const SimState& s, const Scratch& w) const {
  const RigidBodyState& p = s.payload;
  const double m = scenario_.payload.mass_kg;
  const Eigen::Vector3d& inertia = scenario_.payload.inertia_kgm2;
  Eigen::Vector3d force(0.0, 0.0, -m * config_.gravity_mps2);
  force += config_.payload_drag_n_s_per_m * (wind_velocity_ - p.velocity_mps);
  Eigen::Vector3d torque_w = Eigen::Vector3d::Zero();
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Eigen::Vector3d r_w = w.payload_rotation * initial_.grasps[iu].offset_m;
    force += w.on_payload[iu].force_n;
    torque_w += r_w.cross(w.on_payload[iu].force_n) + w.on_payload[iu].torque_nm;
  }
  const Eigen::Vector3d& om = p.angular_velocity_rad_s;
  const Eigen::Vector3d torque_b = w.payload_rotation.transpose() * torque_w -
                                   om.cross(Eigen::Vector3d(inertia.cwiseProduct(om)));
  Vector6d acc;
  acc.head<3>() = force / m;
  acc.tail<3>() = torque_b.cwiseQuotient(inertia);
  return acc;
}

AdvanceResult Simulator::step() {
  if (diverged_) return AdvanceResult::kDiverged;
  bool finite = true;
  for (int k = 0; k < substeps_ && finite; ++k) finite = integrate(h_sub_);
  wind_.step();
  wind_velocity_ = wind_.velocity_mps();
  time_ns_ += step_ns_;
  ++steps_;
  if (!finite) {
    diverged_ = true;
    return AdvanceResult::kDiverged;
  }
  mocap_.on_step(time_ns_, state_);
  obstacles_.update(time_ns_, state_.payload.position_m);
  return AdvanceResult::kOk;
}

bool Simulator::integrate(double h) {
  evaluate_loads(state_, scratch_);
  std::copy_n(scratch_.grasp.begin(), n_, grasp_.begin());
  internal_ = projector_.project(scratch_.payload_rotation, scratch_.on_payload);
  const int dof = params_.arm_dof;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    compute_acceleration(params_, state_.agents[iu], scratch_.kin[iu], scratch_.loads[iu],
                         config_.gravity_mps2, h, acc_[iu]);
  }
  const Vector6d acc_o = payload_acceleration(state_, scratch_);

  // Semi-implicit Euler: velocities from the accelerations, then poses from the new velocities.
  bool finite = true;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    AgentState& a = state_.agents[iu];
    const GeneralizedVector& acc = acc_[iu];
    if (arm_cmd_[iu].mode == ArmCommandMode::kPosition) {
      for (int j = 0; j < dof; ++j) {
        const double lim = config_.arm.servo_integral_limit_nm;
        a.servo_integral_nm[j] =
            std::clamp(a.servo_integral_nm[j] + h * config_.arm.servo_ki_nm_per_rad_s *
                                                    (arm_cmd_[iu].value[j] - a.joint_rad[j]),
                       -lim, lim);
      }
    }
    a.body.velocity_mps += h * acc.head<3>();
    a.body.angular_velocity_rad_s += h * acc.segment<3>(3);
    a.joint_rate_rad_s.head(dof) += h * acc.segment(6, dof);
    a.body.position_m += h * a.body.velocity_mps;
    detail::integrate_body_rotation(a.body.orientation, h * a.body.angular_velocity_rad_s);
    a.joint_rad.head(dof) += h * a.joint_rate_rad_s.head(dof);
    a.rotor_speed_rad_s += rotor_blend_ * (rotor_cmd_[iu] - a.rotor_speed_rad_s);
    finite = finite && finite_body(a.body) && a.joint_rad.allFinite();
  }
  RigidBodyState& p = state_.payload;
  p.velocity_mps += h * acc_o.head<3>();
  p.angular_velocity_rad_s += h * acc_o.tail<3>();
  p.position_m += h * p.velocity_mps;
  detail::integrate_body_rotation(p.orientation, h * p.angular_velocity_rad_s);
  return finite && finite_body(p);
}

AdvanceResult Simulator::advance(double dt_s) {
  const double ns = dt_s * 1e9;
  if (!std::isfinite(ns) || ns < 0.0) return AdvanceResult::kNotMultipleOfStep;
  const std::int64_t steps = std::llround(ns / static_cast<double>(step_ns_));
  if (std::abs(static_cast<double>(steps * step_ns_) - ns) > 1.0)
    return AdvanceResult::kNotMultipleOfStep;
  for (std::int64_t k = 0; k < steps; ++k) {
    const AdvanceResult r = step();
    if (r != AdvanceResult::kOk) return r;
  }
  return diverged_ ? AdvanceResult::kDiverged : AdvanceResult::kOk;
}

AgentKinematics Simulator::kinematics(int agent_id) const {
  AgentKinematics k;
  compute_kinematics(params_, state_.agents[index(agent_id)], k);
  return k;
}

double Simulator::max_rotor_speed_ratio() const {
  double m = 0.0;
  for (int i = 0; i < n_; ++i)
    m = std::max(m, state_.agents[static_cast<std::size_t>(i)]
                        .rotor_speed_rad_s.head(params_.rotor_count)
                        .maxCoeff());
  return m / params_.omega_max_rad_s;
}

void Simulator::set_state(const SimState& s) {
  if (s.agent_count != n_) throw std::invalid_argument("sim: set_state with another agent count");
  state_ = s;
  diverged_ = false;
}

AgentDynamicsTerms Simulator::agent_dynamics(int agent_id) const {
  const std::size_t iu = index(agent_id);
  Scratch w;
  evaluate_loads(state_, w);
  return compute_dynamics_terms(params_, state_.agents[iu], w.kin[iu], w.loads[iu],
                                config_.gravity_mps2);
}

Vector6d Simulator::payload_acceleration() const {
  Scratch w;
  evaluate_loads(state_, w);
  return payload_acceleration(state_, w);
}

double Simulator::mechanical_energy_j() const {
  Scratch w;
  evaluate_loads(state_, w);
  const double g = config_.gravity_mps2;
  double e = 0.0;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    e += kinetic_energy_j(params_, state_.agents[iu], w.kin[iu]);
    e += params_.total_mass_kg * g *
         sim::centre_of_mass_m(params_, state_.agents[iu], w.kin[iu]).z();
    e += w.grasp[iu].potential_energy_j;
  }
  const RigidBodyState& p = state_.payload;
  const double m = scenario_.payload.mass_kg;
  e += 0.5 * m * p.velocity_mps.squaredNorm() +
       0.5 * p.angular_velocity_rad_s.dot(Eigen::Vector3d(
                 scenario_.payload.inertia_kgm2.cwiseProduct(p.angular_velocity_rad_s))) +
       m * g * p.position_m.z();
  return e;
}

Eigen::Vector3d Simulator::linear_momentum() const {
  Eigen::Vector3d l = scenario_.payload.mass_kg * state_.payload.velocity_mps;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    AgentKinematics k;
    compute_kinematics(params_, state_.agents[iu], k);
    l += sim::linear_momentum(params_, state_.agents[iu], k);
  }
  return l;
}

Eigen::Vector3d Simulator::angular_momentum() const {
  const RigidBodyState& p = state_.payload;
  Eigen::Vector3d h = scenario_.payload.mass_kg * p.position_m.cross(p.velocity_mps) +
                      p.orientation.toRotationMatrix() *
                          scenario_.payload.inertia_kgm2.cwiseProduct(p.angular_velocity_rad_s);
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    AgentKinematics k;
    compute_kinematics(params_, state_.agents[iu], k);
    h += sim::angular_momentum(params_, state_.agents[iu], k);
  }
  return h;
}

Eigen::Vector3d Simulator::centre_of_mass_m() const {
  const double m_o = scenario_.payload.mass_kg;
  Eigen::Vector3d acc = m_o * state_.payload.position_m;
  double mass = m_o;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    AgentKinematics k;
    compute_kinematics(params_, state_.agents[iu], k);
    acc += params_.total_mass_kg * sim::centre_of_mass_m(params_, state_.agents[iu], k);
    mass += params_.total_mass_kg;
  }
  return acc / mass;
}

void Simulator::compute_stability_number() {
  // Compliance of the 6N grasp coordinates (EE relative to grasp frame) at the initial
  // state: C = blockdiag(J_i M_i^-1 J_i^T) + J_o M_o^-1 J_o^T.
  const int dim = 6 * n_;
  const int dof = 6 + params_.arm_dof;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(dim, dim);
  Eigen::MatrixXd jo = Eigen::MatrixXd::Zero(dim, 6);
  const Eigen::Matrix3d r_o = state_.payload.orientation.toRotationMatrix();
  double servo_rate = 0.0;  // largest kd * (M^-1)_qq: explicit damping of the servo
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const AgentKinematics& k = scratch_.kin[iu];
    const AgentDynamicsTerms t =
        compute_dynamics_terms(params_, state_.agents[iu], k, AgentLoads{}, config_.gravity_mps2);
    const Eigen::MatrixXd m = t.mass_matrix.topLeftCorner(dof, dof);
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, dof);
    j.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
    j.block<3, 3>(0, 3) = -k.rotation * detail::skew(k.ee_b);
    j.block(0, 6, 3, params_.arm_dof) = k.rotation * k.ee_jacobian_b.leftCols(params_.arm_dof);
    j.block<3, 3>(3, 3) = k.rotation;
    for (int q = 0; q < params_.arm_dof; ++q) j.block<3, 1>(3, 6 + q) = k.rotation.col(1);
    const Eigen::MatrixXd minv = m.llt().solve(Eigen::MatrixXd::Identity(dof, dof));
    c.block(6 * i, 6 * i, 6, 6) = j * minv * j.transpose();
    servo_rate = std::max(
        servo_rate,
        (config_.arm.servo_kd_nm_s_per_rad + config_.arm.joint_viscous_damping_nm_s_per_rad) *
            minv.bottomRightCorner(params_.arm_dof, params_.arm_dof).diagonal().maxCoeff());
    const Eigen::Vector3d r_w = r_o * initial_.grasps[iu].offset_m;
    jo.block<3, 3>(6 * i, 0) = Eigen::Matrix3d::Identity();
    jo.block<3, 3>(6 * i, 3) = -detail::skew(r_w) * r_o;
    jo.block<3, 3>(6 * i + 3, 3) = r_o;
  }
  Eigen::Matrix<double, 6, 6> mo_inv = Eigen::Matrix<double, 6, 6>::Zero();
  mo_inv.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / scenario_.payload.mass_kg;
  mo_inv.bottomRightCorner<3, 3>() = scenario_.payload.inertia_kgm2.cwiseInverse().asDiagonal();
  c += jo * mo_inv * jo.transpose();
  Eigen::VectorXd k_sqrt(dim);
  Eigen::VectorXd d_sqrt(dim);
  for (int i = 0; i < n_; ++i) {
    k_sqrt.segment<3>(6 * i).setConstant(std::sqrt(config_.grasp.stiffness_n_per_m));
    k_sqrt.segment<3>(6 * i + 3).setConstant(std::sqrt(config_.grasp.rot_stiffness_nm_per_rad));
    d_sqrt.segment<3>(6 * i).setConstant(std::sqrt(config_.grasp.damping_n_s_per_m));
    d_sqrt.segment<3>(6 * i + 3).setConstant(std::sqrt(config_.grasp.rot_damping_nm_s_per_rad));
  }
  const Eigen::MatrixXd kc = k_sqrt.asDiagonal() * c * k_sqrt.asDiagonal();
  const Eigen::MatrixXd dc = d_sqrt.asDiagonal() * c * d_sqrt.asDiagonal();
  const double w2 = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(kc).eigenvalues().maxCoeff();
  const double damp = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dc).eigenvalues().maxCoeff();
  stability_.grasp_stiffness = w2 * h_ * h_ / 4.0;
  stability_.grasp_damping = damp * h_ / 2.0;
  stability_.servo_damping = servo_rate * h_ / 2.0;  // explicit damping: c h < 2
  stability_.fastest_mode_rad_s = std::sqrt(w2);
  // The joint damping (servo kd, friction) is implicit in the step: reported, not limiting.
  stability_number_ = stability_.grasp_stiffness + stability_.grasp_damping;
}

}  // namespace coflow::sim
