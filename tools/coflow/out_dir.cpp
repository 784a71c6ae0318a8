#include "out_dir.hpp"

#include <fstream>
#include <regex>
#include <vector>

namespace coflow::tools {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = ".coflow";

bool our_file(const std::string& name) {
  static const std::regex kFiles(
      R"((truth\.csv|ticks\.csv|summary\.json|sim_summary\.json|planner_summary\.json|planner_standby_summary\.json|mocap_bridge_summary\.json|)"
      R"(coflow_agent_[0-9]+_summary\.json|coflow_(px4|arm)_bridge_[0-9]+_summary\.json|run\.png|)"
      R"(centroid\.csv|plan\.png|[A-Za-z0-9_.]+\.json\.tmp|\.coflow|[A-Za-z0-9_.-]+\.mcap|)"
      // coflow compare: its tables and figures, and its random scenarios (--scenarios DIR).
      R"(runs\.csv|summary\.csv|summary\.md|distributions\.png|paths_[A-Za-z0-9_.-]*\.(csv|png)|)"
      R"((random|moving)_[0-9]+\.yaml))");
  return std::regex_match(name, kFiles);
}

// coflow compare's OUT/scenarios: its random scenarios and their marker, nothing else.
bool random_scenario_name(const std::string& name) {
  static const std::regex kFiles(R"((random|moving)_[0-9]+\.yaml|\.coflow)");
  return std::regex_match(name, kFiles);
}

// A folder that holds only regular files `ok` accepts (and, when `logs_inside`, a logs/ of ours).
bool folder_of(const fs::path& dir, bool (*ok)(const std::string&), bool logs_inside);

bool log_name(const std::string& name) {
  // coflow run: <process>.log; coflow launch: team.log and <computer>.<process>.log.
  static const std::regex kLog(R"([A-Za-z0-9_][A-Za-z0-9_.-]*\.log)");
  return std::regex_match(name, kLog);
}

bool profile_name(const std::string& name) {
  static const std::regex kXml(R"([A-Za-z0-9_][A-Za-z0-9_.-]*\.xml)");
  return std::regex_match(name, kXml);
}

bool folder_of(const fs::path& dir, bool (*ok)(const std::string&), bool logs_inside) {
  std::error_code ec;
  for (const auto& l : fs::directory_iterator(dir, ec)) {
    const std::string name = l.path().filename().string();
    if (logs_inside && name == "logs" && l.is_directory(ec)) {
      if (!folder_of(l.path(), log_name, false)) return false;
      continue;
    }
    if (!l.is_regular_file(ec) || !ok(name)) return false;
  }
  return !ec;
}

// coflow launch: computers/<name>/ holds what each computer's processes wrote.
bool computers_folder(const fs::path& dir) {
  std::error_code ec;
  for (const auto& c : fs::directory_iterator(dir, ec)) {
    if (!c.is_directory(ec) || !folder_of(c.path(), our_file, true)) return false;
  }
  return !ec;
}

// What coflow writes in an output folder (a run, a launch or a plan: either may replace the other).
bool ours(const fs::directory_entry& e) {
  const std::string name = e.path().filename().string();
  std::error_code ec;
  if (e.is_directory(ec)) {
    if (name == "logs")
      return folder_of(e.path(), log_name, false);  // the processes' logs, nothing else
    if (name == "profiles") return folder_of(e.path(), profile_name, false);
    if (name == "computers") return computers_folder(e.path());
    if (name == "scenarios") return folder_of(e.path(), random_scenario_name, false);
    return false;
  }
  return e.is_regular_file(ec) && our_file(name);
}

}  // namespace

// Why `dir` may not be used (one line), or "" when it is missing, empty or coflow's.
std::string out_dir_refusal(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return {};
  if (!fs::is_directory(dir, ec)) return dir.string() + ": is not a folder";
  bool empty = true;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    empty = false;
    if (!ours(e)) {
      return dir.string() + ": holds " + e.path().filename().string() +
             ", which coflow did not write; choose an empty or new folder (nothing was touched)";
    }
  }
  if (ec) return dir.string() + ": cannot be read (" + ec.message() + ")";
  if (!empty && !fs::exists(dir / kMarker, ec)) {
    return dir.string() + ": is not a coflow output folder (no " + kMarker +
           " marker); choose an empty or new folder (nothing was touched)";
  }
  return {};
}

const char* marker_text(OutKind kind) {
  switch (kind) {
    case OutKind::kRun:
      return "coflow run\n";
    case OutKind::kLaunch:
      return "coflow launch\n";
    case OutKind::kCompare:
      return "coflow compare\n";
    case OutKind::kCompareScenarios:
      return "coflow compare: random scenarios\n";
    case OutKind::kPlan:
      break;
  }
  return "coflow plan\n";
}

std::string prepare_out_dir(const fs::path& dir, OutKind kind) {
  if (std::string why = out_dir_refusal(dir); !why.empty()) return why;
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) return dir.string() + ": cannot be made (" + ec.message() + ")";
  } else {
    std::vector<fs::path> earlier;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (!ours(e)) return dir.string() + ": changed while it was checked (nothing was touched)";
      earlier.push_back(e.path());
    }
    for (const fs::path& p : earlier) fs::remove_all(p, ec);
    if (ec) return dir.string() + ": cannot replace its earlier files (" + ec.message() + ")";
  }
  std::ofstream marker(dir / kMarker);
  marker << marker_text(kind);
  if (!marker) return dir.string() + ": cannot be written";
  return {};
}

}  // namespace coflow::tools
