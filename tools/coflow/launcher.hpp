#pragma once
// Starts every process of a scenario as its own OS process, supervises them (one fails
// -> all stop, the run fails with the reason), collects their logs and merges their
// summaries into DIR/summary.json.

#include <string>
#include <vector>

namespace coflow::tools {

struct ProcessSpec {
  std::string name;                // e.g. "coflow_agent_2": its log is logs/<name>.log
  std::string path;                // executable
  std::vector<std::string> args;
  bool is_master{false};           // its clean exit ends the run (the simulator)
};

struct LaunchResult {
  bool ok{false};
  std::string failure;             // why not, for people
  double wall_time_s{0.0};
};

// Blocks until the master exits (then gives the others `grace_s` to stop) or any process
// fails; SIGINT/SIGTERM to the caller stop every child. `progress` is called about once
// a second with nothing (the caller prints what it knows).
LaunchResult launch_and_supervise(const std::vector<ProcessSpec>& specs, const std::string& log_dir,
                                  double timeout_s, double grace_s, bool (*should_stop)(),
                                  void (*progress)(double elapsed_s));

// Where a coflow executable lives: beside this program when installed, else the build tree.
std::string find_executable(const std::string& name);

}  // namespace coflow::tools
