// Runs that cannot hurt each other or the user (issue #11), with real processes:
// two runs on one DDS domain at once, a launcher killed with each signal, user files and
// hostile folder names.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using coflow::testing::Child;
using namespace coflow::testing::system;

coflow::testing::Child coflow_run(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"run"};
  args.insert(args.end(), extra.begin(), extra.end());
  return Child(coflow::testing::binary("tools/coflow"), args);
}

// GIVEN two lockstep runs of one scenario on the same DDS domain at the same time WHEN both
// fly THEN each is byte-identical to the scenario flown alone: their partitions keep every
// sample of one away from the other.
TEST(Isolation, TwoRunsOnOneDomainAtOnceEachEqualARunAlone) {
  coflow::testing::ShmJanitor janitor;
  const std::string scenario = scenario_file("single_obstacle");
  const FlightResult alone = fly(scenario, "alone");
  ASSERT_EQ(alone.exit_code, 0) << tail(alone);
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  const std::string prefix = coflow::testing::unique_topic_prefix();
  const fs::path out_a = out_dir("same_a"), out_b = out_dir("same_b");
  Child a = coflow_run({"--scenario", scenario, "--out", out_a.string(), "--domain", domain,
                        "--topic-prefix", prefix, "--quiet"});
  Child b = coflow_run({"--scenario", scenario, "--out", out_b.string(), "--domain", domain,
                        "--topic-prefix", prefix, "--quiet"});
  const auto ca = a.wait_exit(240s), cb = b.wait_exit(240s);
  ASSERT_TRUE(ca && cb);
  EXPECT_EQ(*ca, 0) << (a.lines().empty() ? "" : a.lines().back());
  EXPECT_EQ(*cb, 0) << (b.lines().empty() ? "" : b.lines().back());
  const std::string truth = slurp(alone.out / "truth.csv");
  EXPECT_GT(truth.size(), 10000u);
  EXPECT_TRUE(slurp(out_a / "truth.csv") == truth) << "run A differs from the run alone";
  EXPECT_TRUE(slurp(out_b / "truth.csv") == truth) << "run B differs from the run alone";
  fs::remove_all(alone.out);
  fs::remove_all(out_a);
  fs::remove_all(out_b);
}

// The processes whose parent is `pid` (from /proc).
std::set<pid_t> children_of(pid_t pid) {
  std::set<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == pid) out.insert(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

// GIVEN a wall-clock run (minutes of flight left) WHEN `coflow run` is killed with SIGKILL,
// or gets SIGHUP (a closed terminal), SIGTERM or SIGINT (Ctrl-C) THEN none of its processes
// is left flying.
class NoOrphans : public ::testing::TestWithParam<int> {};

TEST_P(NoOrphans, GivenTheLauncherKilledThenEveryChildEnds) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("orphans_" + std::to_string(GetParam()));
  Child run =
      coflow_run({"--scenario", scenario_file("single_obstacle"), "--out", out.string(), "--clock",
                  "wall", "--domain", std::to_string(coflow::testing::test_domain_id()),
                  "--topic-prefix", coflow::testing::unique_topic_prefix(), "--quiet"});
  // The simulator, the planner and two agents are started at once; wait (bounded) for them.
  std::set<pid_t> kids;
  for (int i = 0; i < 200 && kids.size() < 4; ++i) {
    ASSERT_FALSE(run.wait_exit(50ms)) << "the run ended before it was killed";
    kids = children_of(run.pid());
  }
  ASSERT_EQ(kids.size(), 4u);
  std::vector<int> pidfds;
  for (pid_t k : kids) {
    janitor.track(k);
    const int fd = static_cast<int>(syscall(SYS_pidfd_open, k, 0));
    ASSERT_GE(fd, 0);
    pidfds.push_back(fd);
  }
  run.signal(GetParam());
  ASSERT_TRUE(run.wait_exit(15s));
  // Each child's pidfd becomes readable when it has exited, whoever its parent is now.
  const auto until = std::chrono::steady_clock::now() + 10s;
  std::size_t gone = 0;
  for (int fd : pidfds) {
    pollfd p{fd, POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (poll(&p, 1, static_cast<int>(std::max<std::int64_t>(0, left.count()))) == 1) ++gone;
    close(fd);
  }
  EXPECT_EQ(gone, kids.size()) << "children of a killed coflow run kept flying";
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Signals, NoOrphans, ::testing::Values(SIGKILL, SIGHUP, SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(i.param == SIGKILL   ? "SIGKILL"
                                              : i.param == SIGHUP  ? "SIGHUP"
                                              : i.param == SIGTERM ? "SIGTERM"
                                                                   : "SIGINT");
                         });

// GIVEN a folder holding files coflow did not write WHEN a run or a plan is asked to write
// there THEN it is refused with one line and nothing in it is touched.
TEST(Isolation, AFolderWithTheUsersFilesIsNeverTouched) {
  const fs::path dir = out_dir("users_folder");
  fs::create_directories(dir / "logs");
  std::ofstream(dir / "logs" / "my_notes.log") << "mine\n";
  std::ofstream(dir / "summary.json") << "{\"mine\": true}\n";
  for (const std::string cmd : {"run", "plan"}) {
    Child c(coflow::testing::binary("tools/coflow"),
            {cmd, "--scenario", scenario_file("single_obstacle"), "--out", dir.string()});
    const auto code = c.wait_exit(60s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 2) << cmd;
    ASSERT_EQ(c.lines().size(), 1u) << cmd;
    EXPECT_NE(c.lines().back().find(dir.string()), std::string::npos) << c.lines().back();
  }
  EXPECT_EQ(slurp(dir / "logs" / "my_notes.log"), "mine\n");
  EXPECT_EQ(slurp(dir / "summary.json"), "{\"mine\": true}\n");
  fs::remove_all(dir);
}

// GIVEN an earlier coflow plan in a folder WHEN it is planned again THEN its files are
// replaced (it is coflow's own folder).
TEST(Isolation, AnEarlierPlanIsReplaced) {
  const fs::path dir = out_dir("plan_again");
  for (int i = 0; i < 2; ++i) {
    Child c(coflow::testing::binary("tools/coflow"),
            {"plan", "--scenario", scenario_file("single_obstacle"), "--out", dir.string()});
    const auto code = c.wait_exit(60s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 0) << i << ": " << (c.lines().empty() ? "" : c.lines().back());
  }
  EXPECT_TRUE(fs::exists(dir / "centroid.csv"));
  fs::remove_all(dir);
}

// GIVEN the folder of an earlier wall-clock run (the simulator's ticks.csv beside the truth,
// its --record file) WHEN it is used again THEN it is coflow's and its files are replaced: a
// second run into the same --out was refused, "holds ticks.csv (flight.mcap), which coflow
// did not write".
TEST(Isolation, AnEarlierWallClockRunsFolderIsReplaced) {
  const fs::path dir = out_dir("wall_again");
  fs::create_directories(dir / "logs");
  std::ofstream(dir / ".coflow") << "coflow run\n";
  for (const char* f : {"truth.csv", "ticks.csv", "summary.json", "sim_summary.json",
                        "planner_summary.json", "coflow_agent_1_summary.json", "flight.mcap"}) {
    std::ofstream(dir / f) << "x\n";
  }
  std::ofstream(dir / "logs" / "coflow_sim.log") << "x\n";
  Child c(coflow::testing::binary("tools/coflow"),
          {"plan", "--scenario", scenario_file("single_obstacle"), "--out", dir.string()});
  const auto code = c.wait_exit(60s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << (c.lines().empty() ? "" : c.lines().back());
  EXPECT_FALSE(fs::exists(dir / "ticks.csv"));
  EXPECT_FALSE(fs::exists(dir / "flight.mcap"));
  EXPECT_TRUE(fs::exists(dir / "centroid.csv"));
  fs::remove_all(dir);
}

// GIVEN a folder name that is shell syntax WHEN it is plotted THEN no shell runs it: it is
// just a name (here: no such folder, exit 2, and the command inside never ran); and a
// real folder whose name has an apostrophe plots.
TEST(Isolation, APlotNeverRunsAShell) {
  const fs::path work = out_dir("shell");
  fs::create_directories(work);
  const fs::path pwned = work / "PWNED";
  Child c(coflow::testing::binary("tools/coflow"), {"plot", "x';touch " + pwned.string() + ";'"});
  const auto code = c.wait_exit(30s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 2);
  EXPECT_FALSE(fs::exists(pwned));
  Child p(coflow::testing::binary("tools/coflow"),
          {"plan", "--scenario", scenario_file("single_obstacle"), "--out",
           (work / "o'brien's plan").string()});
  const auto pc = p.wait_exit(60s);
  ASSERT_TRUE(pc);
  ASSERT_EQ(*pc, 0) << (p.lines().empty() ? "" : p.lines().back());
  fs::remove(work / "o'brien's plan" / "plan.png");
  Child q(coflow::testing::binary("tools/coflow"), {"plot", (work / "o'brien's plan").string()});
  const auto qc = q.wait_exit(60s);
  ASSERT_TRUE(qc);
  EXPECT_EQ(*qc, 0) << (q.lines().empty() ? "" : q.lines().back());
  EXPECT_TRUE(fs::exists(work / "o'brien's plan" / "plan.png"));
  fs::remove_all(work);
}

// GIVEN a run's folder (truth.csv, summary.json naming its scenario) whose first row has no
// setpoint yet (nan) and which starts at rest, where the setpoint's published curvature is
// large WHEN it is plotted THEN it plots (run.png; the curvature below 0.02 m/s is left
// out, as the planner's max_kappa does).
TEST(Isolation, ARunFolderPlots) {
  const fs::path dir = out_dir("plot_run");
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json")
      << "{\"scenario_file\": \"" << scenario_file("single_obstacle")
      << "\", \"reached\": true, \"arrival_time_s\": 0.3, \"min_clearance_m\": 0.5}\n";
  std::ofstream truth(dir / "truth.csv");
  truth << "t,payload_x,payload_y,payload_z,agent1_x,agent1_y,agent1_z,agent2_x,agent2_y,"
           "agent2_z,internal_force_n,max_rotor_speed_ratio,payload_vx,payload_vy,setpoint_x,"
           "setpoint_y,setpoint_kappa\n";
  for (int i = 0; i < 40; ++i) {
    const double t = 0.01 * i;
    const double x = 0.5 * t * t;  // from rest: kappa of a path at rest is rounding
    truth << t << "," << x << ",0,1.2," << x - 0.5 << ",0,1.6," << x + 0.5 << ",0,1.6,0.01,0.7,"
          << t << ",0,";
    if (i == 0) {
      truth << "nan,nan,nan\n";  // no setpoint yet
    } else {
      truth << x << ",0," << (i < 4 ? 50.0 : 0.1) << "\n";
    }
  }
  truth.close();
  Child q(coflow::testing::binary("tools/coflow"), {"plot", dir.string()});
  const auto qc = q.wait_exit(60s);
  ASSERT_TRUE(qc);
  EXPECT_EQ(*qc, 0) << (q.lines().empty() ? "" : q.lines().back());
  EXPECT_TRUE(fs::exists(dir / "run.png"));
  fs::remove_all(dir);
}

// GIVEN a recording whose last row was torn (its writer killed mid-write) WHEN it is
// plotted THEN the rest is plotted, with one warning line.
TEST(Isolation, ATornLastRowIsSkippedWithOneWarning) {
  const fs::path dir = out_dir("torn");
  Child p(coflow::testing::binary("tools/coflow"),
          {"plan", "--scenario", scenario_file("single_obstacle"), "--out", dir.string()});
  const auto pc = p.wait_exit(60s);
  ASSERT_TRUE(pc);
  ASSERT_EQ(*pc, 0);
  std::string csv = slurp(dir / "centroid.csv");
  csv.resize(csv.size() - 7);  // the last row cut inside a number, without its newline
  std::ofstream(dir / "centroid.csv", std::ios::trunc) << csv;
  fs::remove(dir / "plan.png");
  Child q(coflow::testing::binary("tools/coflow"), {"plot", dir.string()});
  const auto qc = q.wait_exit(60s);
  ASSERT_TRUE(qc);
  EXPECT_EQ(*qc, 0);
  int warnings = 0;
  for (const auto& l : q.lines()) warnings += l.find("torn last row") != std::string::npos ? 1 : 0;
  EXPECT_EQ(warnings, 1);
  EXPECT_TRUE(fs::exists(dir / "plan.png"));
  fs::remove_all(dir);
}

// GIVEN a recording of a flight (the payload and both agents, as motion capture would
// see them, cut off half-way) WHEN the same scenario flies in lockstep with the recording
// replayed through the bridge THEN the replay keeps the run's pace: the leader sees the
// payload where the recording puts it at each tick (a burst would show it at the goal
// from the start), the bridge stays up after the recording ends, and the flight is the
// same one (the simulator stands in for the aircraft, not for motion capture).
TEST(Replay, ARecordingIsReplayedAtTheRunsPaceAndTheRunFlies) {
  coflow::testing::ShmJanitor janitor;
  const FlightResult first = fly(scenario_file("single_obstacle"), "recorded");
  ASSERT_EQ(first.exit_code, 0) << tail(first);
  // truth.csv -> one CSV per body (t_ns, x, y, z, qw, qx, qy, qz), half the flight.
  std::ifstream truth(first.out / "truth.csv");
  std::string line;
  std::getline(truth, line);
  const fs::path dir = out_dir("recording");
  fs::create_directories(dir);
  std::vector<std::ofstream> body;
  for (int b = 0; b <= 2; ++b) body.emplace_back(dir / ("body" + std::to_string(b) + ".csv"));
  std::vector<std::string> rows;
  while (std::getline(truth, line)) rows.push_back(line);
  ASSERT_GT(rows.size(), 200u);
  for (std::size_t r = 0; r < rows.size() / 2; ++r) {
    std::vector<double> v;
    std::stringstream s(rows[r]);
    for (std::string c; std::getline(s, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    const long long t_ns = std::llround(v[0] * 1e9);
    for (int b = 0; b <= 2; ++b) {
      body[static_cast<std::size_t>(b)] << t_ns << "," << v[1 + 3 * b] << "," << v[2 + 3 * b] << ","
                                        << v[3 + 3 * b] << ",1,0,0,0\n";
    }
  }
  for (auto& f : body) f.close();
  const fs::path scenario = dir / "replay.yaml";
  std::ofstream(scenario) << slurp(scenario_file("single_obstacle"))
                          << "mocap:\n  source: csv\n  up_axis: z\n"
                          << "  files:\n"
                          << "    - {rigid_body: 0, path: " << (dir / "body0.csv").string() << "}\n"
                          << "    - {rigid_body: 1, path: " << (dir / "body1.csv").string() << "}\n"
                          << "    - {rigid_body: 2, path: " << (dir / "body2.csv").string() << "}\n"
                          << "  bodies: [{rigid_body: 0, agent: 0}, {rigid_body: 1, agent: 1}, "
                             "{rigid_body: 2, agent: 2}]\n";
  const FlightResult replay = fly(scenario.string(), "replayed");
  ASSERT_EQ(replay.exit_code, 0) << tail(replay);
  EXPECT_TRUE(slurp(replay.out / "truth.csv") == slurp(first.out / "truth.csv"))
      << "the replay changed the flight";
  const auto& planner = replay.summary["planner"];
  EXPECT_GT(planner.value("payload_poses", 0), 100) << planner.dump();
  // Paced: the payload the leader sees is where the recording says, tick by tick (within
  // the flight's own tracking error plus a tick of delivery); a burst would put it metres off.
  EXPECT_LT(planner.value("payload_to_setpoint_max_m", 1e9),
            first.summary.value("max_tracking_error_m", 0.0) + 0.05)
      << planner.dump();
  const auto& bridge = replay.summary["mocap_bridge"];
  EXPECT_EQ(bridge.value("end", ""), "end of stream") << bridge.dump();
  EXPECT_GE(bridge.value("poses_published", 0), static_cast<int>(3 * (rows.size() / 2)) - 3)
      << bridge.dump();
  fs::remove_all(first.out);
  fs::remove_all(replay.out);
  fs::remove_all(dir);
}

}  // namespace
