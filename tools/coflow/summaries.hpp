#pragma once
// The summaries the processes of a run write into its folder, merged into one.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace coflow::tools {

// The file parsed, or a null json when it is missing or not JSON.
nlohmann::json read_json(const std::filesystem::path& p);

// sim_summary.json + planner_summary.json + coflow_agent_<i>_summary.json (+ the bridge's)
// in `out` as one object, the counters that matter summed over the team.
nlohmann::json merge_summaries(const std::filesystem::path& out, int agents);

}  // namespace coflow::tools
