#pragma once
// Helpers shared by the planner tests: seeded random scenarios and the case count.

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "coflow/planner/offline.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::planner::testing {

// COFLOW_PROPERTY_CASES overrides the default count (CI may raise it).
inline int property_cases(int fallback) {
  const char* env = std::getenv("COFLOW_PROPERTY_CASES");
  if (env == nullptr) return fallback;
  const int n = std::atoi(env);
  return n > 0 ? n : fallback;
}

// A feasible random mission: start at the origin, goal 4..10 m away in a random
// direction, 0..4 obstacles of physical radius 0.1..0.4 m placed near the straight line,
// with at least `gap_m` between inflated surfaces and from start and goal (so that a
// path exists and the sensing range leaves room to react).
inline scenario::Scenario random_scenario(std::mt19937_64& rng, double gap_m = 1.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  scenario::Scenario s;
  s.name = "random";
  const double heading = 2.0 * M_PI * u(rng);
  const double length = 4.0 + 6.0 * u(rng);
  s.start_m = {0.0, 0.0};
  s.goal_m = {length * std::cos(heading), length * std::sin(heading)};
  s.constraints.v_max_mps = 0.3 + 0.6 * u(rng);
  s.constraints.kappa_max_per_m = 2.0 + 2.0 * u(rng);
  s.team.agents = 2 + static_cast<int>(u(rng) * 2.0);
  s.team.grasp_distance_m = 0.8 + 0.6 * u(rng);
  s.team.robot_radius_m = 0.2 + 0.15 * u(rng);
  const int count = static_cast<int>(u(rng) * 5.0);
  const Eigen::Vector2d dir = s.goal_m.normalized();
  const Eigen::Vector2d normal(-dir.y(), dir.x());
  for (int tries = 0; tries < 50 && static_cast<int>(s.obstacles.size()) < count; ++tries) {
    scenario::Obstacle o;
    o.radius_m = 0.1 + 0.3 * u(rng);
    o.center_m = s.start_m + dir * (length * u(rng)) + normal * (2.0 * u(rng) - 1.0) * 1.5;
    const double r = scenario::inflated_radius_m(s, o);
    bool ok =
        (o.center_m - s.start_m).norm() - r > gap_m && (o.center_m - s.goal_m).norm() - r > gap_m;
    for (const scenario::Obstacle& other : s.obstacles)
      ok = ok &&
           (o.center_m - other.center_m).norm() - r - scenario::inflated_radius_m(s, other) > gap_m;
    if (ok) s.obstacles.push_back(o);
  }
  return s;
}

}  // namespace coflow::planner::testing
