// Properties over seeded random missions (issue item 7): the flown (filtered) path never
// enters an inflated obstacle, keeps v <= v_max and kappa <= kappa_max, arrives at rest,
// and has no NaN. Count: COFLOW_PROPERTY_CASES (default 1000).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coflow/planner/offline.hpp"
#include "test_support.hpp"

namespace coflow::planner {
namespace {

TEST(PlannerProperties, GivenRandomFeasibleMissionsThenFlownPathKeepsEveryConstraint) {
  const int cases = testing::property_cases(1000);
  std::mt19937_64 rng(20191010);
  int with_obstacles = 0;
  int shifted = 0;
  for (int i = 0; i < cases; ++i) {
    const scenario::Scenario s = testing::random_scenario(rng);
    ASSERT_FALSE(scenario::validate(s).has_value()) << "case " << i;
    const PlannerConfig c = planner_config_from(s);
    const PlanResult r = plan_offline(c, world_obstacles_from(s), s.sensing_range_m, 300.0);
    with_obstacles += s.obstacles.empty() ? 0 : 1;
    shifted += r.streamline_changes > 0 ? 1 : 0;
    SCOPED_TRACE("case " + std::to_string(i) + " failure: " + r.failure);
    ASSERT_TRUE(r.reached);
    // Exact by construction (convex filter of steps within v_max); 1e-9 for rounding.
    EXPECT_LE(r.max_speed_mps, s.constraints.v_max_mps * (1.0 + 1e-9));
    EXPECT_LE(r.max_kappa_per_m, s.constraints.kappa_max_per_m);
    EXPECT_GE(r.min_clearance_m, 0.0);
    EXPECT_GE(r.raw_min_clearance_m, 0.0);
    EXPECT_LE(r.final_distance_m, c.arrival_tolerance_m);
    EXPECT_LE(r.final_speed_mps, c.arrival_speed_tolerance_mps);
    for (const PlanRow& row : r.rows) {
      ASSERT_TRUE(std::isfinite(row.x_m) && std::isfinite(row.y_m) && std::isfinite(row.vx_mps) &&
                  std::isfinite(row.vy_mps) && std::isfinite(row.kappa_per_m));
    }
    if (::testing::Test::HasFailure()) break;
  }
  // The generator must exercise VCC, not only straight lines.
  EXPECT_GT(with_obstacles, cases / 2);
  EXPECT_GT(shifted, cases / 10);
}

}  // namespace
}  // namespace coflow::planner
