#pragma once
// The dynamics simulator core: N aerial manipulators rigidly grasping one payload,
// stepped at a fixed rate with semi-implicit (symplectic) Euler, plus motion-capture and
// obstacle-sensing emulation. Pure: time comes in through advance(), no clock, no I/O;
// nothing is allocated after construction. Deterministic for a given SimConfig::seed.
//
// Driving loop (the process does this once per tick):
//   for each agent: sim.apply_command(id, rotor_speeds, arm_command);
//   sim.advance(tick_s);
//   while (sim.poll_mocap(frame)) publish(frame);
//   while (sim.poll_obstacles(det)) publish(det);
//   publish truth from sim.payload(), sim.agent(id), sim.internal_force_norm_n(), ...
//
// Agent ids are 1..N (as on the wire); mocap body ids are 0 (payload) and 1..N.

#include <array>

#include "coflow/scenario/scenario.hpp"
#include "coflow/sim/agent_model.hpp"
#include "coflow/sim/environment.hpp"
#include "coflow/sim/grasp.hpp"
#include "coflow/sim/initial_state.hpp"
#include "coflow/sim/mocap_emulator.hpp"
#include "coflow/sim/obstacle_sensor.hpp"
#include "coflow/sim/sim_config.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

class Simulator {
 public:
  // Starts from make_initial_condition() with every agent commanded its hover inputs.
  // Throws std::invalid_argument for a config that does not fit the scenario.
  Simulator(const scenario::Scenario& scenario, const SimConfig& config);

  int agent_count() const { return n_; }

  // Rotor speeds are clamped to [omega_min, omega_max]; entries past rotor_count and
  // joints past arm_dof are ignored. Holds until the next call.
  CommandResult apply_command(int agent_id, const RotorVector& rotor_speed_cmd_rad_s,
                              const ArmCommand& arm_command);

  // Integrates dt_s (a whole number of steps, e.g. one lockstep tick). kDiverged is
  // sticky: once the state is non-finite, nothing more is integrated.
  AdvanceResult advance(double dt_s);
  // Exactly one step of step_s: substeps() semi-implicit Euler substeps of step_s /
  // substeps() (1 for every default team), then wind, mocap and obstacle sensing once.
  AdvanceResult step();

  // Sensors (call after advance; each returns false when nothing more is ready).
  bool poll_mocap(MocapFrame& out) { return mocap_.poll(time_ns_, out); }
  bool poll_obstacles(ObstacleDetection& out) { return obstacles_.poll(out); }

  // --- truth ---------------------------------------------------------------------
  std::int64_t time_ns() const { return time_ns_; }  // [ns] sim time since start
  double time_s() const { return 1e-9 * static_cast<double>(time_ns_); }
  std::uint64_t step_count() const { return steps_; }
  double step_s() const { return 1e-9 * static_cast<double>(step_ns_); }
  bool diverged() const { return diverged_; }

  const SimState& state() const { return state_; }
  const RigidBodyState& payload() const { return state_.payload; }
  const AgentState& agent(int agent_id) const { return state_.agents[index(agent_id)]; }
  AgentKinematics kinematics(int agent_id) const;  // end-effector pose etc., current state

  // Grasp of the last integration step (evaluated at its start): wrench on the payload
  // at the grasp point [world], constraint error, stored energy.
  const GraspEval& grasp(int agent_id) const { return grasp_[index(agent_id)]; }
  const InternalForceProjector::Result& internal() const { return internal_; }
  double internal_force_norm_n() const { return internal_.force_norm_n; }
  double internal_torque_norm_nm() const { return internal_.torque_norm_nm; }
  double max_rotor_speed_ratio() const;  // max over agents and rotors of omega / omega_max

  // --- model access (tests, comparison with agent/core, the process) ---------------
  const AgentParams& params() const { return params_; }
  const InitialCondition& initial_condition() const { return initial_; }
  const HoverInputs& hover(int agent_id) const { return initial_.hover[index(agent_id)]; }
  const Eigen::Vector3d& wind_mps() const { return wind_velocity_; }
  const MocapEmulator& mocap() const { return mocap_; }

  // Replaces the integrated state (agent_count must match); sensors and RNG streams keep
  // going. For tests and for starting a run from a recorded state.
  void set_state(const SimState& s);

  // Agent's M, b, g, Q and udot at the current state under the current commands and
  // grasp wrenches (gust and downwash as they stand now).
  AgentDynamicsTerms agent_dynamics(int agent_id) const;
  // Payload acceleration [v_dot (world, m/s^2); omega_dot (body, rad/s^2)] at the current state.
  Vector6d payload_acceleration() const;

  // Totals over agents and payload (world frame, about the world origin).
  double mechanical_energy_j() const;  // kinetic + grasp springs + gravity (z = 0 reference)
  Eigen::Vector3d linear_momentum() const;
  Eigen::Vector3d angular_momentum() const;
  Eigen::Vector3d centre_of_mass_m() const;

  // Stability of the explicit step for the stiffest grasp mode at the initial state:
  // ((w h)^2 + 2 c h) / 4, with w^2 and c the largest eigenvalues of K C and D C
  // (C: compliance of the grasp points). Symplectic Euler needs it below 1.
  // stability_number(): for h = step_s (one substep); substep_stability_number(): for the
  // substep actually integrated, h = step_s / substeps(), which is <= kSubstepTarget
  // unless SimConfig::substeps forces the count.
  static constexpr double kSubstepTarget = 0.5;  // half the limit: margin for arm poses
  static constexpr int kMaxSubsteps = 1000;      // beyond: the constructor refuses
  double stability_number() const { return stability_number_; }
  double substep_stability_number() const { return substep_number_; }
  int substeps() const { return substeps_; }
  struct StabilityBreakdown {
    double grasp_stiffness{0.0};     // (w_max h)^2 / 4, h = step_s
    double grasp_damping{0.0};       // c_max h / 2, h = step_s
    double servo_damping{0.0};       // (kd + friction) max(M^-1)_qq h / 2, if it were explicit
    double fastest_mode_rad_s{0.0};  // w_max of the grasp springs
  };
  const StabilityBreakdown& stability_breakdown() const { return stability_; }

 private:
  struct Scratch {
    std::array<AgentKinematics, kMaxAgents> kin;
    std::array<GraspEval, kMaxAgents> grasp;
    std::array<Wrench, kMaxAgents> on_payload;
    std::array<AgentLoads, kMaxAgents> loads;
    Eigen::Matrix3d payload_rotation;
  };

  std::size_t index(int agent_id) const;
  void evaluate_loads(const SimState& s, Scratch& w) const;
  Vector6d payload_acceleration(const SimState& s, const Scratch& w) const;
  void compute_stability_number();
  bool integrate(double h);  // one semi-implicit Euler substep of h; false: non-finite state

  scenario::Scenario scenario_;
  SimConfig config_;
  int n_;
  AgentParams params_;
  InitialCondition initial_;
  InternalForceProjector projector_;
  std::int64_t step_ns_;
  double h_;                 // [s] step
  int substeps_{1};          // integration substeps per step
  double h_sub_{0.0};        // [s] h_ / substeps_
  double rotor_blend_{0.0};  // 1 - exp(-h_sub / tau_rotor): exact first-order lag per substep
  double wake_radius_m_;
  double tan_spread_;

  SimState state_;
  std::array<RotorVector, kMaxAgents> rotor_cmd_{};
  std::array<ArmCommand, kMaxAgents> arm_cmd_{};
  Eigen::Vector3d wind_velocity_{Eigen::Vector3d::Zero()};

  Scratch scratch_;
  std::array<GraspEval, kMaxAgents> grasp_{};
  InternalForceProjector::Result internal_;
  std::array<GeneralizedVector, kMaxAgents> acc_{};

  Wind wind_;
  MocapEmulator mocap_;
  ObstacleSensor obstacles_;
  std::int64_t time_ns_{0};
  std::uint64_t steps_{0};
  bool diverged_{false};
  double stability_number_{0.0};
  double substep_number_{0.0};
  StabilityBreakdown stability_;
};

}  // namespace coflow::sim
