#pragma once
// Shared by the system tests: a `coflow run` flight and the files it leaves.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "coflow/testing/support.hpp"

namespace coflow::testing::system {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;

struct FlightResult {
  int exit_code{-1};
  json summary;
  fs::path out;
  std::vector<std::string> lines;
};

inline fs::path out_dir(const std::string& tag) {
  return fs::temp_directory_path() / ("coflow_system_" + std::to_string(getpid()) + "_" + tag);
}

inline FlightResult fly(const std::string& scenario, const std::string& tag,
                        const std::string& clock = "lockstep", std::chrono::seconds timeout = 240s,
                        const std::vector<std::string>& extra = {}) {
  coflow::testing::ShmJanitor janitor;
  FlightResult r;
  r.out = out_dir(tag);
  std::vector<std::string> args = {"run",
                                   "--scenario",
                                   scenario,
                                   "--out",
                                   r.out.string(),
                                   "--clock",
                                   clock,
                                   "--domain",
                                   std::to_string(coflow::testing::test_domain_id()),
                                   "--topic-prefix",
                                   coflow::testing::unique_topic_prefix() + tag + "/",
                                   "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  coflow::testing::Child c(coflow::testing::binary("tools/coflow"), args);
  const auto code = c.wait_exit(timeout);
  r.exit_code = code ? *code : -1;
  r.lines = c.lines();
  std::ifstream in(r.out / "summary.json");
  if (in) r.summary = json::parse(in, nullptr, false);
  return r;
}

inline std::string scenario_file(const std::string& name) {
  return std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
}

inline std::string tail(const FlightResult& r) {
  std::string s;
  for (std::size_t i = r.lines.size() > 6 ? r.lines.size() - 6 : 0; i < r.lines.size(); ++i)
    s += r.lines[i] + "\n";
  return s;
}

// What every flight of a scenario must show in its summary.json ("safely within the
// limits"): arrived; no agent (robot radius included) nor the payload touched an obstacle;
// the commanded centroid path kept v_max and kappa_max exactly, and the flown payload
// tracked it within the controller's allowance (5 % over v_max, 10 cm; docs/results.md);
// rotors within omega_max; no lockstep fault.
inline void expect_arrived_within_limits(const json& s, double v_max_mps, double kappa_max_per_m) {
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false));
  EXPECT_GT(s.value("arrival_time_s", -1.0), 0.0);
  EXPECT_GT(s.value("min_clearance_m", -1.0), 0.0);
  EXPECT_LE(s["planner"].value("max_setpoint_speed_mps", 1e9), v_max_mps * (1 + 1e-9));
  EXPECT_LE(s["planner"].value("max_kappa", 1e9), kappa_max_per_m);
  EXPECT_LE(s.value("max_speed_mps", 1e9), 1.05 * v_max_mps);
  EXPECT_LT(s.value("max_tracking_error_m", 1e9), 0.10);
  EXPECT_LT(s.value("max_rotor_speed_ratio", 1e9), 1.0);
  EXPECT_EQ(s.value("lockstep_timeouts", 1), 0);
  EXPECT_EQ(s.value("command_faults", 1), 0);
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// tests/system/natnet_hop.yaml with its two NatNet ports moved to free ones, written to the
// test's own folder: its path.
inline fs::path natnet_hop_on_free_ports(const std::string& tag) {
  const int base = coflow::testing::free_udp_port_pair();
  std::string text = slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/natnet_hop.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"41510", std::to_string(base)}, {"41511", std::to_string(base + 1)}}) {
    for (auto pos = text.find(from); pos != std::string::npos; pos = text.find(from))
      text.replace(pos, from.size(), to);
  }
  const fs::path scenario = out_dir(tag + ".yaml");
  std::ofstream(scenario) << text;
  return scenario;
}

}  // namespace coflow::testing::system
