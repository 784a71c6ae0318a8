// GIVEN a flight's processes behind a fake backend (scripted ends on a clock of its own, no
// sleeping) WHEN the supervisor runs them THEN it judges them by its rules: the master's clean
// end ends the run, grace for the others, a clean exit just before the master's, a failure
// named with its last line, stop signals, the timeout, and how the processes are stopped.
#include "flight/supervisor.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "launcher.hpp"

namespace {

using coflow::config::RunProcess;
using coflow::tools::FlightResult;
using coflow::tools::ProcessBackend;
using coflow::tools::ProcessEnd;
using coflow::tools::StopSource;
using coflow::tools::Supervisor;
using coflow::tools::SupervisorOptions;
using Role = RunProcess::Role;

constexpr double kNever = std::numeric_limits<double>::infinity();
constexpr double kT0 = 100.0;  // [s] the fake clock at the start (not zero: offsets must count)

struct Script {
  RunProcess process;
  double ends_at_s{kNever};  // [s] after the start, on its own
  ProcessEnd end{true, "exited with status 0", false};
  double stops_after_s{0.5};  // [s] after being told to stop; kNever: ignores it
  // Each life after a restart: ends this long after it started again (kNever: runs on).
  double restarted_lives_s{kNever};
  ProcessEnd restarted_end{false, "killed by SIGKILL", false};
};

class FakeBackend : public ProcessBackend {
 public:
  explicit FakeBackend(std::vector<Script> s) : s_(std::move(s)), told_(s_.size(), kNever) {
    forced_.assign(s_.size(), 0);
    done_.assign(s_.size(), false);
  }
  std::size_t size() const override { return s_.size(); }
  const RunProcess& process(std::size_t i) const override { return s_[i].process; }
  std::string label(std::size_t i) const override { return s_[i].process.label(); }
  std::string start() override { return start_error; }
  double now_s() const override { return now_; }
  void wait(double timeout_s, int) override {
    double next = now_ + timeout_s;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (!done_[i]) next = std::min(next, end_time(i));
    }
    if (stop_at_s > now_) next = std::min(next, stop_at_s);
    ++waits;
    now_ = std::max(now_, next);
  }
  std::optional<ProcessEnd> ended(std::size_t i) override {
    if (done_[i]) return end_[i];
    if (forced_[i] > 0) return finish(i, {false, "killed by SIGKILL", false});
    if (now_ < end_time(i)) return std::nullopt;
    if (kT0 + s_[i].ends_at_s <= now_) return finish(i, s_[i].end);
    return finish(i, {true, "exited with status 0", false});  // it was told, and stopped
  }
  std::string last_line(std::size_t i) override { return s_[i].process.name() + " said bye"; }
  void tell_stop(std::size_t i) override {
    if (told_[i] == kNever) told_[i] = now_;
  }
  void force_stop(std::size_t i) override { ++forced_[i]; }
  double stop_margin_s() const override { return margin_s; }
  std::string restart(std::size_t i, int life) override {
    if (!restart_error.empty()) return restart_error;
    restarted.push_back({i, life});
    done_[i] = false;
    s_[i].ends_at_s =
        s_[i].restarted_lives_s == kNever ? kNever : now_ - kT0 + s_[i].restarted_lives_s;
    s_[i].end = s_[i].restarted_end;
    return {};
  }
  std::vector<std::pair<std::size_t, int>> restarted;  // (process, life)
  std::string restart_error;

  double told_at(std::size_t i) const { return told_[i] - kT0; }  // kNever - kT0 if never
  int forced(std::size_t i) const { return forced_[i]; }

  std::string start_error;
  double stop_at_s{kNever};  // absolute, for FakeStop
  double margin_s{0.0};
  int waits{0};

 private:
  double end_time(std::size_t i) const {
    if (forced_[i] > 0) return -kNever;  // at once
    return std::min(kT0 + s_[i].ends_at_s, told_[i] + s_[i].stops_after_s);
  }
  ProcessEnd finish(std::size_t i, ProcessEnd e) {
    done_[i] = true;
    end_.resize(s_.size());
    end_[i] = std::move(e);
    return end_[i];
  }
  std::vector<Script> s_;
  std::vector<double> told_;
  std::vector<int> forced_;
  std::vector<bool> done_;
  std::vector<ProcessEnd> end_;
  double now_{kT0};
};

// A stop signal that arrives at a time of the fake clock.
class FakeStop : public StopSource {
 public:
  FakeStop(FakeBackend& b, double at_s, int sig) : b_(b), sig_(sig) { b.stop_at_s = kT0 + at_s; }
  FakeStop(FakeBackend& b) : b_(b), sig_(0) {}
  int fd() const override { return -1; }
  int take() const override {
    if (sig_ == 0 || taken_ || b_.now_s() < b_.stop_at_s) return 0;
    taken_ = true;
    return sig_;
  }

 private:
  FakeBackend& b_;
  int sig_;
  mutable bool taken_{false};
};

Script sim(double ends_at_s) { return {{Role::kSim, 0}, ends_at_s}; }
Script standby(double ends_at_s) { return {{Role::kPlanner, 1}, ends_at_s}; }
Script planner(double ends_at_s) { return {{Role::kPlanner, 0}, ends_at_s}; }
Script agent(int id, double ends_at_s, ProcessEnd end = {true, "exited with status 0", false}) {
  return {{Role::kAgent, id}, ends_at_s, std::move(end)};
}

FlightResult fly(FakeBackend& b, const SupervisorOptions& o, const StopSource& stop) {
  return Supervisor(b, o).run(stop);
}

FlightResult fly(FakeBackend& b, const SupervisorOptions& o = {}) {
  const FakeStop none(b);
  return fly(b, o, none);
}

TEST(Supervisor, GivenTheMastersCleanEndThenTheOthersEndingWithinTheGraceAreFine) {
  FakeBackend b({sim(10.0), planner(10.2), agent(1, 10.5)});
  const FlightResult r = fly(b);
  EXPECT_TRUE(r.ok()) << r.failure;
  EXPECT_DOUBLE_EQ(r.wall_time_s, 10.5);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(b.told_at(i), kNever - kT0) << i;
}

TEST(Supervisor, GivenAProcessLingeringAfterTheMasterThenItIsToldToStopAfterTheGraceNotFailed) {
  FakeBackend b({sim(10.0), planner(10.2), agent(1, kNever)});
  SupervisorOptions o;
  o.grace_s = 3.0;
  const FlightResult r = fly(b, o);
  EXPECT_TRUE(r.ok()) << r.failure;
  EXPECT_DOUBLE_EQ(b.told_at(2), 13.0);
  EXPECT_DOUBLE_EQ(r.wall_time_s, 13.5);  // it stops 0.5 s after being told
}

TEST(Supervisor, GivenACleanExitJustBeforeTheMastersThenItIsTheEndOfTheRunSeenFirst) {
  FakeBackend b({sim(10.0), planner(9.0), agent(1, 9.5)});
  const FlightResult r = fly(b);
  EXPECT_TRUE(r.ok()) << r.failure;
}

TEST(Supervisor, GivenACleanExitLongBeforeTheMastersThenItStoppedBeforeTheRunEnded) {
  FakeBackend b({sim(20.0), planner(kNever), agent(1, 5.0)});
  SupervisorOptions o;
  o.grace_s = 3.0;
  const FlightResult r = fly(b, o);
  EXPECT_EQ(r.failure, "lost agent 1: stopped before the run ended (last line: agent_1 said bye)");
  EXPECT_DOUBLE_EQ(b.told_at(0), 8.0);  // judged when the master had its grace to confirm it
  EXPECT_DOUBLE_EQ(b.told_at(1), 8.0);
}

TEST(Supervisor, GivenACrashThenTheRunFailsNamingItAndItsLastLineAndStopsEveryoneAtOnce) {
  FakeBackend b({sim(kNever), planner(kNever), agent(1, 5.0, {false, "killed by SIGKILL", false}),
                 agent(2, kNever)});
  std::vector<std::string> reported;
  SupervisorOptions o;
  o.report = [&](const std::string& line) { reported.push_back(line); };
  const FlightResult r = fly(b, o);
  EXPECT_EQ(r.failure, "lost agent 1: killed by SIGKILL (last line: agent_1 said bye)");
  EXPECT_EQ(reported, std::vector<std::string>{r.failure});
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_DOUBLE_EQ(b.told_at(i), 5.0) << i;
}

TEST(Supervisor, GivenALossAcrossComputersThenTheOthersFlyOnAndTheRunFailsNamingIt) {
  FakeBackend b({sim(20.0), planner(20.1), agent(1, 5.0, {false, "killed by SIGKILL", false}),
                 agent(2, 20.2)});
  SupervisorOptions o;
  o.stop_on_loss = false;
  Supervisor s(b, o);
  const FakeStop none(b);
  const FlightResult r = s.run(none);
  EXPECT_EQ(r.failure, "lost agent 1: killed by SIGKILL (last line: agent_1 said bye)");
  EXPECT_EQ(s.lost_count(), 1);
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_EQ(b.told_at(i), kNever - kT0) << i;
  EXPECT_DOUBLE_EQ(r.wall_time_s, 20.2);
}

// GIVEN a team across computers (losses fly on) WHEN one process refuses its input at the
// start (exit 2: a bad key file) THEN everyone is told to stop at once, not at the timeout.
TEST(Supervisor, GivenAProcessThatRefusedItsInputThenEveryoneStopsAtOnce) {
  FakeBackend b({sim(kNever), planner(kNever),
                 agent(1, 4.0, {false, "exited with status 2", false, true}), agent(2, kNever)});
  SupervisorOptions o;
  o.stop_on_loss = false;
  o.timeout_s = 30.0;
  const FlightResult r = fly(b, o);
  EXPECT_EQ(r.failure.rfind("lost agent 1: exited with status 2", 0), 0u) << r.failure;
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_DOUBLE_EQ(b.told_at(i), 4.0) << i;
  EXPECT_LT(r.wall_time_s, 10.0);  // told at 4 s, stopped 0.5 s later; not the 30 s
}

TEST(Supervisor, GivenALostLinkOrALostMasterAcrossComputersThenEveryoneStops) {
  for (const bool link : {true, false}) {
    std::vector<Script> s = {sim(kNever), planner(kNever), agent(1, kNever)};
    if (link) {
      s[2] = agent(1, 4.0, {false, "lost the ssh session to c3", true});
    } else {
      s[0] = {{Role::kSim, 0}, 4.0, {false, "exited with status 1", false}};
    }
    FakeBackend b(s);
    SupervisorOptions o;
    o.stop_on_loss = false;
    const FlightResult r = fly(b, o);
    EXPECT_FALSE(r.ok());
    EXPECT_DOUBLE_EQ(b.told_at(1), 4.0) << link;
    if (link)
      EXPECT_EQ(r.failure.rfind("lost agent 1: lost the ssh session to c3", 0), 0u) << r.failure;
    else
      EXPECT_EQ(r.failure.rfind("lost sim: exited with status 1", 0), 0u) << r.failure;
  }
}

TEST(Supervisor, GivenAStopSignalThenEveryoneIsToldToStopAndItIsTheFailure) {
  FakeBackend b({sim(kNever), planner(kNever), agent(1, kNever)});
  const FakeStop sigint(b, 4.0, SIGINT);
  const FlightResult r = fly(b, {}, sigint);
  EXPECT_EQ(r.failure, "stopped by SIGINT");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(b.told_at(i), 4.0) << i;
}

TEST(Supervisor, GivenARunLongerThanTheTimeoutThenItIsStoppedAndFailsSayingSo) {
  FakeBackend b({sim(kNever), planner(kNever), agent(1, kNever)});
  SupervisorOptions o;
  o.timeout_s = 30.0;
  const FlightResult r = fly(b, o);
  EXPECT_EQ(r.failure, "the run took longer than 30 s");
  EXPECT_DOUBLE_EQ(b.told_at(0), 30.0);
}

TEST(Supervisor, GivenAProcessThatIgnoresBeingToldThenItIsForcedAfterTheGraceAndTheMargin) {
  std::vector<Script> s = {sim(10.0), planner(kNever)};
  s[1].stops_after_s = kNever;
  FakeBackend b(s);
  b.margin_s = 3.0;
  SupervisorOptions o;
  o.grace_s = 2.0;
  const FlightResult r = fly(b, o);
  EXPECT_TRUE(r.ok()) << r.failure;  // stopped, not failed: the master had ended the run
  EXPECT_DOUBLE_EQ(b.told_at(1), 12.0);
  EXPECT_EQ(b.forced(1), 1);
  EXPECT_DOUBLE_EQ(r.wall_time_s, 12.0 + 2.0 + 3.0);
}

TEST(Supervisor, GivenProcessesToldToStopThenHowTheyEndIsNotJudged) {
  // Agent 2 ends badly after everyone was told to stop (agent 1's crash): the run's failure
  // stays the first.
  std::vector<Script> s = {sim(kNever), agent(1, 5.0, {false, "killed by SIGSEGV", false}),
                           agent(2, 5.2, {false, "exited with status 1", false})};
  FakeBackend b(s);
  const FlightResult r = fly(b);
  EXPECT_EQ(r.failure.rfind("lost agent 1: killed by SIGSEGV", 0), 0u) << r.failure;
}

TEST(Supervisor, GivenAProcessThatCannotStartThenTheRunFailsWithWhyAndStopsTheOthers) {
  FakeBackend b({sim(kNever), planner(kNever)});
  b.start_error = "cannot start coflow_planner: no such file";
  const FlightResult r = fly(b);
  EXPECT_EQ(r.failure, "cannot start coflow_planner: no such file");
  EXPECT_DOUBLE_EQ(b.told_at(0), 0.0);
}

TEST(Supervisor, GivenAProgressCallbackThenItIsCalledAboutOnceASecond) {
  FakeBackend b({sim(10.0), planner(10.0)});
  std::vector<double> at;
  SupervisorOptions o;
  o.progress = [&](double elapsed_s) { at.push_back(elapsed_s); };
  fly(b, o);
  ASSERT_EQ(at.size(), 10u);
  for (std::size_t k = 0; k < at.size(); ++k) EXPECT_DOUBLE_EQ(at[k], 1.0 + k) << k;
}

TEST(Supervisor, GivenATeamWithoutASimulatorThenThePlannerIsTheMaster) {
  FakeBackend b({planner(10.0), agent(1, kNever)});
  const FlightResult r = fly(b);
  EXPECT_TRUE(r.ok()) << r.failure;
  EXPECT_DOUBLE_EQ(b.told_at(1), 13.0);
}

// GIVEN a run whose second process was never built (deploy/demo.sh builds only the demo's)
// WHEN the local backend starts it THEN one line names the executable and how to build it,
// and no process was started (the first one neither: no half-started run).
// restart: on-failure, every process but the simulator.
SupervisorOptions restarting(const FakeBackend& b, std::vector<std::string>* reported) {
  SupervisorOptions o;
  o.restartable = [&b](std::size_t i) { return b.process(i).role != Role::kSim; };
  if (reported != nullptr) o.report = [reported](const std::string& l) { reported->push_back(l); };
  return o;
}

// GIVEN restart on-failure WHEN an agent is killed mid-flight THEN it is started again at once
// (its second life), said, and the run ends as it should when the master ends.
TEST(Supervisor, GivenRestartOnFailureWhenAnAgentIsKilledThenItIsStartedAgainAndTheRunSucceeds) {
  Script a = agent(1, 5.0, {false, "killed by SIGKILL", false});
  FakeBackend b({sim(20.0), planner(20.1), a, agent(2, 20.2)});
  std::vector<std::string> reported;
  const FlightResult r = fly(b, restarting(b, &reported));
  EXPECT_TRUE(r.ok()) << r.failure;
  ASSERT_EQ(b.restarted.size(), 1u);
  EXPECT_EQ(b.restarted[0], (std::pair<std::size_t, int>{2, 2}));
  ASSERT_EQ(r.restarts.size(), 1u);
  EXPECT_EQ(r.restarts[0].label, "agent 1");
  EXPECT_EQ(r.restarts[0].how, "killed by SIGKILL");
  EXPECT_EQ(r.restarts[0].life, 2);
  EXPECT_DOUBLE_EQ(r.restarts[0].at_s, 5.0);
  EXPECT_EQ(reported, std::vector<std::string>{
                          "lost agent 1: killed by SIGKILL; started again (restart 1 of 5)"});
  // Nobody is stopped before the master's end (the restarted one lingers after it, as any).
  for (std::size_t i = 0; i < 4; ++i) EXPECT_GE(b.told_at(i), 20.0) << i;
}

// GIVEN restart on-failure WHEN a process dies in every life THEN it is started again
// max_restarts times, and the next death is the run's failure.
TEST(Supervisor, GivenAProcessThatDiesInEveryLifeThenAfterMaxRestartsTheRunFails) {
  Script a = agent(1, 5.0, {false, "killed by SIGSEGV", false});
  a.restarted_lives_s = 1.0;
  a.restarted_end = {false, "killed by SIGSEGV", false};
  FakeBackend b({sim(kNever), planner(kNever), a});
  SupervisorOptions o = restarting(b, nullptr);
  o.max_restarts = 2;
  const FlightResult r = fly(b, o);
  EXPECT_EQ(b.restarted.size(), 2u);
  EXPECT_EQ(r.failure, "lost agent 1: killed by SIGSEGV (last line: agent_1 said bye)");
  EXPECT_DOUBLE_EQ(b.told_at(0), 7.0);  // died at 5, 6 and 7
}

// GIVEN restart on-failure WHEN a process refuses its input (exit 2), or the simulator (the
// aircraft) dies THEN neither is started again: the run stops at once.
TEST(Supervisor, GivenARefusalOrALostSimulatorThenNothingIsStartedAgain) {
  {
    FakeBackend b({sim(kNever), planner(kNever),
                   agent(1, 4.0, {false, "exited with status 2", false, true})});
    const FlightResult r = fly(b, restarting(b, nullptr));
    EXPECT_TRUE(b.restarted.empty());
    EXPECT_FALSE(r.ok());
    EXPECT_DOUBLE_EQ(b.told_at(0), 4.0);
  }
  {
    Script s = sim(3.0);
    s.end = {false, "killed by SIGKILL", false};
    FakeBackend b({s, planner(kNever), agent(1, kNever)});
    const FlightResult r = fly(b, restarting(b, nullptr));
    EXPECT_TRUE(b.restarted.empty());
    EXPECT_EQ(r.failure, "lost sim: killed by SIGKILL (last line: sim said bye)");
  }
  {
    FakeBackend b(
        {sim(kNever), planner(kNever), agent(1, 2.0, {false, "killed by SIGKILL", false})});
    b.restart_error = "cannot start coflow_agent";
    std::vector<std::string> reported;
    const FlightResult r = fly(b, restarting(b, &reported));
    ASSERT_FALSE(reported.empty());
    EXPECT_EQ(reported[0],
              "lost agent 1: killed by SIGKILL; not started again: cannot start coflow_agent");
    EXPECT_EQ(r.failure, "lost agent 1: killed by SIGKILL (last line: agent_1 said bye)");
  }
}

// GIVEN a standby planner WHEN the primary is lost THEN the run flies on: said, counted as
// covered, not failed (docs/failsafe.md, "A second planner").
TEST(Supervisor, GivenALostPlannerWhosePeerRunsThenItIsCoveredNotFailed) {
  Script p = planner(5.0);
  p.end = {false, "killed by SIGKILL", false};
  FakeBackend b({sim(20.0), p, standby(20.1), agent(1, 20.2)});
  std::vector<std::string> reported;
  SupervisorOptions o;
  o.report = [&](const std::string& l) { reported.push_back(l); };
  Supervisor s(b, o);
  const FakeStop none(b);
  const FlightResult r = s.run(none);
  EXPECT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(s.covered_count(), 1);
  EXPECT_EQ(s.lost_count(), 0);
  EXPECT_EQ(reported,
            std::vector<std::string>{"lost planner: killed by SIGKILL; planner standby leads on"});
}

TEST(LocalBackend, GivenAnExecutableThatIsNotBuiltThenOneLineNamesItAndNothingStarts) {
  const std::string log_dir =
      (std::filesystem::temp_directory_path() / ("coflow_backend_" + std::to_string(getpid())))
          .string();
  coflow::tools::LocalProcess sim{RunProcess{Role::kSim, 0}, "/bin/true", {}};
  coflow::tools::LocalProcess missing{
      RunProcess{Role::kPx4Bridge, 1}, "coflow_px4_bridge_not_built_here", {}};
  coflow::tools::LocalBackend b({sim, missing}, log_dir);
  const std::string error = b.start();
  EXPECT_NE(error.find("coflow_px4_bridge_not_built_here is not built"), std::string::npos)
      << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(log_dir + "/coflow_sim.log"));
  std::filesystem::remove_all(log_dir);
}

}  // namespace
