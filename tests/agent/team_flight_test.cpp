// Where the internal force of a team comes from: the planner core, N agent cores and the
// simulator core flown in one loop without DDS, as the lockstep run does it (200 Hz
// control; every agent sees its peers' targets of the tick before; obstacles sensed from
// the desired centroid, known the tick after; agents fed the simulator's onboard truth).
// Over multi_obstacle_k35's course with every default it reproduces `coflow run --clock
// lockstep` of the same scenario (N = 3: 1.446 N, N = 4: 3.317 N internal force peak).
//
// The grasp wrench on the payload is k (p_ee - p_g) + d (v_ee - v_g) per grasp, so its
// internal part (null space of the grasp map) is k times the internal part of the
// stretches p_ee - p_g plus the damping's. A stretch field is
//   (x_d - p_g)      the agents' formation targets against the payload's grasp points
// - (x_d - p_ee)     each agent's end-effector error,
// so the internal force is either asked for (the N targets are not a rigid copy of the
// payload's polygon) or made by the control (the end-effectors miss their targets in a
// non-rigid pattern). Logged at the peak of the internal force: both fields' internal
// parts [m] (projected like forces), the grasp twist (end-effector frame against the
// payload), the agents' and the payload's tilt.
//
// What it shows (docs/sim.md, "Teams"): the targets stay a rigid, level polygon (their
// one-tick lag is not it: left as published, not carried over the tick, they change the
// force by a few per cent), while the plate tilts
// by about half the agents' tilt. The arms pitch about body y only, so an end-effector
// rolls with its multirotor; the grasp's rotational spring k_r turns the plate with the
// end-effectors and the agents' position loops, which hold their grasp points level,
// push back: an internal force that scales with k_r. A bar (N = 2) rolls freely about
// its own axis, which is where the end-effectors roll, so two agents do not see it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/carry_forward.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/planner/planner.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::agent {
namespace {

ControlState state_from_sim(const sim::AgentState& a, int dof) {
  ControlState s;
  s.position_m = a.body.position_m;
  s.velocity_mps = a.body.velocity_mps;
  s.rotation = a.body.orientation.toRotationMatrix();
  s.angular_velocity_rad_s = a.body.angular_velocity_rad_s;
  s.joints_rad = a.joint_rad.head(dof);
  s.joint_rates_rad_s = a.joint_rate_rad_s.head(dof);
  return s;
}

// deploy/scenarios/multi_obstacle_k35.yaml with N agents and the payload that follows it.
scenario::Scenario k35(int agents) {
  scenario::Scenario s;
  s.name = "multi-obstacle-k35";
  s.start_m = {0.0, 0.0};
  s.goal_m = {14.0, 0.0};
  s.altitude_m = 1.0;
  s.constraints.v_max_mps = 0.8;
  s.constraints.kappa_max_per_m = 3.5;
  s.obstacles = {{{3.0, 0.1}, 0.3}, {{7.0, -1.0}, 0.35}, {{11.0, 0.0}, 0.3}};
  s.sensing_range_m = 2.0;
  s.team.agents = agents;
  s.team.grasp_distance_m = 1.2;
  s.team.robot_radius_m = 0.3;
  s.payload = scenario::default_payload(s.team);
  return s;
}

// tests/system/team_course.yaml with N agents: two obstacles, 9 m, grasp distance 1 m.
scenario::Scenario team_course(int agents) {
  scenario::Scenario s;
  s.name = "team-course";
  s.start_m = {0.0, 0.0};
  s.goal_m = {9.0, 0.0};
  s.altitude_m = 1.0;
  s.constraints.v_max_mps = 0.8;
  s.constraints.kappa_max_per_m = 2.5;
  s.obstacles = {{{2.5, 0.2}, 0.3}, {{6.5, -0.3}, 0.3}};
  s.sensing_range_m = 3.0;
  s.team.agents = agents;
  s.team.grasp_distance_m = 1.0;
  s.team.robot_radius_m = 0.3;
  s.payload = scenario::default_payload(s.team);
  return s;
}

struct Flight {
  bool arrived{false};
  double time_s{0.0};
  planner::Status status{planner::Status::kStarting};
  double max_internal_n{0.0};  // simulator, after each tick
  double max_tracking_m{0.0};  // payload xy to the setpoint
  double max_speed_mps{0.0};   // payload xy
  double max_rotor_ratio{0.0};
  double max_accounting_n{0.0};  // | k S + d Sdot |_int - internal force
  // At the peak of the internal force:
  double peak_t_s{0.0};
  double peak_target_shape_m{0.0};  // internal part of x_d - p_g
  double peak_ee_error_m{0.0};      // internal part of x_d - p_ee
  double peak_stretch_m{0.0};       // internal part of p_ee - p_g
  double peak_spring_n{0.0};        // k x that
  double peak_damping_n{0.0};       // d x internal part of v_ee - v_g
  double peak_twist_rad{0.0};       // largest grasp rotation error (EE frame vs payload)
  double peak_body_tilt_rad{0.0};   // largest agent tilt
  double peak_accel_mps2{0.0};      // setpoint acceleration, horizontal
  double peak_payload_tilt_rad{0.0};
  // Root mean square over the run.
  double rms_internal_n{0.0};
  double rms_target_shape_m{0.0};
  double rms_ee_error_m{0.0};
};

struct Options {
  int agents{2};
  // Each peer's target of the tick before as it was published, not moved on by the
  // setpoint velocity times dt as the agent node carries it: isolates the share of the
  // one-tick lag.
  bool peers_as_published{false};
  double rot_stiffness_scale{1.0};  // the grasp's rotational stiffness k_r times this
  // The agents' model of their payload share: c_i J_o at the end-effector times this.
  double agent_share_inertia_scale{1.0};
  bool hover{false};  // hold the start instead of flying the planner's path
  double duration_s{60.0};
  bool team_course{false};  // tests/system/team_course.yaml instead of multi_obstacle_k35
  int follow_roll{-1};      // grasp_follows_roll: -1 as make_agent_config, 0 off, 1 on
  // > 0: the agents' model carries c_i J_o times this at the end-effector (paper (4), the
  // share before the plate dropped it), whatever make_agent_config says.
  double explicit_share_inertia_scale{0.0};
  bool pole{false};  // the team course's second obstacle a pole of 0.05 m (team_test.cpp)
  int jerk_ff{-1};   // gains.jerk_feedforward: -1 as make_agent_config, 0 off, 1 on
  // >= 0: the lateral position gain (across the heading) this times the forward one,
  // whatever make_agent_config says (it gives a plate 0.6, a bar 1).
  double lateral_gain_scale{-1.0};
  // Agent `stale_agent` (1-based; 0 none) gets no new state for `stale_s` from `stale_from_s`
  // (its onboard stream late, as a thread woken late on the wall clock): it goes on cycling
  // with the last one, carried to now (carry_state) if `carry_stale`, else as it was.
  int stale_agent{0};
  double stale_from_s{0.0};
  double stale_s{0.0};
  bool carry_stale{false};
  // Agent `late_agent` (1-based; 0 none) does not cycle for `late_s` from `late_from_s`
  // (its thread not run, as one woken late on the wall clock): the simulator goes on
  // applying its last command and its peers carry its last target; its next cycle steps the
  // core by the interval it missed, at most 20 ms (the agent node's estimator clock).
  int late_agent{0};
  double late_from_s{0.0};
  double late_s{0.0};
};

Flight fly(const Options& opt) {
  const int agents = opt.agents;
  scenario::Scenario sc = opt.team_course ? team_course(agents) : k35(agents);
  if (opt.pole) sc.obstacles[1].radius_m = 0.05;
  sim::SimConfig sim_config;  // every default: mocap noise (unused here), downwash on
  sim_config.grasp.rot_stiffness_nm_per_rad *= opt.rot_stiffness_scale;
  sim::Simulator simulator(sc, sim_config);
  const double dt_s = 0.005;  // run.control_rate_hz 200
  planner::PlannerConfig pc = planner::planner_config_from(sc);
  pc.dt_s = dt_s;
  planner::Planner planner(pc);
  sim::ObstacleSensor sensor(sc.obstacles, sc.sensing_range_m);
  std::vector<std::unique_ptr<AgentCore>> cores;
  for (int i = 0; i < agents; ++i) {
    AgentConfig ac = make_agent_config(sc, i);
    ac.payload.inertia_kgm2 *= opt.agent_share_inertia_scale;
    if (opt.explicit_share_inertia_scale > 0.0) {
      ac.payload.inertia_kgm2 = (opt.explicit_share_inertia_scale / agents) *
                                Eigen::Matrix3d(sc.payload.inertia_kgm2.asDiagonal());
    }
    if (opt.follow_roll >= 0) ac.grasp_follows_roll = opt.follow_roll == 1;
    if (opt.jerk_ff >= 0) ac.gains.jerk_feedforward = opt.jerk_ff == 1;
    if (opt.lateral_gain_scale >= 0.0)
      ac.gains.position_kp_per_s2.y() = opt.lateral_gain_scale * ac.gains.position_kp_per_s2.x();
    cores.push_back(std::make_unique<AgentCore>(ac));
  }
  const int dof = sc.manipulator.arm_dof;
  const sim::InternalForceProjector projector(simulator.initial_condition().grasps, agents);
  std::array<Eigen::Vector3d, kMaxAgents> last_target{};
  ControlState stale_state;
  double stale_since_s = -1.0;
  std::vector<sim::RotorVector> last_w(static_cast<std::size_t>(agents), sim::RotorVector::Zero());
  std::vector<sim::ArmCommand> last_arm(static_cast<std::size_t>(agents));
  double late_since_s = -1.0;  // < 0: the late agent's cycles on time
  const double k = sim_config.grasp.stiffness_n_per_m;
  const double d = sim_config.grasp.damping_n_s_per_m;

  Flight f;
  double sum_f2 = 0.0;
  double sum_t2 = 0.0;
  double sum_e2 = 0.0;
  int samples = 0;
  const int max_ticks = static_cast<int>(std::lround(opt.duration_s / dt_s));
  for (int tick = 0; tick < max_ticks; ++tick) {
    sim::ObstacleDetection det;
    while (sensor.poll(det)) {
      const scenario::Obstacle& o = sc.obstacles[det.id];
      planner.add_obstacle(static_cast<int>(det.id), o.center_m,
                           scenario::inflated_radius_m(sc, o));
    }
    // As in a flight: the leader holds until every agent has answered nominal (released at
    // tick 2 in lockstep, docs/results.md), and a held planner stays on its start.
    planner.set_hold(tick < 2);
    planner::Setpoint sp = planner.step(dt_s);
    if (opt.hover) {
      sp.position_m = sc.start_m;
      sp.velocity_mps.setZero();
      sp.acceleration_mps2.setZero();
      sp.jerk_mps3.setZero();
    }
    // As sim/node: sensed from the desired centroid x_c^d of this tick, known next tick.
    sensor.update(simulator.time_ns(), Eigen::Vector3d(planner.desired_position_m().x(),
                                                       planner.desired_position_m().y(), 0.0));
    CentroidSetpoint c;
    c.position_m = Eigen::Vector3d(sp.position_m.x(), sp.position_m.y(), sc.altitude_m);
    c.velocity_mps = Eigen::Vector3d(sp.velocity_mps.x(), sp.velocity_mps.y(), 0.0);
    c.acceleration_mps2 = Eigen::Vector3d(sp.acceleration_mps2.x(), sp.acceleration_mps2.y(), 0.0);
    c.jerk_mps3 = Eigen::Vector3d(sp.jerk_mps3.x(), sp.jerk_mps3.y(), 0.0);
    std::array<Eigen::Vector3d, kMaxAgents> target{};
    for (int i = 0; i < agents; ++i) {
      AgentInput in;
      in.setpoint = c;
      in.state = state_from_sim(simulator.agent(i + 1), dof);
      const double now_s = simulator.time_s();
      if (i + 1 == opt.stale_agent && now_s >= opt.stale_from_s &&
          now_s < opt.stale_from_s + opt.stale_s) {
        if (stale_since_s < 0.0) {
          stale_state = in.state;
          stale_since_s = now_s;
        }
        in.state = stale_state;
        if (opt.carry_stale) carry_state(in.state, now_s - stale_since_s, 0.05);
      }
      for (int j = 0; j < agents; ++j) {
        in.peer_target_m[static_cast<std::size_t>(j)] =
            last_target[static_cast<std::size_t>(j)] +
            (opt.peers_as_published ? 0.0 : dt_s) * c.velocity_mps;
        in.peer_valid[static_cast<std::size_t>(j)] = tick > 0 && j != i;
      }
      if (tick == 0) cores[static_cast<std::size_t>(i)]->reset(in.state);
      double step_dt_s = dt_s;
      if (i + 1 == opt.late_agent) {
        const auto iu = static_cast<std::size_t>(i);
        if (now_s >= opt.late_from_s && now_s < opt.late_from_s + opt.late_s) {
          if (late_since_s < 0.0) late_since_s = now_s;
          target[iu] = last_target[iu] + dt_s * c.velocity_mps;
          EXPECT_EQ(simulator.apply_command(i + 1, last_w[iu], last_arm[iu]),
                    sim::CommandResult::kOk);
          continue;
        }
        if (late_since_s >= 0.0) {
          step_dt_s = std::min(0.02, now_s - late_since_s + dt_s);
          late_since_s = -1.0;
        }
      }
      const ActuatorCommand cmd = cores[static_cast<std::size_t>(i)]->step(in, step_dt_s);
      target[static_cast<std::size_t>(i)] = cmd.formation_target_m;
      sim::RotorVector w = sim::RotorVector::Zero();
      for (int r = 0; r < cmd.rotor_count; ++r)
        w[r] = cmd.rotor_speed_rad_s[static_cast<std::size_t>(r)];
      sim::ArmCommand arm;  // as sim/node maps the wire's command: servo target + feed-forward
      for (int j = 0; j < dof; ++j) {
        arm.value[j] = cmd.joint_position_rad[static_cast<std::size_t>(j)];
        arm.feedforward_nm[j] = cmd.joint_torque_nm[static_cast<std::size_t>(j)];
      }
      EXPECT_EQ(simulator.apply_command(i + 1, w, arm), sim::CommandResult::kOk);
      last_w[static_cast<std::size_t>(i)] = w;
      last_arm[static_cast<std::size_t>(i)] = arm;
    }
    last_target = target;
    if (simulator.advance(dt_s) != sim::AdvanceResult::kOk) {
      ADD_FAILURE() << "N = " << agents << ": the simulator diverged at t = " << simulator.time_s();
      break;
    }

    // Fields at the end of the tick, in the grasp order of the projector.
    const sim::RigidBodyState& p = simulator.payload();
    const Eigen::Matrix3d r_o = p.orientation.toRotationMatrix();
    const Eigen::Vector3d w_o = r_o * p.angular_velocity_rad_s;
    std::array<sim::Wrench, kMaxAgents> shape{};
    std::array<sim::Wrench, kMaxAgents> error{};
    std::array<sim::Wrench, kMaxAgents> stretch{};
    std::array<sim::Wrench, kMaxAgents> rate{};
    std::array<sim::Wrench, kMaxAgents> grasp{};
    for (int i = 0; i < agents; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const sim::AgentKinematics kin = simulator.kinematics(i + 1);
      const sim::GraspPoint& gp = simulator.initial_condition().grasps[iu];
      const Eigen::Vector3d r_w = r_o * gp.offset_m;
      const Eigen::Vector3d p_g = p.position_m + r_w;
      const Eigen::Vector3d v_g = p.velocity_mps + w_o.cross(r_w);
      shape[iu].force_n = target[iu] - p_g;
      error[iu].force_n = target[iu] - kin.ee_position_m;
      stretch[iu].force_n = kin.ee_position_m - p_g;
      rate[iu].force_n = kin.ee_velocity_mps - v_g;
      grasp[iu] = sim::evaluate_grasp(sim_config.grasp, gp, p, r_o, kin).on_payload;
    }
    const double internal_n = projector.project(r_o, grasp).force_norm_n;
    const double shape_m = projector.project(r_o, shape).force_norm_n;
    const double error_m = projector.project(r_o, error).force_norm_n;
    const double stretch_m = projector.project(r_o, stretch).force_norm_n;
    const double rate_mps = projector.project(r_o, rate).force_norm_n;
    // Linearity: k S + d Sdot is the grasp force field; its internal part is the force's.
    std::array<sim::Wrench, kMaxAgents> spring_plus_damper{};
    for (int i = 0; i < agents; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      spring_plus_damper[iu].force_n = k * stretch[iu].force_n + d * rate[iu].force_n;
      spring_plus_damper[iu].torque_nm = grasp[iu].torque_nm;
    }
    f.max_accounting_n =
        std::max(f.max_accounting_n,
                 std::abs(projector.project(r_o, spring_plus_damper).force_norm_n - internal_n));

    f.status = sp.status;
    f.time_s = simulator.time_s();
    const double tracking_m = (p.position_m.head<2>() - sp.position_m).norm();
    f.max_tracking_m = std::max(f.max_tracking_m, tracking_m);
    f.max_speed_mps = std::max(f.max_speed_mps, p.velocity_mps.head<2>().norm());
    f.max_rotor_ratio = std::max(f.max_rotor_ratio, simulator.max_rotor_speed_ratio());
    if (internal_n > f.max_internal_n) {
      f.max_internal_n = internal_n;
      f.peak_t_s = simulator.time_s();
      f.peak_target_shape_m = shape_m;
      f.peak_ee_error_m = error_m;
      f.peak_stretch_m = stretch_m;
      f.peak_spring_n = k * stretch_m;
      f.peak_damping_n = d * rate_mps;
      f.peak_twist_rad = 0.0;
      f.peak_body_tilt_rad = 0.0;
      for (int i = 1; i <= agents; ++i) {
        f.peak_twist_rad =
            std::max(f.peak_twist_rad,
                     sim::evaluate_grasp(
                         sim_config.grasp,
                         simulator.initial_condition().grasps[static_cast<std::size_t>(i - 1)], p,
                         r_o, simulator.kinematics(i))
                         .rotation_error_rad());
        const Eigen::Matrix3d rb = simulator.agent(i).body.orientation.toRotationMatrix();
        f.peak_body_tilt_rad =
            std::max(f.peak_body_tilt_rad, std::acos(std::clamp(rb(2, 2), -1.0, 1.0)));
      }
      f.peak_payload_tilt_rad = std::acos(std::clamp(r_o(2, 2), -1.0, 1.0));
      f.peak_accel_mps2 = sp.acceleration_mps2.norm();
    }
    sum_f2 += internal_n * internal_n;
    sum_t2 += shape_m * shape_m;
    sum_e2 += error_m * error_m;
    ++samples;
    if (!opt.hover && sp.status == planner::Status::kArrived &&
        (p.position_m.head<2>() - sc.goal_m).norm() < 0.1 &&
        p.velocity_mps.head<2>().norm() < 0.05) {
      f.arrived = true;
      break;
    }
  }
  f.rms_internal_n = std::sqrt(sum_f2 / samples);
  f.rms_target_shape_m = std::sqrt(sum_t2 / samples);
  f.rms_ee_error_m = std::sqrt(sum_e2 / samples);
  return f;
}

void print(int n, const char* what, const Flight& f) {
  std::printf(
      "N = %d, %s: %s at %.2f s (planner %s); internal force max %.3f N (rms %.3f), tracking "
      "%.3f m, speed %.4f m/s, rotor ratio %.3f\n"
      "  at the peak (t = %.2f s): spring %.3f N + damping %.3f N; internal part of target - grasp "
      "point %.2e m, of target - end-effector %.2e m, of the stretch %.2e m\n"
      "  at the peak: grasp twist %.4f rad, body tilt %.4f rad, payload tilt %.4f rad, setpoint "
      "acceleration %.3f m/s^2\n"
      "  rms: target shape %.2e m, end-effector error %.2e m; accounting error %.1e N\n",
      n, what, f.arrived ? "arrived" : "NOT arrived", f.time_s, planner::to_string(f.status),
      f.max_internal_n, f.rms_internal_n, f.max_tracking_m, f.max_speed_mps, f.max_rotor_ratio,
      f.peak_t_s, f.peak_spring_n, f.peak_damping_n, f.peak_target_shape_m, f.peak_ee_error_m,
      f.peak_stretch_m, f.peak_twist_rad, f.peak_body_tilt_rad, f.peak_payload_tilt_rad,
      f.peak_accel_mps2, f.rms_target_shape_m, f.rms_ee_error_m, f.max_accounting_n);
}

class TeamFlight : public ::testing::TestWithParam<int> {};

TEST_P(TeamFlight, InternalForceComesFromTheGraspTwistNotTheTargets) {
  const int n = GetParam();
  Options o;
  o.agents = n;
  // The agents as they were when this was measured: level grasp targets, c_i J_o at the
  // end-effector, the bar's lateral gain (the plate's fixes are TeamCourseFlight's).
  o.follow_roll = 0;
  if (n >= 3) o.explicit_share_inertia_scale = 1.0;
  o.lateral_gain_scale = 1.0;
  const Flight f = fly(o);
  o.peers_as_published = true;
  const Flight lagged = fly(o);
  o.peers_as_published = false;
  o.rot_stiffness_scale = 0.1;
  const Flight soft = fly(o);
  print(n, "every default (as the lockstep run)", f);
  print(n, "peers' targets as published (one tick old)", lagged);
  print(n, "grasp k_r / 10", soft);
  RecordProperty("max_internal_force_n", std::to_string(f.max_internal_n));
  RecordProperty("max_internal_force_soft_twist_n", std::to_string(soft.max_internal_n));
  RecordProperty("max_tracking_error_m", std::to_string(f.max_tracking_m));
  for (const Flight* x : {&f, &lagged, &soft}) {
    EXPECT_TRUE(x->arrived);
    // The accounting holds to rounding (forces of order 1 N).
    EXPECT_LT(x->max_accounting_n, 1e-9);
    // The peak is the spring's: the damping's share is small.
    EXPECT_LT(x->peak_damping_n, 0.05 * x->peak_spring_n);
  }
  // The targets' one-tick lag is not the source: with it the force stays what it is.
  EXPECT_GT(lagged.max_internal_n, 0.8 * f.max_internal_n);
  EXPECT_LT(lagged.max_internal_n, 1.2 * f.max_internal_n);
  // The grasp's rotational stiffness is: a tenth of it, under half the force.
  EXPECT_LT(soft.max_internal_n, 0.5 * f.max_internal_n);
  // A plate tilts with its end-effectors (by about half the agents' tilt), a bar does not.
  if (n >= 3) {
    EXPECT_GT(f.peak_payload_tilt_rad, 0.3 * f.peak_body_tilt_rad);
  } else {
    EXPECT_LT(f.peak_payload_tilt_rad, 0.1 * f.peak_body_tilt_rad);
  }
}

INSTANTIATE_TEST_SUITE_P(Teams, TeamFlight, ::testing::Values(2, 3, 4),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "N" + std::to_string(i.param);
                         });

// Eight agents holding the start: the simulator (plate of 2 kg, 1.1 kg m^2 in-plane)
// holds a closed-loop hover exactly when the agents' model carries no share of the plate's
// inertia at the end-effector. With the share (c_i J_o = 0.14 kg m^2 at each end-effector,
// paper (4)) the loop is unstable from rounding: logged, docs/sim.md "Teams" and the
// report to the lead (agent/core). N = 4 (0.03 kg m^2) hovers either way.
TEST(TeamHover, EightAgentsHoldTheStartWhenTheModelCarriesNoShareOfThePlatesInertia) {
  Options o;
  o.agents = 8;
  o.hover = true;
  o.duration_s = 2.0;
  o.explicit_share_inertia_scale = 1.0;  // paper (4)'s share, as before the plate dropped it
  const Flight with_share = fly(o);
  o.explicit_share_inertia_scale = 0.0;
  o.agent_share_inertia_scale = 0.0;
  const Flight without = fly(o);
  std::printf(
      "N = 8 hover, agents' model with c_i J_o: internal force max %.3f N, speed %.3f m/s\n"
      "N = 8 hover, without: internal force max %.3e N, speed %.3e m/s\n",
      with_share.max_internal_n, with_share.max_speed_mps, without.max_internal_n,
      without.max_speed_mps);
  RecordProperty("internal_force_with_share_n", std::to_string(with_share.max_internal_n));
  EXPECT_LT(without.max_internal_n, 1e-6);
  EXPECT_LT(without.max_speed_mps, 1e-6);
  EXPECT_LT(without.max_tracking_m, 1e-6);
  o.agents = 4;
  o.agent_share_inertia_scale = 1.0;
  const Flight four = fly(o);
  EXPECT_LT(four.max_internal_n, 1e-6);
  EXPECT_LT(four.max_tracking_m, 1e-6);
}

}  // namespace
}  // namespace coflow::agent

namespace coflow::agent {
namespace {

// The team course (tests/system/team_course.yaml) for N = 2..8: every default against
// the agents as they were before the plate's fixes (grasp targets held level, c_i J_o
// at the end-effector), and each fix alone.
class TeamCourseFlight : public ::testing::TestWithParam<int> {};

TEST_P(TeamCourseFlight, PlateTeamsFlyAsWellAsTwo) {
  const int n = GetParam();
  Options o;
  o.agents = n;
  o.team_course = true;
  const Flight f = fly(o);
  print(n, "team course, every default", f);
  Options bar_gain = o;
  bar_gain.lateral_gain_scale = 1.0;
  const Flight stiff = fly(bar_gain);
  Options two = o;
  two.agents = 2;
  const Flight bar = fly(two);
  if (n >= 3) {
    print(n, "team course, the bar's lateral gain", stiff);
    Options before = o;
    before.follow_roll = 0;
    before.lateral_gain_scale = 1.0;
    before.explicit_share_inertia_scale = 1.0;
    print(n, "team course, before (level targets, c_i J_o)", fly(before));
    Options level = o;
    level.follow_roll = 0;
    level.lateral_gain_scale = 1.0;
    print(n, "team course, level targets, no c_i J_o", fly(level));
  }
  const scenario::Scenario sc = team_course(n);
  const double weight_n = sc.payload.mass_kg * 9.81;
  RecordProperty("max_internal_force_n", std::to_string(f.max_internal_n));
  RecordProperty("max_tracking_error_m", std::to_string(f.max_tracking_m));
  EXPECT_TRUE(f.arrived);
  // Issue 12: internal force at most 10 % of the payload's weight, tracking within twice
  // two agents' (0.048 m here), the payload within v_max as closely as with two (0.813 m/s),
  // rotors within their limits.
  EXPECT_LE(f.max_internal_n, 0.1 * weight_n);
  EXPECT_LE(f.max_tracking_m, 2.0 * bar.max_tracking_m);
  EXPECT_LE(f.max_speed_mps, bar.max_speed_mps);
  EXPECT_LT(f.max_rotor_ratio, 1.0);
  if (n >= 3) {
    // The softer lateral gain is what brings a plate there: with the bar's (kp_y = kp_x)
    // the payload runs over two agents' speed (0.819-0.829 m/s) and the grasps squeeze more.
    EXPECT_GT(stiff.max_speed_mps, bar.max_speed_mps);
    EXPECT_GT(stiff.max_internal_n, 1.1 * f.max_internal_n);
  } else {
    EXPECT_EQ(stiff.max_speed_mps, f.max_speed_mps);  // a bar's gains are already equal
  }
}

// multi_obstacle_k35 (kappa_max 3.5, grasp distance 1.2 m), the harder turns: a plate keeps
// the payload within v_max as closely as two agents do on it (0.814 m/s) and squeezes it
// by at most 10 % of its weight. With the bar's lateral gain N = 4 ran at 0.858 m/s and
// 0.933 N (docs/results.md).
TEST(TeamK35Flight, PlateTeamsKeepThePayloadAsCloseToVmaxAsTwo) {
  Options o;
  o.agents = 2;
  const Flight bar = fly(o);
  print(2, "multi_obstacle_k35, every default", bar);
  EXPECT_TRUE(bar.arrived);
  for (const int n : {3, 4}) {
    o.agents = n;
    const Flight f = fly(o);
    print(n, "multi_obstacle_k35, every default", f);
    const scenario::Scenario sc = k35(n);
    EXPECT_TRUE(f.arrived);
    EXPECT_LE(f.max_internal_n, 0.1 * sc.payload.mass_kg * 9.81);
    EXPECT_LE(f.max_tracking_m, 2.0 * bar.max_tracking_m);
    EXPECT_LE(f.max_speed_mps, bar.max_speed_mps);
    EXPECT_LT(f.max_rotor_ratio, 1.0);
  }
}

// The bar (N = 2) with the jerk fed forward, which make_agent_config leaves off for it:
// with the joints' rate reference from the tilt's feed-forward rate it squeezes the bar
// less than without the feed-forward and tracks better (without that joint reference it
// tripled the force: 0.061 -> 0.222 N here, 0.127 -> 0.374 N on multi_obstacle_k35).
TEST(TeamCourseFlight, TheBarWithTheJerkFedForwardSqueezesLessAndTracksBetter) {
  Options o;
  o.agents = 2;
  o.team_course = true;
  const Flight off = fly(o);
  o.jerk_ff = 1;
  const Flight on = fly(o);
  print(2, "team course, the jerk fed forward", on);
  EXPECT_TRUE(on.arrived);
  EXPECT_LT(on.max_internal_n, off.max_internal_n);
  EXPECT_LT(on.max_tracking_m, 0.7 * off.max_tracking_m);
  EXPECT_LE(on.max_speed_mps, off.max_speed_mps);
}

// N = 8 arrives since the planner's shift limit scales with the inflated radius (the first
// pole is inflated by R = 1.31 m) and a held planner no longer creeps (docs/results.md).
INSTANTIATE_TEST_SUITE_P(Teams, TeamCourseFlight, ::testing::Values(2, 3, 4, 6, 8),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "N" + std::to_string(i.param);
                         });

// Issue 16, wall clock: an agent's onboard state comes 20 ms late now and then (a thread
// woken late: docs/results.md, "Internal force on the wall clock"), while the agent's timer
// cycles go on. Flown from the last state as it was, the bar's internal force rose 3-4x;
// carried to now (carry_state) it stays within 2x of the flight without the delay.
// Measured at 24 instants 0.5 s apart: held 0.256 N worst, carried 0.085 N, none 0.061 N
// (at these 12, 1 s apart: 0.256 / 0.061 / 0.061). Plates (N = 4) barely feel it either way
// (0.418 N on time, 0.419 held, 0.418 carried; 0.597 / 0.599 / 0.598 before the plate's
// softer lateral gain).
TEST(TeamCourseFlight, ABarAgentWhoseStateComesLateCarriesItToNowAndSqueezesLittle) {
  Options base;
  base.agents = 2;
  base.team_course = true;
  const Flight none = fly(base);
  double worst_held = 0.0;
  double worst_carried = 0.0;
  for (double from_s = 3.0; from_s < 15.0; from_s += 1.0) {  // cruising, turns included
    Options o = base;
    o.stale_agent = 1;
    o.stale_from_s = from_s;
    o.stale_s = 0.02;
    const Flight held = fly(o);
    o.carry_stale = true;
    const Flight carried = fly(o);
    EXPECT_TRUE(carried.arrived) << from_s;
    worst_held = std::max(worst_held, held.max_internal_n);
    worst_carried = std::max(worst_carried, carried.max_internal_n);
  }
  std::printf("a 20 ms late state: internal force %.3f N held, %.3f N carried, %.3f N on time\n",
              worst_held, worst_carried, none.max_internal_n);
  EXPECT_LT(worst_carried, 0.5 * worst_held);
  EXPECT_LT(worst_carried, 2.0 * none.max_internal_n);
}

// Issue 16, wall clock: an agent's thread woken 10-15 ms late (docs/results.md, "Wall
// clock"): no cycle, then one over the whole interval. The formation once descended from
// where its last cycle had left the target, which put the target ahead of the centroid by
// v dt: the late agent's long step jumped ahead of its peers, and the stiff grasp felt it.
// Measured at these 12 instants: 1.07 N (10 ms late) and 1.62 N (15 ms) against 0.061 N on
// time; with the target kept relative to the centroid, 0.061 N for both, and 0.063 N for
// 25 ms, past the 20 ms step cap (moving the target by v_c dt first, then descending, gave
// 0.061 N within the cap and 0.51 N past it). Plates alike (N = 4). Longer stalls are the
// held rotors' (35 ms: 0.089 N, 50 ms: 0.141 N for the bar).
class LateCycle : public ::testing::TestWithParam<int> {};

TEST_P(LateCycle, AnAgentWhoseCycleComesLateSqueezesNoMoreThanOnTime) {
  Options base;
  base.agents = GetParam();
  base.team_course = true;
  const Flight none = fly(base);
  for (double late_s : {0.01, 0.015, 0.025}) {
    double worst = 0.0;
    for (double from_s = 3.0; from_s < 15.0; from_s += 1.0) {  // cruising, turns included
      Options o = base;
      o.late_agent = 1;
      o.late_from_s = from_s;
      o.late_s = late_s;
      const Flight late = fly(o);
      EXPECT_TRUE(late.arrived) << from_s;
      worst = std::max(worst, late.max_internal_n);
    }
    std::printf("N = %d, one agent's cycle %.0f ms late: internal force %.3f N, %.3f N on time\n",
                base.agents, 1e3 * late_s, worst, none.max_internal_n);
    EXPECT_LT(worst, 1.2 * none.max_internal_n) << late_s;
  }
}

INSTANTIATE_TEST_SUITE_P(Teams, LateCycle, ::testing::Values(2, 4),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "N" + std::to_string(i.param);
                         });

}  // namespace
}  // namespace coflow::agent
