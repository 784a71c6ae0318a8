#pragma once
// The summaries the processes of a run write into its folder, merged into one, and the
// end of a flight said once for `coflow run` and `coflow launch`.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace coflow::tools {

// The file parsed, or a null json when it is missing or not JSON.
nlohmann::json read_json(const std::filesystem::path& p);

// sim_summary.json + planner_summary.json + coflow_agent_<i>_summary.json (+ the bridges')
// in `out` as one object, the counters that matter summed over the team.
nlohmann::json merge_summaries(const std::filesystem::path& out, int agents);

// The end of a flight: `reached` only when nothing failed, `failure` when something did;
// written to out/summary.json (atomically, like every summary) and printed unless
// `print_json` is off (the demo prints its own lines); the reason on stderr after `me`
// ("coflow run: "). The exit status: 0 reached, 1 failed, 3 not reached.
int conclude_flight(const std::string& me, const std::filesystem::path& out, nlohmann::json summary,
                    const std::string& failure, bool print_json = true);

}  // namespace coflow::tools
