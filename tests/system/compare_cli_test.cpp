// `coflow compare` as a user runs it (issue #25): it writes only into folders that are new
// or its own and refuses any other with one line, touching nothing; it flies the user's
// scenario files by name; --count has a documented maximum; progress unless --quiet.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coflow/planner/compare.hpp"
#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using coflow::testing::Child;
using namespace coflow::testing::system;

struct Outcome {
  int exit_code{-1};
  std::vector<std::string> lines;  // stdout and stderr
};

Outcome compare(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"compare", "--no-plot", "--max-time", "20"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child c(coflow::testing::binary("tools/coflow"), args);
  const auto code = c.wait_exit(240s);
  return {code ? *code : -1, c.lines()};
}

int count_lines_with(const Outcome& o, const std::string& needle) {
  int n = 0;
  for (const std::string& l : o.lines) n += l.find(needle) != std::string::npos ? 1 : 0;
  return n;
}

// A short mission of the user's, with or without one obstacle on the way.
std::string user_scenario(const std::string& name, bool obstacle) {
  return "name: " + name + "\nstart: [0.0, 0.0]\ngoal: [" + (obstacle ? "5.0" : "1.5") +
         ", 0.0]\naltitude: 1.0\nconstraints:\n  v_max: 0.8\n  kappa_max: 2.5\nobstacles: [" +
         (obstacle ? "{center: [2.5, 0.2], radius: 0.1}" : "") +
         "]\nsensing_range: 2.0\nteam:\n  agents: 2\n  grasp_distance: 1.2\n  robot_radius: 0.3\n";
}

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = out_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "mine");
    std::ofstream(dir_ / "hop.yaml") << user_scenario("user-hop", false);
    std::ofstream(dir_ / "mine" / "obstacle.yaml") << user_scenario("user/obstacle", true);
    std::ofstream(dir_ / "mine" / "notes.txt") << "not a scenario\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// GIVEN a --scenarios folder holding a random_003.yaml the user wrote WHEN compare is asked
// to write its random set there THEN it is refused with one line and the file is untouched,
// and nothing else (not even --out) was made.
TEST_F(CompareCli, AScenariosFolderOfTheUsersIsRefusedAndLeftByteIdentical) {
  const fs::path sc = dir_ / "sc";
  fs::create_directories(sc);
  std::ofstream(sc / "random_003.yaml") << "# mine, not coflow's\nname: mine\n";
  const Outcome o =
      compare({"--scenarios", sc.string(), "--out", (dir_ / "out").string(), "--count", "2"});
  EXPECT_EQ(o.exit_code, 2);
  ASSERT_EQ(o.lines.size(), 1u);
  EXPECT_NE(o.lines[0].find(sc.string()), std::string::npos) << o.lines[0];
  EXPECT_EQ(slurp(sc / "random_003.yaml"), "# mine, not coflow's\nname: mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(sc), fs::directory_iterator()), 1);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// GIVEN an --out folder holding the user's files WHEN compare is asked to write there THEN
// it is refused with exit 2 and one line naming it, and nothing in it is touched.
TEST_F(CompareCli, AForeignOutIsRefusedAndUntouched) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{\"mine\": true}\n";
  std::ofstream(out / "notes.txt") << "mine\n";
  const Outcome o =
      compare({"--out", out.string(), "--count", "1", "--scenario", (dir_ / "hop.yaml").string()});
  EXPECT_EQ(o.exit_code, 2);
  ASSERT_EQ(o.lines.size(), 1u);
  EXPECT_NE(o.lines[0].find("--out " + out.string()), std::string::npos) << o.lines[0];
  EXPECT_EQ(slurp(out / "summary.json"), "{\"mine\": true}\n");
  EXPECT_EQ(slurp(out / "notes.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 2);
}

// GIVEN a scenario file and a folder of them WHEN compared THEN exactly those are flown by
// every planner, under their names (a name with a '/' still writes inside --out), the
// files are left as they were, and no random set is made.
TEST_F(CompareCli, TheUsersScenarioFilesAreFlownUnderTheirNames) {
  const fs::path out = dir_ / "out";
  const std::string hop = slurp(dir_ / "hop.yaml");
  const Outcome o = compare({"--out", out.string(), "--scenario", (dir_ / "hop.yaml").string(),
                             "--scenario", (dir_ / "mine").string()});
  ASSERT_EQ(o.exit_code, 0) << (o.lines.empty() ? "" : o.lines.back());
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j["scenarios"].get<int>(), 2);
  EXPECT_EQ(j["random"].get<int>(), 0);
  ASSERT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["files"][0].get<std::string>(), (dir_ / "hop.yaml").string());
  EXPECT_EQ(j["files"][1].get<std::string>(), (dir_ / "mine" / "obstacle.yaml").string());
  int hop_runs = 0, obstacle_runs = 0;
  for (const auto& r : j["runs"]) {
    hop_runs += r["scenario"] == "user-hop" ? 1 : 0;
    obstacle_runs += r["scenario"] == "user/obstacle" ? 1 : 0;
  }
  const int planners = static_cast<int>(std::size(coflow::planner::kAllMethods));
  EXPECT_EQ(hop_runs, planners);
  EXPECT_EQ(obstacle_runs, planners);
  EXPECT_EQ(j["runs"].size(), static_cast<std::size_t>(2 * planners));
  EXPECT_NE(slurp(out / "runs.csv").find("\nuser/obstacle,hpf,"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "paths_user-hop.csv"));
  EXPECT_TRUE(fs::exists(out / "paths_user_obstacle.csv"));
  EXPECT_FALSE(fs::exists(out / "scenarios"));
  EXPECT_EQ(slurp(dir_ / "hop.yaml"), hop);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "mine"), fs::directory_iterator()), 2);
}

// GIVEN --count over the documented maximum THEN exit 2, one line naming the maximum, and
// nothing written; the maximum itself passes the cap (here to be refused for its --out).
TEST_F(CompareCli, TheCountIsCapped) {
  const int max = coflow::planner::kMaxRandomScenarios;
  const fs::path out = dir_ / "out";
  const Outcome over = compare({"--out", out.string(), "--count", std::to_string(max + 1)});
  EXPECT_EQ(over.exit_code, 2);
  ASSERT_EQ(over.lines.size(), 1u);
  EXPECT_NE(over.lines[0].find("--count"), std::string::npos) << over.lines[0];
  EXPECT_NE(over.lines[0].find(std::to_string(max)), std::string::npos) << over.lines[0];
  EXPECT_FALSE(fs::exists(out));
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine\n";
  const Outcome at = compare({"--out", out.string(), "--count", std::to_string(max)});
  EXPECT_EQ(at.exit_code, 2);
  ASSERT_EQ(at.lines.size(), 1u);
  EXPECT_NE(at.lines[0].find("--out"), std::string::npos) << at.lines[0];
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
}

// GIVEN an earlier comparison in --out WHEN compared again THEN its files are replaced
// (it is compare's own folder, random set in OUT/scenarios included); progress lines go to
// stderr unless --quiet; a scenario given from inside the folder to be replaced is refused.
TEST_F(CompareCli, AnEarlierComparisonIsReplacedAndProgressIsShownUnlessQuiet) {
  const fs::path out = dir_ / "out";
  const Outcome first =
      compare({"--out", out.string(), "--count", "1", "--scenario", (dir_ / "hop.yaml").string()});
  ASSERT_EQ(first.exit_code, 0) << (first.lines.empty() ? "" : first.lines.back());
  EXPECT_EQ(count_lines_with(first, "2/2 scenarios flown"), 1);
  EXPECT_TRUE(fs::exists(out / "paths_user-hop.csv"));
  const std::string random_1 = slurp(out / "scenarios" / "random_000.yaml");
  EXPECT_NE(random_1.find("--seed 1"), std::string::npos);

  const Outcome second = compare({"--out", out.string(), "--count", "1", "--seed", "2",
                                  "--scenario", (dir_ / "mine").string(), "--quiet"});
  ASSERT_EQ(second.exit_code, 0) << (second.lines.empty() ? "" : second.lines.back());
  EXPECT_EQ(count_lines_with(second, "scenarios flown"), 0);
  EXPECT_FALSE(fs::exists(out / "paths_user-hop.csv"));
  EXPECT_TRUE(fs::exists(out / "paths_user_obstacle.csv"));
  EXPECT_NE(slurp(out / "scenarios" / "random_000.yaml").find("--seed 2"), std::string::npos);

  const Outcome inside =
      compare({"--out", out.string(), "--scenario", (out / "scenarios").string()});
  EXPECT_EQ(inside.exit_code, 2);
  ASSERT_EQ(inside.lines.size(), 1u);
  EXPECT_TRUE(fs::exists(out / "scenarios" / "random_000.yaml"));
}

// GIVEN two scenarios of one name THEN exit 2 with one line naming both: the name keys the
// rows of runs.csv and the paths file.
TEST_F(CompareCli, TwoScenariosOfOneNameAreRefused) {
  const std::string hop = (dir_ / "hop.yaml").string();
  const fs::path out = dir_ / "out";
  const Outcome o = compare({"--out", out.string(), "--scenario", hop, "--scenario", hop});
  EXPECT_EQ(o.exit_code, 2);
  ASSERT_EQ(o.lines.size(), 1u);
  EXPECT_NE(o.lines[0].find("user-hop"), std::string::npos) << o.lines[0];
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
