// The paper's single obstacle, planned offline with coflow's planner core: 6 m east past a
// 0.3 m cylinder, obstacles revealed within sensing range as the centroid moves.
#include <cstdio>

#include "coflow/planner/offline.hpp"
#include "coflow/scenario/scenario.hpp"

int main() {
  coflow::scenario::Scenario s;
  s.name = "one-obstacle";
  s.start_m = {0.0, 0.0};
  s.goal_m = {6.0, 0.0};
  s.obstacles.push_back({{3.0, 0.1}, 0.3});
  if (const auto problem = coflow::scenario::validate(s)) {
    std::fprintf(stderr, "plan_path: %s: %s\n", problem->key.c_str(), problem->what.c_str());
    return 2;
  }
  const coflow::planner::PlanResult r =
      coflow::planner::plan_offline(coflow::planner::planner_config_from(s),
                                    coflow::planner::world_obstacles_from(s), s.sensing_range_m);
  std::printf("reached: %s\n", r.reached ? "yes" : "no");
  std::printf("arrival_time_s: %.3f\n", r.arrival_time_s);
  std::printf("min_clearance_m: %.3f\n", r.min_clearance_m);
  std::printf("max_speed_mps: %.3f (limit %.2f)\n", r.max_speed_mps, s.constraints.v_max_mps);
  return r.reached ? 0 : 3;
}
