// coflow_plan_tool --scenario FILE --out DIR [--no-plot]: `coflow plan` until the CLI wires it.
#include <cstring>
#include <iostream>
#include <string>

#include "coflow/planner/plan_command.hpp"

int main(int argc, char** argv) {
  std::string scenario;
  std::string out;
  coflow::planner::PlanCommandOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scenario" && i + 1 < argc) {
      scenario = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--no-plot") {
      options.plot = false;
    } else {
      std::cerr << "usage: coflow_plan_tool --scenario FILE --out DIR [--no-plot]\n";
      return 2;
    }
  }
  if (scenario.empty() || out.empty()) {
    std::cerr << "usage: coflow_plan_tool --scenario FILE --out DIR [--no-plot]\n";
    return 2;
  }
  return coflow::planner::run_plan_command(scenario, out, options);
}
