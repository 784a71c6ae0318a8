#include "compare_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <system_error>

#include "coflow/config/yaml_node.hpp"
#include "coflow/planner/compare.hpp"
#include "coflow/runtime/child_process.hpp"
#include "out_dir.hpp"
#include "scenario_check.hpp"

namespace coflow::tools {

namespace {

namespace fs = std::filesystem;
using planner::CompareCase;

constexpr int kDefaultCount = 100;          // random scenarios when no --scenario is given
constexpr std::size_t kProgressEvery = 10;  // scenarios per progress line

// What one invocation flies and where it writes, settled before anything is touched.
struct ComparePlan {
  fs::path out, scenarios_dir;
  int count{0};
  std::vector<scenario::Scenario> random;  // generated, not yet written
  std::vector<CompareCase> given;          // read and checked
};

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
  if (!out) std::cerr << "coflow compare: " << p.string() << ": cannot write\n";
  return static_cast<bool>(out);
}

// --scenario PATH...: each a file, or a folder whose *.yaml and *.yml are taken (sorted).
std::string given_files(const std::vector<std::string>& paths, std::vector<std::string>& files) {
  for (const std::string& p : paths) {
    std::error_code ec;
    if (!fs::is_directory(p, ec)) {
      if (!fs::exists(p, ec)) return p + ": --scenario: no such file or folder";
      files.push_back(p);
      continue;
    }
    std::vector<std::string> in;
    for (const auto& e : fs::directory_iterator(p, ec)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file(ec) && (ext == ".yaml" || ext == ".yml"))
        in.push_back(e.path().string());
    }
    if (ec) return p + ": --scenario: cannot be read (" + ec.message() + ")";
    if (in.empty()) return p + ": --scenario: the folder holds no .yaml scenario file";
    std::sort(in.begin(), in.end());
    files.insert(files.end(), in.begin(), in.end());
  }
  return {};
}

// The given files, judged as `coflow plan` judges them, then read for the comparison.
std::string load_given(const CompareArgs& a, std::vector<CompareCase>& cases) {
  std::vector<std::string> files;
  if (a.scenarios.empty()) {
    files = planner::paper_scenario_files();
    if (std::count(files.begin(), files.end(), std::string()) > 0)
      return "the paper's scenarios (deploy/scenarios) are not found";
  } else if (std::string why = given_files(a.scenarios, files); !why.empty()) {
    return why;
  }
  for (const std::string& f : files) {
    try {
      check::check_scenario_file(f);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    CompareCase c;
    if (std::string why = planner::load_compare_case(f, a.dt_s, c); !why.empty()) return why;
    c.record_paths = true;  // the user's (or the paper's) few: each gets its overlay figure
    cases.push_back(std::move(c));
  }
  return {};
}

// Every scenario names its rows in runs.csv and its paths_<name>.csv: no two alike.
std::string unique_names(const ComparePlan& p) {
  std::map<std::string, std::string> seen;  // file stem -> where it came from
  for (const auto& s : p.random) seen[planner::scenario_file_stem(s.name)] = "a random scenario";
  for (const CompareCase& c : p.given) {
    const auto [it, fresh] = seen.emplace(planner::scenario_file_stem(c.scenario.name), c.file);
    if (!fresh)
      return c.file + ": name: '" + c.scenario.name + "' is also " + it->second +
             "'s; each scenario needs a name of its own (it names its rows and paths file)";
  }
  return {};
}

fs::path absolute_path(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  const fs::path c = fs::weakly_canonical(a, ec);
  return ec ? a.lexically_normal() : c;
}

// a lies strictly inside b.
bool inside(const fs::path& a, const fs::path& b) {
  const auto [ai, bi] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  return bi == b.end() && ai != a.end();
}

// Both folders are checked before either is prepared: a refusal touches nothing. A given
// file inside a folder about to be replaced would be lost: refused too.
std::string check_folders(const ComparePlan& p) {
  const fs::path out = absolute_path(p.out), sc = absolute_path(p.scenarios_dir);
  const bool random = p.count > 0;
  for (const CompareCase& c : p.given) {
    const fs::path f = absolute_path(c.file);
    if (inside(f, out) || (random && inside(f, sc)))
      return c.file +
             ": --scenario: is inside a folder this comparison replaces (--out or "
             "--scenarios); copy it elsewhere first";
  }
  if (std::string why = out_dir_refusal(p.out); !why.empty()) return "--out " + why;
  if (!random) return {};
  if ((inside(sc, out) && sc != out / "scenarios") || inside(out, sc))
    return "--scenarios " + p.scenarios_dir.string() +
           ": is inside --out or holds it; give another folder, or none for OUT/scenarios";
  if (std::string why = out_dir_refusal(p.scenarios_dir); !why.empty()) return "--scenarios " + why;
  return {};
}

std::string make_plan(const CompareArgs& a, ComparePlan& p) {
  p.count = a.count >= 0 ? a.count : a.scenarios.empty() ? kDefaultCount : 0;
  if (p.count > planner::kMaxRandomScenarios)
    return "--count: " + std::to_string(p.count) + " is over the maximum of " +
           std::to_string(planner::kMaxRandomScenarios) + " (docs/comparison.md)";
  if (!(a.max_time_s > 0.0) || !(a.dt_s > 0.0)) return "--max-time and dt must be positive";
  p.out = a.out;
  p.scenarios_dir = a.scenarios_dir.empty() ? p.out / "scenarios" : fs::path(a.scenarios_dir);
  if (std::string why = load_given(a, p.given); !why.empty()) return why;
  std::mt19937_64 rng(a.seed);
  for (int i = 0; i < p.count; ++i)
    p.random.push_back(a.moving ? planner::random_moving_compare_scenario(rng, i)
                                : planner::random_compare_scenario(rng, i));
  if (std::string why = unique_names(p); !why.empty()) return why;
  return check_folders(p);
}

// Writes the random set and reads it back (the path `coflow run` takes), before the given.
bool write_random(const CompareArgs& a, const ComparePlan& p, std::vector<CompareCase>& cases) {
  for (int i = 0; i < p.count; ++i) {
    const fs::path f = p.scenarios_dir / planner::random_scenario_file_name(i, a.moving);
    const std::string comment = std::string("coflow compare ") + (a.moving ? "--moving " : "") +
                                "--seed " + std::to_string(a.seed) + ": random scenario " +
                                std::to_string(i);
    if (!write_file(f, planner::scenario_to_yaml(p.random[i], comment))) return false;
    CompareCase c;
    if (std::string why = planner::load_compare_case(f.string(), a.dt_s, c); !why.empty()) {
      std::cerr << "coflow compare: " << why << '\n';
      return false;
    }
    c.record_paths = i == 0;  // one random overlay figure
    cases.push_back(std::move(c));
  }
  return true;
}

// Flies every case; each scenario's paths are written as soon as it is flown, then dropped.
bool fly_all(const CompareArgs& a, const ComparePlan& p, const std::vector<CompareCase>& cases,
             std::vector<planner::ScenarioResult>& results) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const CompareCase& c : cases) {
    planner::ScenarioResult r = planner::fly_scenario(c, a.max_time_s);
    if (!r.paths.empty() &&
        !write_file(p.out / planner::paths_file_name(r.scenario), planner::paths_csv(r)))
      return false;
    r.paths.clear();
    results.push_back(std::move(r));
    const std::size_t done = results.size();
    if (!a.quiet && (done % kProgressEvery == 0 || done == cases.size())) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "coflow compare: " << done << "/" << cases.size() << " scenarios flown ("
                << static_cast<long>(s) << " s)\n";
    }
  }
  return true;
}

void draw_figures(const fs::path& out) {
  const std::string script = runtime::find_tool_file("plot_compare.py");
  if (script.empty()) {
    std::cerr << "coflow compare: warning: plot_compare.py is not installed beside this "
                 "program (share/coflow/tools); no figures\n";
    return;
  }
  const int rc = runtime::run_to_end("/usr/bin/python3", {script, out.string()});
  if (rc != 0)
    std::cerr << "coflow compare: warning: /usr/bin/python3 with matplotlib is needed for the "
                 "figures (exit "
              << rc << "); the tables are written\n";
}

}  // namespace

CLI::App* add_compare_command(CLI::App& app, CompareArgs& a) {
  auto* c = app.add_subcommand(
      "compare", "fly the paper's planner and the baselines offline on a seeded scenario set");
  c->add_option("--out", a.out, "output folder: tables, figures, scenarios/ (new or coflow's)")
      ->required();
  c->add_option("--scenarios", a.scenarios_dir,
                "folder for the random scenarios (random_NNN.yaml; new or coflow's; "
                "default OUT/scenarios)");
  c->add_option("--scenario", a.scenarios,
                "scenario file or folder of .yaml to fly (repeatable; instead of the paper's "
                "three)");
  c->add_option("--count", a.count,
                "random scenarios, at most " + std::to_string(planner::kMaxRandomScenarios) +
                    " (default 100; 0 with --scenario)");
  c->add_option("--seed", a.seed, "seed of the random scenarios");
  c->add_option("--max-time", a.max_time_s, "simulated seconds per flight")
      ->check(CLI::Range(0.1, 3600.0));
  c->add_flag(
      "--no-plot", [&a](std::int64_t) { a.plot = false; }, "tables only");
  c->add_flag("--quiet", a.quiet, "no progress lines");
  c->add_flag("--moving", a.moving,
              "the random set has 1-4 obstacles crossing the straight line at up to 0.5 m/s "
              "(moving_NNN.yaml; docs/comparison.md)");
  return c;
}

int compare(const CompareArgs& a) {
  ComparePlan p;
  if (std::string why = make_plan(a, p); !why.empty()) {
    std::cerr << "coflow compare: " << why << '\n';
    return 2;
  }
  if (std::string why = prepare_out_dir(p.out, OutKind::kCompare); !why.empty()) {
    std::cerr << "coflow compare: --out " << why << '\n';
    return 2;
  }
  if (p.count > 0) {
    if (std::string why = prepare_out_dir(p.scenarios_dir, OutKind::kCompareScenarios);
        !why.empty()) {
      std::cerr << "coflow compare: --scenarios " << why << '\n';
      return 2;
    }
  }
  std::vector<CompareCase> cases;
  if (!write_random(a, p, cases)) return 2;
  for (CompareCase& c : p.given) cases.push_back(std::move(c));
  std::vector<planner::ScenarioResult> results;
  if (!fly_all(a, p, cases, results)) return 2;
  const planner::CompareResult r =
      planner::summarize(std::move(results), {p.count, a.seed, a.max_time_s, a.dt_s});
  if (!write_file(p.out / "runs.csv", planner::runs_csv(r)) ||
      !write_file(p.out / "summary.csv", planner::summary_csv(r)) ||
      !write_file(p.out / "summary.md", planner::summary_md(r)) ||
      !write_file(p.out / "summary.json", planner::summary_json(r)))
    return 2;
  if (a.plot) draw_figures(p.out);
  std::cout << planner::summary_md(r);
  return 0;
}

}  // namespace coflow::tools
