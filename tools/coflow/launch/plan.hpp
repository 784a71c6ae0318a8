#pragma once
// What coflow launch will do, decided before it contacts anybody: per computer, the files
// it copies there (content-addressed) and the remote command line of each of its processes,
// from the flight's layout (flight/processes.hpp: the same processes and arguments as
// coflow run). `--dry-run` prints it.
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "launch.hpp"
#include "launch/ssh.hpp"
#include "scenario_check.hpp"
#include "team.hpp"

namespace coflow::tools {

struct Shipped {
  std::string local;   // what is copied
  std::string remote;  // <work>/files/<sha256>/<name>
  std::string key;     // <sha256>/<name>
};

struct ComputerPlan {
  const Computer* c{nullptr};
  std::unique_ptr<Ssh> ssh;
  Shipped scenario, profile;
  std::string profile_text;  // rendered for this computer (render_profile)
  std::string run_dir;       // <work>/runs/<id>
  // Its processes, each with its remote argv (`coflow remote exec ... -- <process> ...`).
  std::vector<std::pair<config::RunProcess, std::vector<std::string>>> commands;
};

// The flight's names: `id` is unique to this launch, the partition is the run's.
struct LaunchNames {
  std::string name, id, partition;
};

std::vector<ComputerPlan> plan_launch(const LaunchArgs& a, const Team& team,
                                      const check::CheckedScenario& checked,
                                      const LaunchNames& names);

// `--dry-run`: what would be copied and run where.
void print_plan(std::ostream& os, const LaunchArgs& a, const Team& team,
                const check::CheckedScenario& checked, const std::vector<ComputerPlan>& plans);

std::string slurp(const std::string& path);
std::string seconds_text(double s);  // "%g"

}  // namespace coflow::tools
