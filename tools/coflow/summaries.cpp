// Every process's summary into one (coflow run and coflow launch).
#include "summaries.hpp"

#include <fstream>

namespace coflow::tools {

namespace fs = std::filesystem;
using nlohmann::json;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return json();
  return json::parse(in, nullptr, false);
}

// Every process's summary into one, the counters that matter summed over the team.
nlohmann::json merge_summaries(const fs::path& out, int agents) {
  json summary = read_json(out / "sim_summary.json");
  if (!summary.is_object()) summary = json::object();
  std::uint64_t deadline_misses = summary.value("deadline_misses", 0ULL);
  std::uint64_t input_timeouts = 0;
  const json planner = read_json(out / "planner_summary.json");
  if (planner.is_object()) {
    summary["planner"] = planner;
    deadline_misses += planner.value("deadline_misses", 0ULL);
    input_timeouts += planner.value("input_timeouts", 0ULL);
    if (planner.contains("max_kappa")) summary["max_kappa"] = planner["max_kappa"];
  }
  json team = json::array();
  for (int i = 1; i <= agents; ++i) {
    const json a = read_json(out / ("coflow_agent_" + std::to_string(i) + "_summary.json"));
    if (a.is_object()) {
      deadline_misses += a.value("deadline_misses", 0ULL);
      input_timeouts += a.value("input_timeouts", 0ULL);
    }
    team.push_back(a);
  }
  const json bridge = read_json(out / "mocap_bridge_summary.json");
  if (bridge.is_object()) summary["mocap_bridge"] = bridge;
  json px4 = json::array();
  for (int i = 1; i <= agents; ++i) {
    const json b = read_json(out / ("coflow_px4_bridge_" + std::to_string(i) + "_summary.json"));
    if (b.is_object()) px4.push_back(b);
  }
  if (!px4.empty()) summary["px4_bridges"] = px4;
  summary["agents"] = team;
  summary["deadline_misses"] = deadline_misses;
  summary["input_timeouts"] = input_timeouts;
  return summary;
}

}  // namespace coflow::tools
