#pragma once
// Starts every process of a scenario as its own OS process, supervises them (one fails
// -> all stop, the run fails with the reason), and collects their logs. Children are
// runtime::ChildProcess: no shell, they die with the launcher, and they are waited for
// through pidfds; SIGINT, SIGTERM and SIGHUP (a closed terminal or SSH session) to the
// launcher stop them all.

#include <signal.h>

#include <functional>
#include <string>
#include <vector>

namespace coflow::tools {

struct ProcessSpec {
  std::string name;  // e.g. "coflow_agent_2": its log is logs/<name>.log
  std::string path;  // executable
  std::vector<std::string> args;
  bool is_master{false};  // its clean exit ends the run (the simulator)
};

struct LaunchResult {
  bool ok{false};
  std::string failure;  // why not, for people
  double wall_time_s{0.0};
};

// The launcher's stop signals (SIGINT, SIGTERM, SIGHUP), read from a file descriptor that
// poll() watches beside the children's pidfds, instead of a handler with globals. Make it
// first, before any thread (DDS's included) exists: every thread must block them, or the
// kernel hands a signal to one that does not and the default action kills the launcher.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();  // restores the signal mask
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  int fd() const { return fd_; }
  int take() const;  // the signal that arrived, or 0

 private:
  sigset_t set_{}, old_{};
  int fd_{-1};
};

struct LaunchOptions {
  std::string log_dir;
  double timeout_s{1800.0};                        // [s] the whole run
  double grace_s{3.0};                             // [s] to stop after the master, or after SIGTERM
  std::function<void(double elapsed_s)> progress;  // about once a second, if set
};

// Blocks until the master exits (then gives the others grace_s to stop) or any process
// fails, or a stop signal arrives.
LaunchResult launch_and_supervise(const std::vector<ProcessSpec>& specs,
                                  const LaunchOptions& options, const StopSignals& stop);

// Where a coflow executable lives: beside this program when installed, else the build tree.
std::string find_executable(const std::string& name);

}  // namespace coflow::tools
