// The comparison behind `coflow compare` (the command's folders and files:
// tests/system/compare_cli_test.cpp): a tiny set gives every result and table; the random
// set is seeded, feasible and reads back as written; a bad file is one line.

#include "coflow/planner/compare.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "coflow/config/scenario_loader.hpp"

namespace coflow::planner {
namespace {

namespace fs = std::filesystem;

class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("coflow_compare_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// GIVEN two random scenarios read back from their files and the paper's single obstacle
// WHEN every planner flies them THEN each scenario has one result per planner, each planner
// an aggregate over all three, and every table its rows; only the asked-for paths are kept.
TEST_F(CompareTest, GivenThreeScenariosThenEveryPlannerHasResultsAndEveryTableItsRows) {
  fs::create_directories(dir_);
  std::vector<CompareCase> cases;
  std::mt19937_64 rng(1);
  for (int i = 0; i < 2; ++i) {
    const fs::path f = dir_ / random_scenario_file_name(i);
    std::ofstream(f) << scenario_to_yaml(random_compare_scenario(rng, i), "test");
    CompareCase c;
    ASSERT_EQ(load_compare_case(f.string(), 0.005, c), "");
    cases.push_back(c);
  }
  CompareCase single;
  ASSERT_FALSE(paper_scenario_files().front().empty());
  ASSERT_EQ(load_compare_case(paper_scenario_files().front(), 0.005, single), "");
  single.record_paths = true;
  cases.push_back(single);

  std::vector<ScenarioResult> flown;
  for (const CompareCase& c : cases) flown.push_back(fly_scenario(c, 60.0));
  const CompareResult r = summarize(flown, {2, 1, 60.0, 0.005});
  const std::size_t planners = std::size(kAllMethods);
  ASSERT_EQ(r.scenarios.size(), 3u);
  EXPECT_EQ(r.scenarios[0].scenario.name, "random-000");
  EXPECT_EQ(r.scenarios[2].scenario.name, "single-obstacle");
  for (const ScenarioResult& s : r.scenarios) {
    ASSERT_EQ(s.flights.size(), planners);
    for (std::size_t k = 0; k < planners; ++k) {
      EXPECT_EQ(s.flights[k].method, to_string(kAllMethods[k]));
      EXPECT_EQ(s.flights[k].scenario, s.scenario.name);
    }
    EXPECT_EQ(s.paths.size(), s.scenario.name == "single-obstacle" ? planners : 0u);
  }
  ASSERT_EQ(r.planners.size(), planners);
  for (const PlannerAggregate& a : r.planners) EXPECT_EQ(a.runs, 3) << a.method;
  // The paper's method succeeds on the paper's scenario, as `coflow plan` shows.
  EXPECT_TRUE(r.scenarios[2].flights[0].success);

  // One row per scenario and planner, plus the header.
  std::istringstream runs(runs_csv(r));
  int lines = 0;
  for (std::string line; std::getline(runs, line);) ++lines;
  EXPECT_EQ(lines, 1 + 3 * static_cast<int>(planners));
  const nlohmann::json j = nlohmann::json::parse(summary_json(r));
  EXPECT_EQ(j["scenarios"].get<int>(), 3);
  EXPECT_EQ(j["random"].get<int>(), 2);
  ASSERT_EQ(j["planners"].size(), planners);
  EXPECT_EQ(j["runs"].size(), 3 * planners);
  EXPECT_EQ(j["scenario_list"][2]["paths_file"], "paths_single-obstacle.csv");
  const std::string md = summary_md(r);
  EXPECT_NE(md.find("3 scenarios (2 random, seed 1, plus 1 given)"), std::string::npos);
  for (Method m : kAllMethods)
    EXPECT_NE(md.find(std::string("| ") + to_string(m) + " |"), std::string::npos);
  const std::string paths = paths_csv(r.scenarios[2]);
  EXPECT_EQ(paths.rfind("method,t,x,y,vx,vy,kappa\n", 0), 0u);
  for (Method m : kAllMethods)
    EXPECT_NE(paths.find(std::string("\n") + to_string(m) + ","), std::string::npos);
  EXPECT_EQ(paths_csv(r.scenarios[0]), "");
}

// GIVEN scenario names that are free text THEN their file names stay in one folder.
TEST(CompareFiles, AScenarioNameBecomesAFileNameInsideTheFolder) {
  EXPECT_EQ(scenario_file_stem("multi-obstacle-k25"), "multi-obstacle-k25");
  EXPECT_EQ(scenario_file_stem("../up/and away"), ".._up_and_away");
  scenario::Scenario s;
  s.name = "/etc/passwd";
  EXPECT_EQ(paths_file_name(s), "paths__etc_passwd.csv");
  EXPECT_EQ(random_scenario_file_name(7), "random_007.yaml");
}

TEST(CompareScenarios, GivenTheSeedThenTheSetIsRepeatableFeasibleAndReadsBackAsWritten) {
  std::mt19937_64 a(1), b(1), c(2);
  int obstacles = 0;
  for (int i = 0; i < 100; ++i) {
    const scenario::Scenario s = random_compare_scenario(a, i);
    const std::string y = scenario_to_yaml(s, "test");
    EXPECT_EQ(y, scenario_to_yaml(random_compare_scenario(b, i), "test"));
    EXPECT_NE(y, scenario_to_yaml(random_compare_scenario(c, i), "test"));
    const double len = (s.goal_m - s.start_m).norm();
    EXPECT_GE(len, 6.0 - 2e-3);
    EXPECT_LE(len, 10.0 + 2e-3);
    EXPECT_GE(s.constraints.v_max_mps, 0.333);
    EXPECT_LE(s.constraints.v_max_mps, 0.8);
    EXPECT_GE(s.constraints.kappa_max_per_m, 2.5);
    EXPECT_LE(s.constraints.kappa_max_per_m, 3.5);
    ASSERT_GE(s.obstacles.size(), 1u);
    ASSERT_LE(s.obstacles.size(), 4u);
    obstacles += static_cast<int>(s.obstacles.size());
    for (const scenario::Obstacle& o : s.obstacles) {
      const double r = scenario::inflated_radius_m(s, o);
      EXPECT_GE((o.center_m - s.start_m).norm() - r, 1.0 - 1e-9);
      EXPECT_GE((o.center_m - s.goal_m).norm() - r, 1.0 - 1e-9);
    }
    // Read back through the loader `coflow run` uses: valid and the same numbers.
    const scenario::Scenario back =
        config::load_scenario(config::Node::load_string(y, "random.yaml"));
    EXPECT_EQ(back.goal_m, s.goal_m);
    EXPECT_EQ(back.constraints.v_max_mps, s.constraints.v_max_mps);
    EXPECT_EQ(back.constraints.kappa_max_per_m, s.constraints.kappa_max_per_m);
    ASSERT_EQ(back.obstacles.size(), s.obstacles.size());
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      EXPECT_EQ(back.obstacles[k].center_m, s.obstacles[k].center_m);
      EXPECT_EQ(back.obstacles[k].radius_m, s.obstacles[k].radius_m);
    }
  }
  EXPECT_GT(obstacles, 150);  // 1-4 each: the set is not mostly empty
}

// The moving-obstacle set (coflow compare --moving): seeded, 1-4 obstacles that all move
// at 0.1-0.5 m/s (at most 3/4 of v_max), cross the straight line between 20 % and 80 % of
// it, keep their tracks 1 m (inflated) from start and goal, and read back as written.
TEST(CompareScenarios, MovingSetIsRepeatableCrossesTheLineAndReadsBackAsWritten) {
  std::mt19937_64 a(1), b(1);
  int obstacles = 0;
  for (int i = 0; i < 100; ++i) {
    const scenario::Scenario s = random_moving_compare_scenario(a, i);
    const std::string y = scenario_to_yaml(s, "test");
    EXPECT_EQ(y, scenario_to_yaml(random_moving_compare_scenario(b, i), "test"));
    EXPECT_EQ(s.name.rfind("moving-", 0), 0u);
    ASSERT_GE(s.obstacles.size(), 1u);
    ASSERT_LE(s.obstacles.size(), 4u);
    obstacles += static_cast<int>(s.obstacles.size());
    const Eigen::Vector2d dir = (s.goal_m - s.start_m).normalized();
    const double len = (s.goal_m - s.start_m).norm();
    for (const scenario::Obstacle& o : s.obstacles) {
      ASSERT_TRUE(o.moving());
      const double speed = o.velocity_mps.norm();
      EXPECT_GE(speed, 0.1 - 2e-3);
      EXPECT_LE(speed, std::min(0.5, 0.75 * s.constraints.v_max_mps) + 2e-3);
      // Where its track meets the line: between 20 % and 80 % of it (rounding aside).
      const Eigen::Vector2d n(-dir.y(), dir.x());
      const double t_cross = -(o.center_m - s.start_m).dot(n) / o.velocity_mps.dot(n);
      const double along = (o.center_at(t_cross) - s.start_m).dot(dir);
      EXPECT_GE(along, 0.2 * len - 0.05);
      EXPECT_LE(along, 0.8 * len + 0.05);
      const double r = scenario::inflated_radius_m(s, o);
      const Eigen::Vector2d u = o.velocity_mps.normalized();
      for (const Eigen::Vector2d& p : {s.start_m, s.goal_m}) {
        const Eigen::Vector2d q = p - o.center_m;
        EXPECT_GE(std::fabs(q.x() * u.y() - q.y() * u.x()) - r, 1.0 - 1e-9);
      }
    }
    const scenario::Scenario back =
        config::load_scenario(config::Node::load_string(y, "moving.yaml"));
    ASSERT_EQ(back.obstacles.size(), s.obstacles.size());
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      EXPECT_EQ(back.obstacles[k].center_m, s.obstacles[k].center_m);
      EXPECT_EQ(back.obstacles[k].velocity_mps, s.obstacles[k].velocity_mps);
    }
  }
  EXPECT_GT(obstacles, 150);
  EXPECT_EQ(random_scenario_file_name(7, true), "moving_007.yaml");
}

// GIVEN a missing file or a planner value out of range THEN one line names the file (and
// the key), and the case is not filled.
TEST_F(CompareTest, GivenABadFileThenOneLineNamesIt) {
  CompareCase c;
  const std::string missing = (dir_ / "missing.yaml").string();
  const std::string why = load_compare_case(missing, 0.005, c);
  EXPECT_NE(why.find(missing), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos);
  fs::create_directories(dir_);
  std::mt19937_64 rng(1);
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << scenario_to_yaml(random_compare_scenario(rng, 0), "test")
                     << "planner:\n  filter_window: -1.0\n";
  const std::string bad_why = load_compare_case(bad.string(), 0.005, c);
  EXPECT_NE(bad_why.find(bad.string()), std::string::npos) << bad_why;
  EXPECT_NE(bad_why.find("filter_window"), std::string::npos) << bad_why;
  EXPECT_TRUE(c.file.empty());
}

}  // namespace
}  // namespace coflow::planner
