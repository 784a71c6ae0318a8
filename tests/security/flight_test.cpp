// A whole team flying with DDS Security: the simulator, the planner and two agents as real
// processes, each with its own identity from `coflow security init`, flying a lockstep
// hop. It arrives, and its truth is byte-identical to the same hop flown plain, so the
// permissions table lets every real process create what it needs and security changes
// nothing but the wire. The processes are started here with the options `coflow run`
// gives them plus --security (what `coflow run --security` does), so that each one's exit
// status is seen.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "security_support.hpp"

namespace {

using namespace std::chrono_literals;
using namespace coflow::testing;
namespace fs = std::filesystem;

struct Flight {
  bool all_exited_zero{true};
  std::string why;
  nlohmann::json sim_summary;
  std::string truth;
};

Flight fly(const std::string& out, const std::string& prefix, const std::string& security_dir) {
  ShmJanitor janitor;
  const std::string scenario = std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml";
  std::vector<std::string> common = {
      "--scenario",     scenario,   "--domain", std::to_string(test_domain_id()),
      "--clock",        "lockstep", "--out",    out,
      "--topic-prefix", prefix};
  if (!security_dir.empty()) common.insert(common.end(), {"--security", security_dir});
  std::vector<std::pair<std::string, std::unique_ptr<Child>>> team;
  auto start = [&](const std::string& name, const std::string& exe,
                   std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    team.emplace_back(name, std::make_unique<Child>(binary(exe), args));
  };
  start("sim", "sim/node/coflow_sim", {});
  start("planner", "planner/node/coflow_planner", {});
  start("agent_1", "agent/node/coflow_agent", {"--id", "1"});
  start("agent_2", "agent/node/coflow_agent", {"--id", "2"});
  Flight f;
  for (auto& [name, child] : team) {
    const auto rc = child->wait_exit(180s);
    if (rc.value_or(-1) != 0) {
      f.all_exited_zero = false;
      f.why += name + " exit " + std::to_string(rc.value_or(-1)) + ": " +
               (child->lines().empty() ? std::string() : child->lines().back()) + "\n";
    }
  }
  std::ifstream in(out + "/sim_summary.json");
  if (in) f.sim_summary = nlohmann::json::parse(in, nullptr, false);
  f.truth = read_all(out + "/truth.csv");
  return f;
}

TEST(SecureFlight, LockstepHopArrivesByteIdenticalToPlain) {
  TempDir t;
  security_init(t / "keys", 2);
  const Flight secure = fly(t / "secure", unique_topic_prefix() + "secure/", t / "keys");
  ASSERT_TRUE(secure.all_exited_zero) << secure.why;
  ASSERT_TRUE(secure.sim_summary.is_object());
  EXPECT_EQ(secure.sim_summary.value("end", ""), "arrived");
  EXPECT_TRUE(secure.sim_summary.value("reached", false));
  const Flight plain = fly(t / "plain", unique_topic_prefix() + "plain/", "");
  ASSERT_TRUE(plain.all_exited_zero) << plain.why;
  ASSERT_GT(plain.truth.size(), 1000u);
  // For people, not asserted (speed belongs to benchmarks): what security cost this hop.
  std::cout << "lockstep sim wall time: secure " << secure.sim_summary.value("sim_wall_time_s", 0.0)
            << " s, plain " << plain.sim_summary.value("sim_wall_time_s", 0.0) << " s\n";
  EXPECT_TRUE(secure.truth == plain.truth)
      << "truth.csv differs: " << secure.truth.size() << " vs " << plain.truth.size() << " bytes";
}

}  // namespace
