#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "coflow/planner/plan_command.hpp"

namespace coflow::planner {

namespace {
const std::vector<std::string> kKeys = {"dt",
                                        "c_s",
                                        "start_activation_radius",
                                        "epsilon",
                                        "obstacle_model",
                                        "goal_fade_radius",
                                        "goal_activation_radius",
                                        "max_accel",
                                        "max_jerk",
                                        "arrival_tolerance",
                                        "arrival_speed_tolerance",
                                        "filter_window",
                                        "filter_alpha",
                                        "vcc_step",
                                        "vcc_max_offset",
                                        "vcc_max_offset_radii",
                                        "vcc_kappa_fraction",
                                        "vcc_rollout_ds",
                                        "vcc_clearance",
                                        "transition_kappa_fractions",
                                        "transition_min_length",
                                        "kappa_min_speed",
                                        "moving_lag_margin",
                                        "moving_recheck",
                                        "moving_band_radii",
                                        "moving_barrier_rate",
                                        "moving_verify_horizon",
                                        "stall_speed",
                                        "stall_time",
                                        "max_time",
                                        "method",
                                        "dmp",
                                        "apf",
                                        "rrtstar"};
}  // namespace

PlannerConfig load_planner_config(const config::Node& root, const PlannerConfig& base) {
  const config::Node n = root.optional_child("planner");
  n.reject_unknown(kKeys);
  PlannerConfig c = base;
  c.dt_s = n.optional_double("dt", c.dt_s, 1e-4, 1.0);
  c.c_s_mps = n.optional_double("c_s", c.c_s_mps, 1e-3, 100.0);
  c.start_activation_radius_m =
      n.optional_double("start_activation_radius", c.start_activation_radius_m, 1e-3, 100.0);
  c.epsilon = n.optional_double("epsilon", c.epsilon, 1e-6, 100.0);
  const std::string model = n.optional_string("obstacle_model", "circle_theorem");
  if (model == "circle_theorem") {
    c.obstacle_model = ObstacleModel::kCircleTheorem;
  } else if (model == "paper_doublet") {
    c.obstacle_model = ObstacleModel::kPaperDoublet;
  } else {
    n.fail("obstacle_model", "must be circle_theorem or paper_doublet, not '" + model + "'");
  }
  c.goal_fade_radius_m = n.optional_double("goal_fade_radius", c.goal_fade_radius_m, 1e-3, 100.0);
  c.goal_activation_radius_m =
      n.optional_double("goal_activation_radius", c.goal_activation_radius_m, 1e-3, 100.0);
  c.max_accel_mps2 = n.optional_double("max_accel", c.max_accel_mps2, 1e-3, 100.0);
  c.max_jerk_mps3 = n.optional_double("max_jerk", c.max_jerk_mps3, 1e-3, 1000.0);
  c.arrival_tolerance_m = n.optional_double("arrival_tolerance", c.arrival_tolerance_m, 1e-5, 10.0);
  c.arrival_speed_tolerance_mps =
      n.optional_double("arrival_speed_tolerance", c.arrival_speed_tolerance_mps, 1e-6, 10.0);
  c.filter_window_s = n.optional_double("filter_window", c.filter_window_s, 0.0, 10.0);
  c.filter_alpha_s = n.optional_double("filter_alpha", c.filter_alpha_s, 0.0, 10.0);
  c.vcc_step_m = n.optional_double("vcc_step", c.vcc_step_m, 1e-4, 1.0);
  c.vcc_max_offset_m = n.optional_double("vcc_max_offset", c.vcc_max_offset_m, 1e-3, 100.0);
  c.vcc_max_offset_radii =
      n.optional_double("vcc_max_offset_radii", c.vcc_max_offset_radii, 0.0, 100.0);
  c.vcc_kappa_fraction = n.optional_double("vcc_kappa_fraction", c.vcc_kappa_fraction, 1e-3, 1.0);
  c.vcc_rollout_ds_m = n.optional_double("vcc_rollout_ds", c.vcc_rollout_ds_m, 1e-4, 1.0);
  c.vcc_clearance_m = n.optional_double("vcc_clearance", c.vcc_clearance_m, 0.0, 10.0);
  const std::vector<double> fractions =
      n.optional_doubles("transition_kappa_fractions",
                         {c.transition_kappa_fractions[0], c.transition_kappa_fractions[1],
                          c.transition_kappa_fractions[2]},
                         1e-3, 100.0);
  if (fractions.size() != 3) n.fail("transition_kappa_fractions", "needs 3 entries");
  for (std::size_t i = 0; i < 3; ++i) c.transition_kappa_fractions[i] = fractions[i];
  c.transition_min_length_m =
      n.optional_double("transition_min_length", c.transition_min_length_m, 0.0, 100.0);
  c.kappa_min_speed_mps = n.optional_double("kappa_min_speed", c.kappa_min_speed_mps, 0.0, 10.0);
  c.moving_lag_margin = n.optional_double("moving_lag_margin", c.moving_lag_margin, 0.0, 10.0);
  c.moving_recheck_s = n.optional_double("moving_recheck", c.moving_recheck_s, 1e-3, 100.0);
  c.moving_band_radii = n.optional_double("moving_band_radii", c.moving_band_radii, 1e-2, 100.0);
  c.moving_barrier_rate_per_s =
      n.optional_double("moving_barrier_rate", c.moving_barrier_rate_per_s, 1e-3, 1e3);
  c.moving_verify_horizon_s =
      n.optional_double("moving_verify_horizon", c.moving_verify_horizon_s, 0.1, 600.0);
  c.stall_speed_mps = n.optional_double("stall_speed", c.stall_speed_mps, 1e-6, 10.0);
  c.stall_time_s = n.optional_double("stall_time", c.stall_time_s, 1e-2, 1e4);
  if (c.filter_window_s / c.dt_s > kMaxFilterWindow)
    n.fail("filter_window",
           "holds more than " + std::to_string(kMaxFilterWindow) + " samples of dt");
  return c;
}

Method load_planner_method(const config::Node& root) {
  const config::Node n = root.optional_child("planner");
  const std::string text = n.optional_string("method", to_string(Method::kHpf));
  Method m = Method::kHpf;
  if (!parse_method(text, &m))
    n.fail("method", std::string("must be one of ") + method_choices() + ", not '" + text + "'");
  return m;
}

BaselineConfig load_baseline_config(const config::Node& root, const BaselineConfig& base) {
  const config::Node n = root.optional_child("planner");
  BaselineConfig b = base;
  const config::Node d = n.optional_child("dmp");
  d.reject_unknown({"stiffness", "damping", "alpha_phase", "basis_functions", "gamma", "beta",
                    "distance_decay"});
  b.dmp.stiffness = d.optional_double("stiffness", b.dmp.stiffness, 1e-3, 1e6);
  b.dmp.damping = d.optional_double("damping", 2.0 * std::sqrt(b.dmp.stiffness), 1e-3, 1e4);
  b.dmp.alpha_phase = d.optional_double("alpha_phase", b.dmp.alpha_phase, 1e-3, 100.0);
  b.dmp.basis_functions = d.optional_int("basis_functions", b.dmp.basis_functions, 2, 200);
  b.dmp.gamma = d.optional_double("gamma", b.dmp.gamma, 0.0, 1e6);
  b.dmp.beta = d.optional_double("beta", b.dmp.beta, 0.0, 100.0);
  b.dmp.distance_decay_per_m =
      d.optional_double("distance_decay", b.dmp.distance_decay_per_m, 0.0, 100.0);
  const config::Node a = n.optional_child("apf");
  a.reject_unknown({"k_att", "d_star", "eta", "rho0"});
  b.apf.k_att_per_s = a.optional_double("k_att", b.apf.k_att_per_s, 1e-3, 100.0);
  b.apf.d_star_m = a.optional_double("d_star", b.apf.d_star_m, 1e-3, 100.0);
  b.apf.eta_m4ps = a.optional_double("eta", b.apf.eta_m4ps, 0.0, 100.0);
  b.apf.rho0_m = a.optional_double("rho0", b.apf.rho0_m, 1e-3, 100.0);
  const config::Node r = n.optional_child("rrtstar");
  r.reject_unknown({"seed", "iterations", "max_rounds", "range", "goal_bias", "clearance",
                    "check_resolution", "bounds_margin"});
  b.rrtstar.seed =
      static_cast<std::uint32_t>(r.optional_int("seed", static_cast<int>(b.rrtstar.seed), 0));
  b.rrtstar.iterations = r.optional_int("iterations", b.rrtstar.iterations, 1, 10000000);
  b.rrtstar.max_rounds = r.optional_int("max_rounds", b.rrtstar.max_rounds, 1, 1000);
  b.rrtstar.range_m = r.optional_double("range", b.rrtstar.range_m, 1e-3, 1000.0);
  b.rrtstar.goal_bias = r.optional_double("goal_bias", b.rrtstar.goal_bias, 0.0, 1.0);
  b.rrtstar.clearance_m = r.optional_double("clearance", b.rrtstar.clearance_m, 0.0, 10.0);
  b.rrtstar.check_resolution_m =
      r.optional_double("check_resolution", b.rrtstar.check_resolution_m, 1e-4, 1.0);
  b.rrtstar.bounds_margin_m =
      r.optional_double("bounds_margin", b.rrtstar.bounds_margin_m, 1e-3, 1000.0);
  return b;
}

double load_max_time_s(const config::Node& root) {
  return root.optional_child("planner").optional_double("max_time", 600.0, 1.0, 1e5);
}

}  // namespace coflow::planner
