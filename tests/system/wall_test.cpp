// Wall-clock system tests, run alone (they measure real-time behaviour): the contract's
// SIGTERM stop within 1 s, a flight in real time, the hardware pose path over NatNet,
// and failsafes with real faults in real
// processes: the leader killed, a peer agent frozen (SIGSTOP) and thawed, the motion-capture
// bridge frozen. Each failsafe test measures the time from the fault to the agents'
// failsafe (CLOCK_MONOTONIC in both the test and the agents) and checks in truth.csv what
// the aircraft then did.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "coflow/runtime/stats.hpp"
#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using coflow::testing::Child;
using nlohmann::json;
using namespace coflow::testing::system;

// Upper bound on fault -> failsafe: the 50 ms input time-out, one 5 ms control period and
// up to 245 ms of scheduling delay on a loaded 2-core CI machine.
constexpr double kDetectBoundMs = 300.0;

using coflow::testing::line_field;
using coflow::testing::monotonic_ns;

// truth.csv as columns by name.
struct Truth {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int col(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
  double at(std::size_t row, const std::string& n) const {
    return rows[row][static_cast<std::size_t>(col(n))];
  }
};

Truth read_truth(const fs::path& p) {
  Truth t;
  std::ifstream in(p);
  std::string line;
  if (std::getline(in, line)) {
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) t.names.push_back(c);
  }
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) r.push_back(std::strtod(c.c_str(), nullptr));
    if (r.size() == t.names.size()) t.rows.push_back(r);
  }
  return t;
}

// One wall-clock team: simulator, planner, two agents and (NatNet) the bridge, each its
// own process, started directly so that one can be stopped or killed.
class Team {
 public:
  Team(const std::string& tag, const std::string& extra_yaml, bool bridge) {
    out_ = fs::temp_directory_path() / ("coflow_failsafe_" + std::to_string(getpid()) + "_" + tag);
    fs::remove_all(out_);
    fs::create_directories(out_);
    scenario_ = out_ / "scenario.yaml";
    std::ofstream(scenario_) << slurp(fs::path(COFLOW_SOURCE_DIR) /
                                      "tests/system/failsafe_hop.yaml")
                             << extra_yaml;
    domain_ = std::to_string(coflow::testing::test_domain_id());
    prefix_ = coflow::testing::unique_topic_prefix() + tag + "/";
    const std::vector<std::string> common = {
        "--scenario", scenario_.string(), "--out", out_.string(),    "--clock",
        "wall",       "--domain",         domain_, "--topic-prefix", prefix_};
    auto with = [&](std::vector<std::string> a) {
      a.insert(a.end(), common.begin(), common.end());
      return a;
    };
    using coflow::testing::binary;
    agents_.push_back(
        std::make_unique<Child>(binary("agent/node/coflow_agent"), with({"--id", "1"})));
    agents_.push_back(
        std::make_unique<Child>(binary("agent/node/coflow_agent"), with({"--id", "2"})));
    planner_ = std::make_unique<Child>(binary("planner/node/coflow_planner"), with({}));
    if (bridge)
      bridge_ = std::make_unique<Child>(binary("mocap_bridge/node/coflow_mocap_bridge"), with({}));
    sim_ = std::make_unique<Child>(binary("sim/node/coflow_sim"), with({}));
  }
  ~Team() {
    for (Child* c : all()) {
      if (c->running()) c->signal(SIGCONT);
    }
    sim_.reset();
    agents_.clear();
    planner_.reset();
    bridge_.reset();
    janitor_.clean();
    // A failed run's recording and logs stay, for the post-mortem.
    if (::testing::Test::HasFailure()) {
      std::cerr << "kept the run's recording in " << out_.string() << "\n";
    } else {
      fs::remove_all(out_);
    }
  }
  std::vector<Child*> all() {
    std::vector<Child*> v = {sim_.get(), planner_.get(), agents_[0].get(), agents_[1].get()};
    if (bridge_) v.push_back(bridge_.get());
    return v;
  }
  Child& sim() { return *sim_; }
  Child& planner() { return *planner_; }
  Child& bridge() { return *bridge_; }
  Child& agent(int id) { return *agents_[static_cast<std::size_t>(id - 1)]; }
  const fs::path& out() const { return out_; }
  // `coflow mission <command>` to this team (planner and both agents): when it was
  // written (CLOCK_MONOTONIC, as the tool reports it), or -1 when it failed.
  std::int64_t mission(const std::string& command) {
    Child m(coflow::testing::binary("tools/coflow"),
            {"mission", command, "--expect", "3", "--domain", domain_, "--topic-prefix", prefix_});
    const auto code = m.wait_exit(15s);
    const auto sent = m.wait_for_line("sent t_ns=", 0ms);
    if (!code || *code != 0 || !sent) return -1;
    return line_field(*sent, "t_ns");
  }
  // Blocks until the leader cruises (the team is flying at speed).
  // Then records the shared memory every process maps (a killed one leaves it behind).
  bool cruising() {
    if (!planner_->wait_for_line("-> cruising", 30s)) {
      ADD_FAILURE() << "the team never got going:\n" << tails();
      return false;
    }
    for (Child* c : all()) janitor_.track(c->pid());
    return true;
  }
  // After the run: the simulator's end, then the whole recording.
  bool finish() {
    const auto code = sim_->wait_exit(40s);
    return code && *code == 0;
  }
  // The last lines of every process, to say why a run went wrong.
  std::string tails() {
    std::string s;
    const char* names[] = {"sim", "planner", "agent 1", "agent 2", "bridge"};
    std::size_t k = 0;
    for (Child* c : all()) {
      c->drain();
      const auto& l = c->lines();
      s += std::string("-- ") + names[k++] + "\n";
      for (std::size_t i = l.size() > 8 ? l.size() - 8 : 0; i < l.size(); ++i) s += l[i] + "\n";
    }
    return s;
  }
  nlohmann::json summary(const std::string& file) const {
    std::ifstream in(out_ / file);
    return nlohmann::json::parse(in, nullptr, false);
  }

 private:
  coflow::testing::ShmJanitor janitor_;
  fs::path out_;
  fs::path scenario_;
  std::string domain_, prefix_;
  std::vector<std::unique_ptr<Child>> agents_;
  std::unique_ptr<Child> planner_, bridge_, sim_;
};

// Time from `fault_ns` to agent's first "mode=<mode>" change stamped at or after it
// (an earlier one, say a transient hold on a loaded machine, is not this fault's).
double failsafe_ms(Child& agent, const std::string& mode, std::int64_t fault_ns, std::size_t from,
                   std::string* line_out, std::chrono::milliseconds timeout = 5s) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (std::size_t i = from;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return -1.0;
    const auto hit = agent.wait_for_line("mode=" + mode + " ", left, i);
    if (!hit) return -1.0;
    for (; i < agent.lines().size() && agent.lines()[i] != *hit; ++i) {
    }
    ++i;
    const std::int64_t t_ns = line_field(*hit, "t_ns");
    if (t_ns < fault_ns) continue;
    if (line_out != nullptr) *line_out = *hit;
    return 1e-6 * static_cast<double>(t_ns - fault_ns);
  }
}

// Lines printed so far, everything in the pipe included.
std::size_t mark(Child& c) {
  c.drain();
  return c.lines().size();
}

// Both agents' first change to hold after `fault_ns` (each from its line `from[i]` on):
// within the bound, and its FAILSAFE line (in `line`) naming `fault`.
void both_hold(Team& team, const std::string& fault, std::int64_t fault_ns,
               const std::array<std::size_t, 2>& from, std::array<double, 2>& ms,
               std::array<std::string, 2>& line) {
  for (std::size_t i = 0; i < 2; ++i) {
    ms[i] = failsafe_ms(team.agent(static_cast<int>(i) + 1), "hold", fault_ns, from[i], &line[i]);
    ASSERT_GE(ms[i], 0.0) << "agent " << i + 1 << " never held";
    EXPECT_NE(line[i].find("faults=" + fault), std::string::npos) << line[i];
    EXPECT_LE(ms[i], kDetectBoundMs) << line[i];
  }
}

// GIVEN a team cruising WHEN the leader is killed THEN both agents hold within the bound,
// brake to rest where they are, and stay there, short of the goal, at altitude.
TEST(WallFailsafe, GivenTheLeaderDiesThenTheAgentsHoldPositionInBoundedTime) {
  Team team("leader", "", false);
  ASSERT_TRUE(team.cruising()) << "the team never got going";
  const std::array<std::size_t, 2> from = {mark(team.agent(1)), mark(team.agent(2))};
  const std::int64_t fault_ns = monotonic_ns();
  team.planner().signal(SIGKILL);
  std::array<double, 2> ms{};
  std::array<std::string, 2> line;
  ASSERT_NO_FATAL_FAILURE(both_hold(team, "setpoint", fault_ns, from, ms, line));
  // No lower bound: the time-out runs from the last setpoint received, which a planner
  // already late before the kill makes older. The exact timing (the first cycle past
  // 50 ms) is pinned in sim time by tests/agent/failsafe_test.cpp.
  RecordProperty("leader_lost_to_hold_ms", static_cast<int>(std::max(ms[0], ms[1])));
  ASSERT_TRUE(team.finish());
  const Truth t = read_truth(team.out() / "truth.csv");
  ASSERT_GT(t.rows.size(), 200u);
  // The last second: at rest (the braking takes 0.8 / 1.0 = 0.8 s), short of the goal.
  for (std::size_t r = t.rows.size() - 100; r < t.rows.size(); ++r) {
    EXPECT_LT(std::hypot(t.at(r, "payload_vx"), t.at(r, "payload_vy")), 0.03)
        << "t=" << t.at(r, "t");
    EXPECT_NEAR(t.at(r, "payload_z"), 1.0, 0.05);
  }
  EXPECT_LT(t.rows.back()[static_cast<std::size_t>(t.col("payload_x"))], 4.0 - 0.5);
  const auto s = team.summary("sim_summary.json");
  EXPECT_FALSE(s.value("reached", true));
  EXPECT_LE(s.value("max_rotor_speed_ratio", 2.0), 1.0);
  EXPECT_EQ(team.summary("coflow_agent_1_summary.json").value("final_mode", ""), "hold");
}

// GIVEN a team cruising WHEN one agent freezes THEN its peer holds within the bound and the
// leader brakes; WHEN it thaws THEN the peer resumes after the resume delay and the team
// still arrives.
TEST(WallFailsafe, GivenAPeerIsLostThenTheOtherHoldsAndResumesWhenItReturns) {
  Team team("peer", "", false);
  ASSERT_TRUE(team.cruising()) << "the team never got going";
  const std::size_t from1 = mark(team.agent(1));
  const std::size_t from_planner = mark(team.planner());
  const std::int64_t fault_ns = monotonic_ns();
  team.agent(2).signal(SIGSTOP);
  std::string hold_line;
  const double hold_ms = failsafe_ms(team.agent(1), "hold", fault_ns, from1, &hold_line);
  const std::size_t after_hold = mark(team.agent(1));
  const std::int64_t thaw_ns = monotonic_ns();
  team.agent(2).signal(SIGCONT);
  ASSERT_GE(hold_ms, 0.0) << "agent 1 never held";
  EXPECT_NE(hold_line.find("faults=peer"), std::string::npos) << hold_line;
  EXPECT_LE(hold_ms, kDetectBoundMs) << hold_line;
  EXPECT_TRUE(team.planner().wait_for_line("holding", 2s, from_planner))
      << "the leader did not hold";
  std::string resume_line;
  const double resume_ms = failsafe_ms(team.agent(1), "nominal", thaw_ns, after_hold, &resume_line);
  ASSERT_GE(resume_ms, 0.0) << "agent 1 never resumed";
  // Resumes after 0.2 s of fresh inputs, less the wake-up of the thawed peer's first state.
  EXPECT_GE(resume_ms, 200.0 - 10.0) << resume_line;
  EXPECT_LE(resume_ms, 200.0 + kDetectBoundMs) << resume_line;
  RecordProperty("peer_lost_to_hold_ms", static_cast<int>(hold_ms));
  RecordProperty("peer_back_to_nominal_ms", static_cast<int>(resume_ms));
  ASSERT_TRUE(team.finish());
  const auto s = team.summary("sim_summary.json");
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  EXPECT_LE(s.value("max_rotor_speed_ratio", 2.0), 1.0);
  EXPECT_EQ(team.summary("coflow_agent_1_summary.json").value("final_mode", ""), "nominal");
  EXPECT_GE(team.summary("planner_summary.json").value("team_holds", 0), 1);
}

// GIVEN a cruising team WHEN a person sends HOLD, then GO, then LAND (`coflow mission`)
// THEN the agents hold, resume, and land down to land_altitude_m.
TEST(WallFailsafe, GivenAnOperatorsHoldGoAndLandThenTheTeamObeys) {
  Team team("mission", "", false);
  ASSERT_TRUE(team.cruising()) << "the team never got going";
  // Measured from the command's write (the tool's discovery of the team is not the
  // team's reaction time).
  std::size_t from = mark(team.agent(1));
  std::int64_t sent_ns = team.mission("hold");
  ASSERT_GT(sent_ns, 0) << "coflow mission hold failed";
  std::string line;
  const double hold_ms = failsafe_ms(team.agent(1), "hold", sent_ns, from, &line);
  ASSERT_GE(hold_ms, 0.0) << "no hold after the operator's HOLD";
  EXPECT_NE(line.find("faults=operator"), std::string::npos) << line;
  EXPECT_LE(hold_ms, kDetectBoundMs) << line;
  from = mark(team.agent(1));
  sent_ns = team.mission("go");
  ASSERT_GT(sent_ns, 0) << "coflow mission go failed";
  const double go_ms = failsafe_ms(team.agent(1), "nominal", sent_ns, from, &line);
  ASSERT_GE(go_ms, 0.0) << "no resume after GO";
  EXPECT_GE(go_ms, 200.0 - 10.0) << line;  // the resume delay
  from = mark(team.agent(2));
  sent_ns = team.mission("land");
  ASSERT_GT(sent_ns, 0) << "coflow mission land failed";
  const double land_ms = failsafe_ms(team.agent(2), "land", sent_ns, from, &line);
  ASSERT_GE(land_ms, 0.0) << "no landing after LAND";
  EXPECT_LE(land_ms, kDetectBoundMs) << line;
  RecordProperty("operator_hold_ms", static_cast<int>(hold_ms));
  RecordProperty("operator_land_ms", static_cast<int>(land_ms));
  ASSERT_TRUE(team.finish());
  const Truth t = read_truth(team.out() / "truth.csv");
  ASSERT_GT(t.rows.size(), 200u);
  EXPECT_NEAR(t.rows.back()[static_cast<std::size_t>(t.col("payload_z"))], 0.4, 0.05);
  EXPECT_EQ(team.summary("coflow_agent_1_summary.json").value("final_mode", ""), "land");
  EXPECT_EQ(team.summary("coflow_agent_2_summary.json").value("final_mode", ""), "land");
}

// GIVEN the hardware pose path (sim -> NatNet -> bridge -> DDS) WHEN the bridge freezes THEN
// the agents hold within the bound, land 0.5 s later (land_after_s) and come down to
// land_altitude_m.
TEST(WallFailsafe, GivenThePosesGoStaleThenTheAgentsHoldThenLand) {
  const int base = coflow::testing::free_udp_port_pair();
  const std::string ports =
      "command_port: " + std::to_string(base) + ", data_port: " + std::to_string(base + 1);
  const std::string natnet =
      "sim:\n  natnet: {enabled: true, " + ports +
      ", up_axis: y}\nmocap:\n  source: natnet\n  server: 127.0.0.1\n  local: 127.0.0.1\n"
      "  command_port: " +
      std::to_string(base) + "\n  data_port: " + std::to_string(base + 1) +
      "\n  up_axis: y\n  bodies:\n    - {rigid_body: 1, agent: 1}\n    - {rigid_body: 2, agent: "
      "2}\n";
  Team team("mocap", natnet, true);
  ASSERT_TRUE(team.cruising()) << "the team never got going";
  const std::array<std::size_t, 2> from = {mark(team.agent(1)), mark(team.agent(2))};
  const std::size_t from1 = from[0], from2 = from[1];
  const std::int64_t fault_ns = monotonic_ns();
  team.bridge().signal(SIGSTOP);
  std::array<double, 2> hold{};
  std::array<std::string, 2> hold_line;
  ASSERT_NO_FATAL_FAILURE(both_hold(team, "mocap", fault_ns, from, hold, hold_line));
  const double hold1 = hold[0], hold2 = hold[1];
  std::string d1, d2;
  const double land1 = failsafe_ms(team.agent(1), "land", fault_ns, from1, &d1);
  const double land2 = failsafe_ms(team.agent(2), "land", fault_ns, from2, &d2);
  ASSERT_GE(land1, 0.0) << "agent 1 never landed";
  ASSERT_GE(land2, 0.0) << "agent 2 never landed";
  // land_after_s counts from the first stale cycle, which is the hold (both are stamps of
  // the same agent's cycles): the first agent to land does so at least 500 ms after its
  // own hold, and a starved loop can only make it later, by up to the scheduling
  // allowance. The other lands on its own time-out or when it hears its peer land,
  // whichever comes first, so possibly a little under 500 ms after its own later hold.
  const bool one_first = land1 <= land2;
  EXPECT_GE(one_first ? land1 - hold1 : land2 - hold2, 500.0) << (one_first ? d1 : d2);
  EXPECT_GE(land1, std::min(hold1 + 500.0, land2)) << d1;
  EXPECT_GE(land2, std::min(hold2 + 500.0, land1)) << d2;
  EXPECT_LE(land1 - hold1, 500.0 + kDetectBoundMs) << d1;
  EXPECT_LE(land2 - hold2, 500.0 + kDetectBoundMs) << d2;
  RecordProperty("pose_stale_to_hold_ms", static_cast<int>(std::max(hold1, hold2)));
  RecordProperty("pose_stale_to_land_ms", static_cast<int>(std::max(land1, land2)));
  ASSERT_TRUE(team.finish());
  const Truth t = read_truth(team.out() / "truth.csv");
  ASSERT_GT(t.rows.size(), 200u);
  EXPECT_NEAR(t.rows.back()[static_cast<std::size_t>(t.col("payload_z"))], 0.4, 0.05);
  double z_min = 1e9;
  for (const auto& r : t.rows)
    z_min = std::min(z_min, r[static_cast<std::size_t>(t.col("payload_z"))]);
  EXPECT_GT(z_min, 0.4 - 0.05) << "the descent overshot land_altitude_m";
  EXPECT_EQ(team.summary("coflow_agent_1_summary.json").value("final_mode", ""), "land");
  EXPECT_EQ(team.summary("coflow_agent_2_summary.json").value("final_mode", ""), "land");
}

// GIVEN a short hop WHEN flown on the wall clock THEN it runs in real time and arrives.
TEST(System, WallClockRunArrivesInRealTime) {
  const FlightResult r =
      fly(std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml", "wall", "wall");
  ASSERT_EQ(r.exit_code, 0) << tail(r);
  EXPECT_TRUE(r.summary.value("reached", false));
  const double factor = r.summary.value("realtime_factor", 0.0);
  // Real time: a loop paced on absolute deadlines cannot run ahead of the wall clock
  // (a lockstep run of the same hop goes 4-5x faster). How far behind a loaded machine
  // falls is speed, not correctness: measured in docs/results.md, not asserted here.
  EXPECT_LT(factor, 1.05);
  EXPECT_GT(factor, 0.0);
  EXPECT_EQ(r.summary.value("clock", ""), "wall");
  // ticks.csv: one row per tick run (0 .. the last, which the summary counts), each agent's
  // command age and the tick's lateness, never negative (the tick waits for its deadline).
  const Truth ticks = read_truth(r.out / "ticks.csv");
  ASSERT_EQ(ticks.names.size(), 5u);  // t, late_ms, answer_wait_ms, age_1, age_2
  EXPECT_EQ(ticks.names[3], "age_1");
  std::ifstream sim_in(r.out / "sim_summary.json");
  const json sim = json::parse(sim_in, nullptr, false);
  ASSERT_TRUE(sim.is_object());
  EXPECT_EQ(ticks.rows.size(), sim.value("ticks", 0u) + 1);
  std::size_t answered_at_once = 0;
  std::array<bool, 2> answered_once{false, false};
  for (const auto& row : ticks.rows) {
    EXPECT_GE(row[1], 0.0);
    for (std::size_t a = 0; a < 2; ++a) {
      const double age = row[3 + a];
      if (age >= 0.0) answered_once[a] = true;
      // -1 (no answer yet) only before the agent's first answer.
      EXPECT_TRUE(age >= 0.0 || (age == -1.0 && !answered_once[a])) << age;
    }
    answered_at_once += row[3] == 0.0 && row[4] == 0.0 ? 1 : 0;
  }
  EXPECT_TRUE(answered_once[0] && answered_once[1]);
  // A tick the window closed on with every answer is a row with every age 0, and only those.
  EXPECT_EQ(sim.value("answer_window", json::object()).value("answered", 0u), answered_at_once);
  fs::remove_all(r.out);
}

// q-quantile of truth.csv's internal force (-1: no rows).
double force_quantile(const fs::path& out, double q) {
  const Truth t = read_truth(out / "truth.csv");
  std::vector<double> f;
  for (std::size_t i = 0; i < t.rows.size(); ++i) f.push_back(t.at(i, "internal_force_n"));
  return coflow::runtime::percentile(f, q);
}

// Issue 16: on the wall clock the agents' loops are not synchronised, and the internal force
// was 10-16x lockstep's at p99 (1.1-1.7 N against 0.105 N on this course) and 17x at p90
// (0.46 N against 0.027 N). Each agent now cycles on its onboard state, carries its inputs
// to that state's instant, integrates the estimator's clock, and the simulator's rotors take the
// answer to the state just published, and the estimator's clock never counts an interval twice.
// What that held, measured over 11 runs on 2026-12-23: p90 2.6-4.2x lockstep's, p99
// 1.2-5.9x; since the formation target rides on the centroid setpoint (docs/results.md,
// "Wall clock", finding 3), 24 runs: p90 2.0-3.2x, p99 1.1-3.3x. Re-measured for this
// bound on 2026-12-25 with this test, 17 runs with the flight under SCHED_RR (`chrt -r 5`,
// ahead of the ten compilers that shared the two cores: as on a quiet machine): p90
// 1.33-2.56x, p99 1.00-5.38x (median 1.74x; 3 of 17 over 4x, each with 10-19 ticks whose
// rotors flew a command 2+ ticks old: a stall). So 4x at p90 (1.6x the worst) and 8x at
// p99 (1.5x the worst), both failing the old behaviour (17x, 10-16x). At normal priority
// beside those compilers, 7 runs gave p90 9-12x and p99 5.0-7.5x: a machine that busy fails
// this test (SERIAL keeps other tests away, not other users). The late wake-ups are the
// machine's; `LateCycle.*` (team_flight_test.cpp) holds the late cycle exactly.
TEST(System, WallClockTeamSqueezesItsPayloadAboutAsLittleAsInLockstep) {
  const std::string scenario = scenario_file("single_obstacle");
  const FlightResult lock = fly(scenario, "force_lockstep");
  ASSERT_EQ(lock.exit_code, 0) << tail(lock);
  const FlightResult wall = fly(scenario, "force_wall", "wall");
  ASSERT_EQ(wall.exit_code, 0) << tail(wall);
  ASSERT_TRUE(wall.summary.value("reached", false));
  const double p90_lock = force_quantile(lock.out, 0.90);
  const double p90_wall = force_quantile(wall.out, 0.90);
  const double p99_lock = force_quantile(lock.out, 0.99);
  const double p99_wall = force_quantile(wall.out, 0.99);
  ASSERT_GT(p90_lock, 0.0);
  // How many ticks the answers made the simulator's window is timing (docs/results.md
  // measures it), not asserted here; it is printed to read a run by.
  std::ifstream in(wall.out / "sim_summary.json");
  const json sim = json::parse(in, nullptr, false);
  const std::string window =
      sim.is_object() ? sim.value("answer_window", json()).dump() : std::string("?");
  // And what the tail comes from (docs/results.md): ticks some agent's rotors flew a command
  // two or more ticks old, and the simulator's own worst lateness.
  const Truth ticks = read_truth(wall.out / "ticks.csv");
  int old_commands = 0;
  double worst_late_ms = 0.0;
  for (const auto& row : ticks.rows) {
    old_commands += std::max(row[3], row[4]) >= 2.0 ? 1 : 0;
    worst_late_ms = std::max(worst_late_ms, row[1]);
  }
  std::printf(
      "internal force p90 lockstep %.3f N, wall %.3f N; p99 lockstep %.3f N, wall %.3f N; "
      "answer window %s; %d ticks with a command 2+ ticks old, simulator %.1f ms late at "
      "worst\n",
      p90_lock, p90_wall, p99_lock, p99_wall, window.c_str(), old_commands, worst_late_ms);
  RecordProperty("p99_wall_over_lockstep", std::to_string(p99_wall / p99_lock));
  EXPECT_LT(p90_wall, 4.0 * p90_lock) << "answer window " << window;
  EXPECT_LT(p99_wall, 8.0 * p99_lock) << "answer window " << window;
  fs::remove_all(lock.out);
  fs::remove_all(wall.out);
}

}  // namespace

namespace {

// GIVEN `coflow latency` WHEN it measures this computer THEN it reports each CPU's
// wake-ups (how many, their lateness) and the count over the threshold, whose sum is the
// last line's; a bad duration is one line and exit 2. What the lateness is, is the
// machine's: measured in docs/results.md, not asserted.
TEST(System, LatencyProbeReportsEachCpusWakeUps) {
  coflow::testing::Child probe(coflow::testing::binary("tools/coflow"),
                               {"latency", "--duration", "0.2", "--threshold-ms", "0"});
  const auto code = probe.wait_exit(20s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0);
  std::size_t cpus = 0;
  long over_sum = 0;
  for (const std::string& line : probe.lines()) {
    unsigned cpu = 0;
    long wakeups = 0;
    long over = 0;
    double period = 0, p50 = 0, p99 = 0, max = 0, threshold = 0;
    if (std::sscanf(line.c_str(),
                    "cpu %u: %ld wake-ups after %lf ms sleeps, late p50 %lf ms, p99 %lf ms, max "
                    "%lf ms, %ld over %lf ms",
                    &cpu, &wakeups, &period, &p50, &p99, &max, &over, &threshold) == 8) {
      EXPECT_EQ(cpu, cpus);
      // 0.2 s of 1 ms sleeps: at most 200 wake-ups, and some however loaded the machine.
      EXPECT_GT(wakeups, 0);
      EXPECT_LE(wakeups, 200);
      EXPECT_LE(p50, p99);
      EXPECT_LE(p99, max);
      EXPECT_GE(p50, 0.0);
      // A threshold of 0: every wake-up that came later than its deadline, i.e. all of them.
      EXPECT_EQ(over, wakeups);
      over_sum += over;
      ++cpus;
    }
  }
  EXPECT_EQ(cpus, static_cast<std::size_t>(std::thread::hardware_concurrency()));
  ASSERT_FALSE(probe.lines().empty());
  long total = -1;
  std::sscanf(probe.lines().back().c_str(), "%ld wake-ups over", &total);
  EXPECT_EQ(total, over_sum) << probe.lines().back();

  coflow::testing::Child bad(coflow::testing::binary("tools/coflow"),
                             {"latency", "--duration", "-1"});
  const auto bad_code = bad.wait_exit(10s);
  ASSERT_TRUE(bad_code);
  EXPECT_EQ(*bad_code, 2);
  ASSERT_EQ(bad.lines().size(), 1u);
  EXPECT_NE(bad.lines()[0].find("--duration"), std::string::npos) << bad.lines()[0];
}

// The hardware path: simulator -> NatNet over UDP (Y-up, like Motive) -> coflow_mocap_bridge
// -> the DDS pose topic -> a subscriber (`coflow topic echo`), all real processes.
TEST(System, NatNetHardwarePathDeliversPosesInTheZUpWorld) {
  coflow::testing::ShmJanitor janitor;
  const fs::path scenario = natnet_hop_on_free_ports("natnet");
  const fs::path out = out_dir("natnet");
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  const std::string prefix = coflow::testing::unique_topic_prefix();
  const std::string name = "natnet_" + std::to_string(getpid());
  coflow::testing::Child run(
      coflow::testing::binary("tools/coflow"),
      {"run", "--scenario", scenario.string(), "--out", out.string(), "--clock", "wall", "--domain",
       domain, "--topic-prefix", prefix, "--name", name, "--quiet"});
  // The tools find a run by its name (its domain, partition and prefix are its own).
  ASSERT_TRUE(run.wait_for_line("coflow run: " + name + ":", 20s));
  coflow::testing::Child echo(coflow::testing::binary("tools/coflow"),
                              {"topic", "echo", "coflow/mocap/pose", "-n", "20", "--duration", "25",
                               "--wait", "20", "--run", name});
  const auto echo_code = echo.wait_exit(30s);
  ASSERT_TRUE(echo_code);
  EXPECT_EQ(*echo_code, 0);
  const auto run_code = run.wait_exit(60s);
  ASSERT_TRUE(run_code);
  EXPECT_EQ(*run_code, 0) << (run.lines().empty() ? "" : run.lines().back());
  int poses = 0;
  for (const auto& line : echo.lines()) {
    if (line.find("body_id:") == std::string::npos) continue;
    ++poses;
    EXPECT_TRUE(line.find("body_id: 1,") != std::string::npos ||
                line.find("body_id: 2,") != std::string::npos)
        << line;
    EXPECT_NE(line.find("valid: 1"), std::string::npos) << line;
    // Z-up world: the multirotors fly at the payload altitude (1 m) plus the arm (0.4 m).
    const auto p = line.find("position_m: [");
    ASSERT_NE(p, std::string::npos);
    double x = 0, y = 0, z = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + p, "position_m: [%lf, %lf, %lf]", &x, &y, &z), 3) << line;
    EXPECT_NEAR(z, 1.4, 0.1) << line;
    EXPECT_NEAR(y, 0.0, 0.1) << line;
    // Exposure-to-publication latency: the emulated 5 ms plus transit, never negative.
    const auto l = line.find("latency_s: ");
    ASSERT_NE(l, std::string::npos);
    const double latency = std::stod(line.substr(l + 11));
    EXPECT_GE(latency, 0.004) << line;
    EXPECT_LT(latency, 0.1) << line;
  }
  EXPECT_EQ(poses, 20);
  std::ifstream in(out / "mocap_bridge_summary.json");
  const json b = json::parse(in, nullptr, false);
  ASSERT_TRUE(b.is_object());
  EXPECT_GT(b.value("poses_published", 0), 100);
  EXPECT_EQ(b.value("rejected_packets", 1), 0);
  fs::remove_all(out);
  fs::remove(scenario);
}

}  // namespace

namespace {

// GIVEN a coflow process waiting for the simulator WHEN it gets SIGTERM THEN it stops
// within one second, cleanly, with its log flushed (its last line is in the log file).
TEST(System, SigtermStopsAProcessWithinOneSecondWithItsLogFlushed) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("sigterm");
  coflow::testing::Child planner(
      coflow::testing::binary("planner/node/coflow_planner"),
      {"--scenario", scenario_file("single_obstacle"), "--out", out.string(), "--domain",
       std::to_string(coflow::testing::test_domain_id()), "--topic-prefix",
       coflow::testing::unique_topic_prefix()});
  ASSERT_TRUE(planner.wait_for_line("coflow_planner up", 10s));
  const auto sent = std::chrono::steady_clock::now();
  planner.signal(SIGTERM);
  const auto code = planner.wait_exit(5s);
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(code) << "still running 5 s after SIGTERM";
  EXPECT_EQ(*code, 0);
  EXPECT_LT(stop_s, 1.0) << "the contract: stop within one second";
  ASSERT_FALSE(planner.lines().empty());
  EXPECT_NE(planner.lines().back().find("planner done"), std::string::npos)
      << planner.lines().back();
  EXPECT_TRUE(fs::exists(out / "planner_summary.json"));
  fs::remove_all(out);
}

}  // namespace
