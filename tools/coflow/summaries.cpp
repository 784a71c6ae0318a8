// Every process's summary into one (coflow run and coflow launch).
#include "summaries.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>

#include "coflow/node/context.hpp"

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
  json planner = read_json(out / "planner_summary.json");
  // With a standby: the planner that led at the end speaks for the plan (a killed primary
  // wrote none); the other is kept beside it.
  const json standby = read_json(out / "planner_standby_summary.json");
  if (standby.is_object()) {
    if (!planner.is_object() || standby.value("leading_at_end", false)) {
      if (planner.is_object()) summary["planner_primary"] = planner;
      planner = standby;
    } else {
      summary["planner_standby"] = standby;
    }
  }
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
  json arms = json::array();
  for (int i = 1; i <= agents; ++i) {
    const json b = read_json(out / ("coflow_arm_bridge_" + std::to_string(i) + "_summary.json"));
    if (b.is_object()) arms.push_back(b);
  }
  if (!arms.empty()) summary["arm_bridges"] = arms;
  summary["agents"] = team;
  summary["deadline_misses"] = deadline_misses;
  summary["input_timeouts"] = input_timeouts;
  return summary;
}

int conclude_flight(const std::string& me, const fs::path& out, json summary,
                    const std::string& failure, bool print_json) {
  const bool reached = summary.value("reached", false);
  summary["reached"] = reached && failure.empty();
  if (!failure.empty()) summary["failure"] = failure;
  node::write_text_file((out / "summary.json").string(), summary.dump(2) + "\n");
  if (print_json) std::cout << summary.dump(2) << "\n";
  if (!failure.empty()) {
    std::cerr << me << "failed: " << failure << "\n";
    return 1;
  }
  if (!reached && summary.value("end", "") == "landed") {
    // The team came down before the goal and the run ended at rest: say why each agent
    // landed (a person's LAND or ABORT: "operator"), and where.
    std::string causes;
    if (summary.contains("agents") && summary["agents"].is_array()) {
      for (const json& a : summary["agents"]) {
        if (!a.is_object() || !a.contains("land_cause")) continue;
        causes += (causes.empty() ? "" : ", ") + std::string("agent ") +
                  std::to_string(a.value("id", 0)) + " " + a.value("land_cause", "");
      }
    }
    char where[96];
    std::snprintf(where, sizeof where, "%.2f m from the goal, at t = %.1f s",
                  summary.value("final_distance_m", -1.0), summary.value("landed_at_s", -1.0));
    std::cerr << me << "the team landed before the goal (" << (causes.empty() ? "?" : causes)
              << "), " << where << "\n";
    return 4;
  }
  if (!reached) {
    std::cerr << me << "the payload did not reach the goal\n";
    return 3;
  }
  return 0;
}

}  // namespace coflow::tools
