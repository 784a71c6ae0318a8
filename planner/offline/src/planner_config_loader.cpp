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
                                        "vcc_kappa_fraction",
                                        "vcc_rollout_ds",
                                        "vcc_clearance",
                                        "transition_kappa_fractions",
                                        "transition_min_length",
                                        "kappa_min_speed",
                                        "stall_speed",
                                        "stall_time",
                                        "max_time"};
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
  c.stall_speed_mps = n.optional_double("stall_speed", c.stall_speed_mps, 1e-6, 10.0);
  c.stall_time_s = n.optional_double("stall_time", c.stall_time_s, 1e-2, 1e4);
  if (c.filter_window_s / c.dt_s > kMaxFilterWindow)
    n.fail("filter_window",
           "holds more than " + std::to_string(kMaxFilterWindow) + " samples of dt");
  return c;
}

double load_max_time_s(const config::Node& root) {
  return root.optional_child("planner").optional_double("max_time", 600.0, 1.0, 1e5);
}

}  // namespace coflow::planner
