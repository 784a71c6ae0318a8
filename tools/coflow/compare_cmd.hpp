#pragma once
// `coflow compare` (docs/comparison.md): the paper's planner and the baselines flown offline
// on seeded random scenarios and on the user's scenario files. The command owns its folders
// (out_dir.hpp: a folder holding anything coflow did not write is refused, nothing in it
// touched) and writes every file; the comparison itself is coflow::planner_compare.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace coflow::tools {

struct CompareArgs {
  std::string out;                     // --out: tables, figures, and scenarios/ by default
  std::string scenarios_dir;           // --scenarios: the random ones; "" = OUT/scenarios
  std::vector<std::string> scenarios;  // --scenario: files, or folders of *.yaml, to fly
  int count{-1};                       // --count: -1 = 100 without --scenario, else 0
  std::uint64_t seed{1};               // of the random scenarios
  double max_time_s{120.0};            // [s] simulated time per flight
  double dt_s{0.005};                  // [s] planner tick (1 / control_rate_hz online)
  bool plot{true};                     // figures by plot_compare.py
  bool quiet{false};                   // no progress lines
  bool moving{false};                  // --moving: the random set is the moving-obstacle one
};

CLI::App* add_compare_command(CLI::App& app, CompareArgs& args);
// 0 every file written; 2 bad input (one line on stderr) or an unwritable output.
int compare(const CompareArgs& args);

}  // namespace coflow::tools
