#pragma once
// The output folder of `coflow run` and `coflow plan` (contracts.md): created when
// missing; files of an earlier coflow run or plan in it are replaced; a folder holding
// anything coflow did not write is refused, and nothing in it is touched. A folder is
// coflow's when it carries the marker file `.coflow` that coflow writes first.
#include <filesystem>
#include <string>

namespace coflow::tools {

enum class OutKind { kRun, kPlan, kLaunch };

// "" when `dir` is ready (created, or emptied of coflow's earlier files, marked); else one
// line saying why not (nothing was changed then).
std::string prepare_out_dir(const std::filesystem::path& dir, OutKind kind);

}  // namespace coflow::tools
