// Plate teams (N = 3, 4) flown end to end: `coflow run --clock lockstep` of the team
// course (tests/system/team_course.yaml: two obstacles, 9 m, grasp distance 1 m) with
// team.agents changed and its second obstacle made a thin pole (radius 0.05 m), small
// enough to sit inside the plate's polygon (a side of 0.87 m for N = 3, 1 m for N = 4)
// without touching an edge: the payload clearance must be measured to the polygon, and
// truth.csv is checked for it independently of the simulator's metric.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/scenario/scenario.hpp"
#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace coflow::testing::system;

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The course with n agents and the pole; written beside the run's output.
fs::path team_scenario(int n) {
  std::string text = slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/team_course.yaml");
  text = replace_once(text, "agents: 2", "agents: " + std::to_string(n));
  text = replace_once(text, "{center: [6.5, -0.3], radius: 0.3}",
                      "{center: [6.5, -0.3], radius: 0.05}");
  const fs::path file = out_dir("team_n" + std::to_string(n) + ".yaml");
  std::ofstream(file) << text;
  return file;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

// Even-odd rule on the xy polygon.
bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[j];
    const Eigen::Vector2d& b = poly[i];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

class TeamCourse : public ::testing::TestWithParam<int> {};

// GIVEN the team course with N = 3 or 4 agents (a plate payload) and a pole that fits
// inside the plate WHEN flown in lockstep THEN the payload reaches the goal with no
// contact of agents or plate, within the speed, curvature and rotor-speed limits, with an
// internal force of at most 10 % of the payload's weight.
TEST_P(TeamCourse, PlateTeamReachesTheGoalThroughObstaclesWithinTheLimits) {
  const int n = GetParam();
  const fs::path file = team_scenario(n);
  const auto sc = coflow::config::load_scenario_file(file.string());
  ASSERT_EQ(sc.team.agents, n);
  ASSERT_EQ(sc.obstacles.size(), 2u);
  const FlightResult r = fly(file.string(), "team" + std::to_string(n));
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  const json& s = r.summary;
  expect_arrived_within_limits(s, sc.constraints.v_max_mps, sc.constraints.kappa_max_per_m);
  // The plate's polygon too, the pole included.
  EXPECT_GT(s.value("min_payload_clearance_m", -1.0), 0.0);
  // Issue 12: at most 10 % of the payload's weight. With the pole for the second obstacle
  // the path turns harder; measured in lockstep (docs/results.md, "Teams"): N = 3 0.419 N,
  // 5.7 % of 7.36 N (N = 4: 0.451 N, 4.6 %); with the bar's lateral gain 0.599 / 0.701 N,
  // and with the level-target agents before that 18-19 %.
  EXPECT_LE(s.value("max_internal_force_n", 1e9), 0.10 * sc.payload.mass_kg * 9.81);

  // truth.csv: every agent's columns, and the pole never inside the plate. The grasp
  // points are the agents' centres moved by one common offset (every body holds its
  // end-effector the same way, all facing the payload's x), so the plate's polygon is
  // the agents' polygon moved by (payload - mean of the agents).
  std::ifstream truth(r.out / "truth.csv");
  std::string line;
  ASSERT_TRUE(std::getline(truth, line));
  const std::vector<std::string> head = split(line);
  ASSERT_GE(head.size(), 4u + 3u * static_cast<std::size_t>(n) + 1u);
  EXPECT_EQ(head[4 + 3 * (n - 1)], "agent" + std::to_string(n) + "_x");
  EXPECT_EQ(head[4 + 3 * n], "internal_force_n");
  const Eigen::Vector2d pole = sc.obstacles[1].center_m;
  const double pole_r = sc.obstacles[1].radius_m;
  int rows = 0;
  int inside_rows = 0;
  double min_pole_to_payload_m = 1e9;
  while (std::getline(truth, line)) {
    const std::vector<std::string> c = split(line);
    ASSERT_GE(c.size(), head.size());
    const Eigen::Vector2d payload(std::stod(c[1]), std::stod(c[2]));
    std::vector<Eigen::Vector2d> agents;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) {
      agents.emplace_back(std::stod(c[4 + 3 * i]), std::stod(c[5 + 3 * i]));
      mean += agents.back() / n;
    }
    for (auto& a : agents) a += payload - mean;
    if (inside(agents, pole)) ++inside_rows;
    min_pole_to_payload_m = std::min(min_pole_to_payload_m, (payload - pole).norm() - pole_r);
    ++rows;
  }
  EXPECT_GT(rows, 1000);
  EXPECT_EQ(inside_rows, 0);
  EXPECT_GT(min_pole_to_payload_m, 0.0);
  fs::remove_all(r.out);
  fs::remove(file);
}

INSTANTIATE_TEST_SUITE_P(Lockstep, TeamCourse, ::testing::Values(3, 4),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "N" + std::to_string(i.param);
                         });

}  // namespace
