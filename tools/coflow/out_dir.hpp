#pragma once
// The output folder of `coflow run`, `coflow plan` and `coflow compare` (contracts.md,
// docs/comparison.md; compare's --scenarios folder too): created when
// missing; files of an earlier coflow run or plan in it are replaced; a folder holding
// anything coflow did not write is refused, and nothing in it is touched. A folder is
// coflow's when it carries the marker file `.coflow` that coflow writes first.
#include <filesystem>
#include <string>

namespace coflow::tools {

enum class OutKind { kRun, kPlan, kLaunch, kCompare, kCompareScenarios };

// "" when `dir` is ready (created, or emptied of coflow's earlier files, marked); else one
// line saying why not (nothing was changed then).
std::string prepare_out_dir(const std::filesystem::path& dir, OutKind kind);
// The same verdict without changing anything: "" when prepare_out_dir would accept `dir`
// (a command with two folders checks both before it prepares either).
std::string out_dir_refusal(const std::filesystem::path& dir);

}  // namespace coflow::tools
