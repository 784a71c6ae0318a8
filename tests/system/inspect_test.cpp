// The commands people inspect with, as real processes: `coflow check` on shipped and broken
// scenario files, and `coflow topic list` and `coflow topic hz` against a live wall-clock run
// found by its name.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "coflow/dds/topics.hpp"
#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace coflow::testing::system;
using coflow::testing::Child;

Child coflow(const std::vector<std::string>& args) {
  return Child(coflow::testing::binary("tools/coflow"), args);
}

// A wall-clock run of single_obstacle named `name`, isolated by its own topic prefix: the
// live system the tools are tried against.
Child wall_run(const fs::path& out, const std::string& name) {
  return coflow({"run", "--scenario", scenario_file("single_obstacle"), "--out", out.string(),
                 "--clock", "wall", "--domain", std::to_string(coflow::testing::test_domain_id()),
                 "--topic-prefix", coflow::testing::unique_topic_prefix(), "--name", name,
                 "--quiet"});
}

// GIVEN every shipped scenario WHEN checked THEN each passes with one "ok" line naming it.
TEST(Check, EveryShippedScenarioPasses) {
  int checked = 0;
  for (const auto& e : fs::directory_iterator(fs::path(COFLOW_SOURCE_DIR) / "deploy/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    Child c = coflow({"check", "--scenario", e.path().string()});
    const auto code = c.wait_exit(30s);
    ASSERT_TRUE(code) << e.path();
    EXPECT_EQ(*code, 0) << e.path() << ": " << (c.lines().empty() ? "" : c.lines().back());
    ASSERT_EQ(c.lines().size(), 1u) << e.path();
    EXPECT_EQ(c.lines()[0].rfind(e.path().string() + ": ok (", 0), 0u) << c.lines()[0];
    ++checked;
  }
  EXPECT_GE(checked, 4);  // single_obstacle, the two multi-obstacle courses, experiment
}

// GIVEN the shipped scenario broken in one key (a bad value, a misspelt key, a wrong type, a
// key given twice) WHEN checked THEN exit 2 and one line, naming the file and that key.
TEST(Check, ABrokenScenarioIsExitTwoWithOneLineNamingTheKey) {
  const std::string shipped = slurp(scenario_file("single_obstacle"));
  struct Broken {
    std::string text;
    std::string key;
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = shipped;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  };
  // The key as the line names it: "FILE: KEY: problem".
  const std::vector<Broken> cases = {
      {with("v_max: 0.8", "v_max: -0.8"), ": constraints.v_max: "},
      {with("sensing_range:", "sensing_rnage:"), ": sensing_rnage: "},
      {with("agents: 2 ", "agents: two "), ": team.agents: "},
      {shipped + "altitude: 2.0\n", ": altitude: "}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path f = out_dir("broken_" + std::to_string(i) + ".yaml");
    std::ofstream(f) << cases[i].text;
    Child c = coflow({"check", "--scenario", f.string()});
    const auto code = c.wait_exit(30s);
    ASSERT_TRUE(code) << cases[i].key;
    EXPECT_EQ(*code, 2) << cases[i].key;
    ASSERT_EQ(c.lines().size(), 1u) << cases[i].key;
    const std::string& line = c.lines()[0];
    EXPECT_NE(line.find(f.string() + cases[i].key), std::string::npos) << line;
    fs::remove(f);
  }
}

// One row of `coflow topic list`: name, type, QoS class, period (the route is for people).
struct ListedTopic {
  std::string type, qos;
  double period_s{-1.0};
};

std::map<std::string, ListedTopic> listed(const std::vector<std::string>& lines) {
  std::map<std::string, ListedTopic> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {  // after the column names
    std::istringstream in(lines[i]);
    std::string name;
    ListedTopic t;
    if (in >> name >> t.type >> t.qos >> t.period_s) rows[name] = t;
  }
  return rows;
}

// What `coflow topic hz` counted, summed over its windows ("<prefix>NAME: R Hz (n samples in
// t s, ...)": the DDS name, with the run's topic prefix).
struct Counted {
  int windows{0};
  long long samples{0};
  double elapsed_s{0.0};
};

Counted counted(const std::vector<std::string>& lines, const std::string& name) {
  Counted c;
  for (const std::string& l : lines) {
    const auto at = l.find(name + ": ");
    double hz = 0.0, t = 0.0;
    long long n = 0;
    if (at != std::string::npos && std::sscanf(l.c_str() + at + name.size() + 2,
                                               "%lf Hz (%lld samples in %lf s", &hz, &n, &t) == 3) {
      ++c.windows;
      c.samples += n;
      c.elapsed_s += t;
    }
  }
  return c;
}

std::string lines_of(const Child& c) {
  std::string s;
  for (const std::string& l : c.lines()) s += l + "\n";
  return s;
}

// GIVEN a wall-clock run found by its name WHEN `coflow topic list` and `coflow topic hz` look
// at it THEN list shows every topic of the table with its type, QoS class and period, the
// run's periodic topics are there under those names and types (a sample of each is read: a
// reader only matches a writer of the same type), and hz measures the simulator's streams at
// their nominal periods.
TEST(TopicTools, ListAndHzSeeALiveRun) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("topic_tools");
  const std::string name = "topics_" + std::to_string(getpid());
  Child run = wall_run(out, name);
  ASSERT_TRUE(run.wait_for_line("coflow run: " + name + ":", 30s))
      << (run.lines().empty() ? "" : run.lines().back());

  Child list = coflow({"topic", "list"});
  const auto list_code = list.wait_exit(10s);
  ASSERT_TRUE(list_code);
  EXPECT_EQ(*list_code, 0);
  const auto rows = listed(list.lines());
  EXPECT_EQ(rows.size(), coflow::dds::kAllTopics.size());
  for (const auto& t : coflow::dds::kAllTopics) {
    const std::string listed_name = std::string(t.name) + (t.per_instance ? "/<id>" : "");
    const auto r = rows.find(listed_name);
    ASSERT_NE(r, rows.end()) << listed_name << " is not listed";
    EXPECT_EQ(r->second.type, t.type_name) << listed_name;
    EXPECT_EQ(r->second.qos, coflow::dds::to_string(t.qos)) << listed_name;
    EXPECT_DOUBLE_EQ(r->second.period_s, t.period_s) << listed_name;
  }

  // Every periodic topic a simulated run publishes (the arm state is the PX4 path's), read
  // by the name the list gives (agent 1's instance of a per-agent topic), all at once.
  std::vector<std::pair<std::string, std::unique_ptr<Child>>> echoes;
  for (const std::string topic :
       {"coflow/mocap/pose", "coflow/agent/onboard", "coflow/planner/setpoint",
        "coflow/agent/state", "coflow/agent/command", "coflow/sim/truth"}) {
    const bool per_instance = rows.count(topic + "/<id>") == 1;
    ASSERT_TRUE(per_instance || rows.count(topic) == 1) << topic << " is not listed";
    echoes.emplace_back(topic, std::make_unique<Child>(
                                   coflow::testing::binary("tools/coflow"),
                                   std::vector<std::string>{
                                       "topic", "echo", per_instance ? topic + "/1" : topic, "-n",
                                       "1", "--wait", "10", "--duration", "10", "--run", name}));
  }
  for (auto& [topic, echo] : echoes) {
    const auto code = echo->wait_exit(20s);
    ASSERT_TRUE(code) << topic;
    EXPECT_EQ(*code, 0) << topic << ": " << (echo->lines().empty() ? "" : echo->lines().back());
    EXPECT_FALSE(echo->lines().empty()) << topic << ": no sample of the live run";
  }

  // Then hz, once nothing else starts (a reader starved of the CPU loses samples: these are
  // keep-last-1 streams), 1 s windows over 5 s: the simulator's truth (the whole topic) and
  // agent 1's pose (one instance of a per-body one).
  const std::vector<std::string> measured = {
      std::string(coflow::dds::kTruthTopic.info.name),
      std::string(coflow::dds::kMocapPoseTopic.info.name) + "/1"};
  std::vector<std::unique_ptr<Child>> hz;
  for (const std::string& topic : measured) {
    hz.push_back(std::make_unique<Child>(
        coflow::testing::binary("tools/coflow"),
        std::vector<std::string>{"topic", "hz", topic, "--window", "1", "--duration", "5", "--wait",
                                 "20", "--run", name}));
  }

  // The rate over all windows. Both streams are the simulator's, one sample per tick of the
  // topic's period; on the wall clock it catches a stall of up to sim.catch_up (0.5 s, the
  // default: docs/sim.md) up, its ticks back to back, so that its samples keep up with the
  // wall clock. What hz counts over its span T can then be off by one sample at each end
  // and by a stall's backlog, catch_up / period samples: a tolerance of
  // (catch_up + 2 period) / T of the nominal rate.
  constexpr double kCatchUp_s = 0.5;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const auto code = hz[i]->wait_exit(30s);
    ASSERT_TRUE(code) << measured[i];
    EXPECT_EQ(*code, 0) << (hz[i]->lines().empty() ? "" : hz[i]->lines().back());
    const Counted c = counted(hz[i]->lines(), measured[i]);
    ASSERT_GE(c.windows, 3) << measured[i] << ": "
                            << (hz[i]->lines().empty() ? "no output" : hz[i]->lines().back());
    const double period_s = i == 0 ? coflow::dds::kTruthTopic.info.period_s
                                   : coflow::dds::kMocapPoseTopic.info.period_s;
    const double rate_hz = static_cast<double>(c.samples) / c.elapsed_s;
    EXPECT_NEAR(rate_hz * period_s, 1.0, (kCatchUp_s + 2.0 * period_s) / c.elapsed_s)
        << measured[i] << ": " << c.samples << " samples in " << c.elapsed_s << " s:\n"
        << lines_of(*hz[i]);
    std::printf("coflow topic hz %s: %.2f Hz over %.2f s (nominal %.2f Hz)\n", measured[i].c_str(),
                rate_hz, c.elapsed_s, 1.0 / period_s);
    RecordProperty(measured[i] + "_hz", std::to_string(rate_hz));
  }

  run.signal(SIGINT);
  EXPECT_TRUE(run.wait_exit(15s));
  fs::remove_all(out);
}

// GIVEN a wall-clock run found by its name WHEN `coflow mission land` is sent without
// --expect THEN it waits for every process of the run that reads missions (the planner and
// both agents: 3) and says "3 of 3"; the team lands and the run ends once it rests, exit 4,
// with one line saying that the team landed, why (each agent's cause: the operator) and
// where, instead of hovering until max_sim_time_s and "did not reach the goal", exit 3.
TEST(MissionTool, WithoutExpectItWaitsForEveryProcessAndALandingEndsTheRunSayingSo) {
  coflow::testing::ShmJanitor janitor;
  const fs::path out = out_dir("mission_tool");
  const std::string name = "mission_" + std::to_string(getpid());
  Child run = wall_run(out, name);
  ASSERT_TRUE(run.wait_for_line("coflow run: " + name + ":", 30s))
      << (run.lines().empty() ? "" : run.lines().back());
  Child m = coflow({"mission", "land", "--run", name, "--timeout", "20"});
  const auto code = m.wait_exit(45s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << lines_of(m);
  EXPECT_NE(lines_of(m).find("to 3 of 3 readers, all acknowledged"), std::string::npos)
      << lines_of(m);
  const auto run_code = run.wait_exit(60s);
  ASSERT_TRUE(run_code) << "the landed run did not end";
  EXPECT_EQ(*run_code, 4) << lines_of(run);
  EXPECT_NE(lines_of(run).find("coflow run: the team landed before the goal (agent 1 operator, "
                               "agent 2 operator), "),
            std::string::npos)
      << lines_of(run);
  std::ifstream in(out / "summary.json");
  const auto s = nlohmann::json::parse(in, nullptr, false);
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s.value("end", ""), "landed");
  EXPECT_FALSE(s.value("reached", true));
  EXPECT_GT(s.value("landed_at_s", -1.0), 0.0);
  EXPECT_LT(s.value("sim_time_s", 1e9), 60.0);  // not max_sim_time_s (120 s)
  fs::remove_all(out);
}

}  // namespace
