#pragma once
// Simulator-only settings (the physical world comes from coflow::scenario::Scenario).
// Every member has a documented default; the process reads them from the `sim:` YAML
// section (docs/sim.md lists the keys). Units are SI, angles in radians.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace coflow::sim {

// Motion-capture emulation (the paper's Vicon ran at 100 Hz).
struct MocapConfig {
  double rate_hz{100.0};                    // [Hz] frame rate; period must be >= step_s
  double position_noise_std_m{0.0005};      // [m] white Gaussian noise per axis
  double orientation_noise_std_rad{0.002};  // [rad] white Gaussian rotation-vector noise per axis
  double latency_s{0.005};                  // [s] exposure -> availability, constant part
  double latency_jitter_std_s{0.0};         // [s] Gaussian jitter added to the latency (>= 0 kept)
  double drop_probability{0.0};             // [-] a whole frame is lost (frame number skips)
  double occlusion_probability{0.0};        // [-] one body in a frame is invalid (stale pose)
};

// Uniform wind field: mean plus Ornstein-Uhlenbeck gusts (seeded), acting through the
// linear drag coefficients below.
struct WindConfig {
  Eigen::Vector3d mean_mps{0.0, 0.0, 0.0};  // [m/s; world]
  double gust_std_mps{0.0};                 // [m/s] stationary std per axis; 0 = no gusts
  double gust_time_constant_s{2.0};         // [s] correlation time of the gusts
};

// Thrust lost by an agent that flies in another agent's rotor wake (below it).
struct DownwashConfig {
  bool enabled{true};
  double max_thrust_loss{0.3};  // [-] fraction of thrust lost right under another agent
  double wake_radius_m{-1.0};   // [m] wake radius at the rotor plane; < 0: team.robot_radius
  double spread_rad{0.15};      // [rad] half-angle by which the wake widens downwards
  double decay_length_m{1.5};   // [m] e-folding length of the loss with the height gap
};

// Rigid grasp modelled as a stiff 6-DOF spring-damper between each end-effector frame
// and its grasp frame on the payload (docs/sim.md explains the choice).
struct GraspConfig {
  double stiffness_n_per_m{5000.0};       // [N/m]
  double damping_n_s_per_m{10.0};         // [N s/m]
  double rot_stiffness_nm_per_rad{20.0};  // [N m/rad]
  double rot_damping_nm_s_per_rad{0.1};   // [N m s/rad]
};

// Arm joint actuators. Position commands go through a PID servo (like a hobby or
// Dynamixel servo's internal loop); torque commands are applied directly. Both saturate.
struct ArmConfig {
  double servo_kp_nm_per_rad{20.0};                  // [N m/rad]
  double servo_ki_nm_per_rad_s{40.0};                // [N m/(rad s)]
  double servo_kd_nm_s_per_rad{0.5};                 // [N m s/rad]
  double servo_integral_limit_nm{3.0};               // [N m] anti-windup clamp of the integral term
  double torque_limit_nm{5.0};                       // [N m] actuator saturation
  double joint_armature_kgm2{1e-4};                  // [kg m^2] reflected rotor inertia per joint
  double joint_viscous_damping_nm_s_per_rad{0.005};  // [N m s/rad] joint friction
  double limit_stiffness_nm_per_rad{50.0};           // [N m/rad] soft end stop beyond joint limits
  double limit_damping_nm_s_per_rad{0.5};  // [N m s/rad] end-stop damping (only beyond limits)
};

struct SimConfig {
  double step_s{0.001};                   // [s] fixed integration step (1 kHz); <= 0.001
  std::uint64_t seed{1};                  // RNG seed (wind, mocap); same seed -> same truth
  double gravity_mps2{9.81};              // [m/s^2] magnitude, along -z world
  double body_drag_n_s_per_m{0.3};        // [N s/m] linear drag on each multirotor body
  double payload_drag_n_s_per_m{0.05};    // [N s/m] linear drag on the payload
  double initial_payload_yaw_rad{0.0};    // [rad] payload (and team) heading at start
  std::vector<double> initial_joint_rad;  // [rad] arm pose at start; empty = all zero (arm down)
  // Integration substeps per step_s. 0 (default): the fewest that keep the grasp's
  // stability number at or below Simulator::kSubstepTarget (1 for every default team);
  // > 0 forces the count (tests of the stability analysis, benchmarks).
  int substeps{0};
  MocapConfig mocap;
  WindConfig wind;
  DownwashConfig downwash;
  GraspConfig grasp;
  ArmConfig arm;
};

}  // namespace coflow::sim
