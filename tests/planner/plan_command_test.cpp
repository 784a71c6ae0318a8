// `coflow plan` (run_plan_command): outputs of contracts.md, every bad input -> 2 with a
// one-line message naming file and key, unreachable goal -> 3 with the reason.

#include "coflow/planner/plan_command.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace coflow::planner {
namespace {

namespace fs = std::filesystem;

const char* kContractScenario = R"(name: single-obstacle
start: [0.0, 0.0]
goal: [6.0, 0.0]
altitude: 1.0
constraints:
  v_max: 0.8
  kappa_max: 2.5
obstacles:
  - {center: [3.0, 0.1], radius: 0.3}
sensing_range: 2.0
team:
  agents: 2
  grasp_distance: 1.2
  robot_radius: 0.3
)";

class PlanCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(COFLOW_BINARY_DIR) / "tests" / "planner" / "plan_command" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string write(const std::string& text, const std::string& name = "scenario.yaml") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // Replaces the first occurrence of `from` in the contract scenario.
  static std::string edit(const std::string& from, const std::string& to) {
    std::string s = kContractScenario;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  }
  // Runs without the plot and returns {exit code, stderr}.
  std::pair<int, std::string> run(const std::string& scenario) {
    ::testing::internal::CaptureStderr();
    const int rc = run_plan_command(scenario, (dir_ / "out").string(), PlanCommandOptions{false});
    return {rc, ::testing::internal::GetCapturedStderr()};
  }
  void expect_bad_input(const std::string& text, const std::string& key) {
    const std::string path = write(text);
    const auto [rc, err] = run(path);
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find(path), std::string::npos) << err;            // names the file ...
    EXPECT_NE(err.find(key), std::string::npos) << err;             // ... and the key
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;  // one line
  }
  fs::path dir_;
};

TEST_F(PlanCommand, GivenContractScenarioThenWritesCsvAndSummaryAndReturns0) {
  const fs::path out = dir_ / "out" / "nested";
  fs::create_directories(out);
  std::ofstream(out / "centroid.csv") << "stale\n";  // an earlier run's file is replaced
  ::testing::internal::CaptureStderr();
  const int rc =
      run_plan_command(write(kContractScenario), out.string(), PlanCommandOptions{false});
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(rc, 0) << err;
  std::ifstream csv(out / "centroid.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,vx,vy,kappa");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GT(rows, 100);
  std::ifstream js(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  for (const char* key :
       {"reached", "arrival_time_s", "final_distance_m", "final_speed_mps", "max_speed_mps",
        "max_kappa", "min_clearance_m", "replans", "compute_time_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_LE(j["max_speed_mps"].get<double>(), 0.8 * (1.0 + 1e-9));
  EXPECT_LE(j["max_kappa"].get<double>(), 2.5);
  EXPECT_GE(j["min_clearance_m"].get<double>(), 0.0);
  EXPECT_EQ(j["replans"].get<int>(), 1);
  EXPECT_EQ(rows, static_cast<int>(std::lround(j["arrival_time_s"].get<double>() / 0.01)) + 1);
}

TEST_F(PlanCommand, GivenOutDirMissingThenItIsCreatedWithParents) {
  const fs::path out = dir_ / "a" / "b" / "c";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_plan_command(write(kContractScenario), out.string(), PlanCommandOptions{false}), 0);
  ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(fs::exists(out / "centroid.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST_F(PlanCommand, GivenUnreadableFileThenReturns2) {
  const std::string path = (dir_ / "missing.yaml").string();
  const auto [rc, err] = run(path);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find(path), std::string::npos) << err;
}

TEST_F(PlanCommand, GivenWrongTypeThenReturns2) {
  expect_bad_input(edit("v_max: 0.8", "v_max: fast"), "constraints.v_max");
}

TEST_F(PlanCommand, GivenMissingRequiredKeyThenReturns2) {
  expect_bad_input(edit("goal: [6.0, 0.0]\n", ""), "goal");
}

TEST_F(PlanCommand, GivenNonFiniteNumberThenReturns2) {
  expect_bad_input(edit("kappa_max: 2.5", "kappa_max: .nan"), "constraints.kappa_max");
  expect_bad_input(edit("start: [0.0, 0.0]", "start: [.inf, 0.0]"), "start");
}

TEST_F(PlanCommand, GivenNegativeRadiusThenReturns2) {
  expect_bad_input(edit("radius: 0.3", "radius: -0.3"), "radius");
}

TEST_F(PlanCommand, GivenStartOrGoalInsideAnInflatedObstacleThenReturns2) {
  // Inflated radius 1.3 m: 1.0 m from the centre is outside the physical 0.3 m only.
  expect_bad_input(edit("start: [0.0, 0.0]", "start: [2.0, 0.1]"), "start");
  expect_bad_input(edit("goal: [6.0, 0.0]", "goal: [4.0, 0.1]"), "goal");
}

TEST_F(PlanCommand, GivenFewerThanTwoAgentsThenReturns2) {
  expect_bad_input(edit("agents: 2", "agents: 1"), "team.agents");
}

TEST_F(PlanCommand, GivenUnknownOrBadPlannerKeyThenReturns2) {
  expect_bad_input(std::string(kContractScenario) + "planner:\n  dt_s: 0.01\n", "planner.dt_s");
  expect_bad_input(std::string(kContractScenario) + "planner:\n  filter_alpha: -1\n",
                   "planner.filter_alpha");
  expect_bad_input(std::string(kContractScenario) + "planner:\n  obstacle_model: potato\n",
                   "planner.obstacle_model");
}

TEST_F(PlanCommand, GivenPlannerSectionThenItsKeysAreUsed) {
  const PlannerConfig c = load_planner_config(config::Node::load_string(
      "planner:\n  dt: 0.02\n  filter_window: 0.4\n  filter_alpha: 0.3\n  c_s: 1.5\n"
      "  obstacle_model: paper_doublet\n  max_time: 50\n",
      "inline"));
  EXPECT_EQ(c.dt_s, 0.02);
  EXPECT_EQ(c.filter_window_s, 0.4);
  EXPECT_EQ(c.filter_alpha_s, 0.3);
  EXPECT_EQ(c.c_s_mps, 1.5);
  EXPECT_EQ(c.obstacle_model, ObstacleModel::kPaperDoublet);
  EXPECT_EQ(c.vcc_step_m, PlannerConfig{}.vcc_step_m);  // absent: default
}

TEST_F(PlanCommand, GivenUnreachableGoalThenReturns3WithTheReason) {
  // Goal in a closed ring of eight obstacles (inflated surfaces overlap).
  std::ostringstream s;
  s << "name: ring\nstart: [0.0, 0.0]\ngoal: [6.0, 0.0]\naltitude: 1.0\n"
    << "constraints: {v_max: 0.8, kappa_max: 2.5}\nsensing_range: 2.0\n"
    << "team: {agents: 2, grasp_distance: 1.2, robot_radius: 0.2}\nobstacles:\n";
  for (int i = 0; i < 8; ++i) {
    const double th = i * M_PI / 4.0;
    s << "  - {center: [" << 6.0 + 2.2 * std::cos(th) << ", " << 2.2 * std::sin(th)
      << "], radius: 0.1}\n";
  }
  const auto [rc, err] = run(write(s.str()));
  EXPECT_EQ(rc, 3) << err;
  EXPECT_NE(err.find("planning failed"), std::string::npos) << err;
  std::ifstream js(dir_ / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_FALSE(j["reached"].get<bool>());
  EXPECT_FALSE(j["failure"].get<std::string>().empty());
  EXPECT_NE(err.find(j["failure"].get<std::string>()), std::string::npos);
}

TEST_F(PlanCommand, GivenMatplotlibThenWritesThePlot) {
  if (::access("/usr/bin/python3", X_OK) != 0 ||
      std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 with matplotlib is not installed";
  const fs::path out = dir_ / "out";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_plan_command(write(kContractScenario), out.string()), 0);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(err.empty()) << err;
  ASSERT_TRUE(fs::exists(out / "plan.png"));
  EXPECT_GT(fs::file_size(out / "plan.png"), 10000u);
}

}  // namespace
}  // namespace coflow::planner
