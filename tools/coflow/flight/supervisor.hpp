#pragma once
// The one supervisor of a flight's processes, for `coflow run` (local children) and
// `coflow launch` (ssh sessions to the onboard computers): the same judging over an
// abstract backend that starts, watches and stops the processes.
//
//   - the master (the simulator, which owns time; the planner on a team without one) ending
//     cleanly ends the run: the others have `grace_s` to end on their own, then are told to
//     stop, and made to after another `grace_s` (plus the backend's margin);
//   - a clean exit just before the master's is the end of the run seen first: the master has
//     `grace_s` to confirm it; past that the process "stopped before the run ended";
//   - any other end is a lost process, named with its last log line. Locally that stops the
//     run; across computers the others are left to the team's failsafes (docs/failsafe.md)
//     unless the master was lost or the way to a process (its ssh session);
//   - a process the options allow to restart (restart: on-failure; an agent or a bridge, or
//     a planner whose peer runs; never the master) that dies is started again at once, at
//     most `max_restarts` times, said and counted, not failed; one that refused its input
//     (exit 2) or whose way is lost is not (it would only refuse or be lost again);
//   - a stop signal, or a run longer than `timeout_s`, stops every process;
//   - once the processes are told to stop, how they end is in their logs, not judged.
// The first failure is the run's. No clock of its own: the backend's, so that the rules are
// tested over a fake one (tests/tools/supervisor_test.cpp).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "coflow/config/run_layout.hpp"

namespace coflow::tools {

// Where stop signals come from (StopSignals in launcher.hpp: SIGINT, SIGTERM, SIGHUP).
class StopSource {
 public:
  virtual ~StopSource() = default;
  virtual int fd() const = 0;    // readable when a signal waits; -1 for none
  virtual int take() const = 0;  // the signal that arrived (never blocks), or 0
};

// How a process ended, as its backend saw it.
struct ProcessEnd {
  bool clean{false};      // exit status 0
  std::string how;        // "killed by SIGKILL", "exited with status 1", ...
  bool link_lost{false};  // the backend lost its way to the process (an ssh session)
  // Exit status 2: it refused its input (a key file, an option; contracts.md), so it never
  // flew and the team cannot without it.
  bool refused{false};
};

class ProcessBackend {
 public:
  virtual ~ProcessBackend() = default;
  virtual std::size_t size() const = 0;
  virtual const config::RunProcess& process(std::size_t i) const = 0;
  virtual std::string label(std::size_t i) const = 0;  // "agent 2", "uav2/agent 2"
  // Starts every process; "" or why not (what started is stopped by the supervisor).
  virtual std::string start() = 0;
  virtual double now_s() const = 0;  // [s] a steady clock
  // Blocks until a process ends, output arrives, `stop_fd` is readable or `timeout_s` passes.
  virtual void wait(double timeout_s, int stop_fd) = 0;
  virtual std::optional<ProcessEnd> ended(std::size_t i) = 0;  // never blocks
  virtual std::string last_line(std::size_t i) = 0;            // of its own output; "" if none
  virtual void tell_stop(std::size_t i) = 0;   // politely (SIGTERM; the ssh session's lifeline)
  virtual void force_stop(std::size_t i) = 0;  // not politely; may be called again, harder
  // Starts process i again after it ended (its `life` from 2 on): "" or why not.
  virtual std::string restart(std::size_t /*i*/, int /*life*/) { return "no restart here"; }
  // [s] beyond grace_s between telling and forcing (the computer's own grace, a round trip).
  virtual double stop_margin_s() const { return 0.0; }
};

struct SupervisorOptions {
  double grace_s{3.0};       // [s] see above
  double timeout_s{1800.0};  // [s] the whole run
  bool stop_on_loss{true};   // false: across computers, the failsafes fly on (see above)
  std::function<void(double elapsed_s)> progress;       // about once a second, if set
  std::function<void(const std::string& line)> report;  // each lost process, at once, if set
  // Which processes are started again when they die (empty: none); see above.
  std::function<bool(std::size_t)> restartable;
  int max_restarts{5};  // per process and run
};

// A process started again.
struct Restart {
  std::string label;  // "agent 2"
  std::string how;    // how its previous life ended: "killed by SIGKILL"
  double at_s{0.0};   // [s] since the run began
  int life{2};
};

struct FlightResult {
  std::string failure;  // "" when the run ended as it should, else the first failure
  double wall_time_s{0.0};
  std::vector<Restart> restarts;
  bool ok() const { return failure.empty(); }
};

class Supervisor {
 public:
  Supervisor(ProcessBackend& backend, const SupervisorOptions& options);
  // Starts the processes and blocks until every one has ended.
  FlightResult run(const StopSource& stop);
  int lost_count() const { return lost_; }
  int covered_count() const { return covered_; }

 private:
  struct Watch {
    bool ended{false}, judged{false};
    double ended_at_s{0.0};
    ProcessEnd end;
  };
  void take_ends();
  void judge(std::size_t i);
  void check_deadlines();
  void lose(std::size_t i, const std::string& why);
  bool covered(std::size_t i);    // a lost planner whose peer runs on
  bool restarted(std::size_t i);  // started again (restartable), said
  void begin_stop(const std::string& why);
  double next_deadline_s() const;
  bool all_ended() const;
  double elapsed_s() const { return b_.now_s() - start_s_; }

  ProcessBackend& b_;
  const SupervisorOptions& o_;
  std::vector<Watch> w_;
  std::size_t master_{0};
  double start_s_{0.0};
  bool master_done_{false}, stopping_{false};
  double master_done_at_s_{0.0}, force_at_s_{0.0};
  int lost_{0};
  int covered_{0};          // lost planners whose peer led on
  std::vector<int> lives_;  // per process: 1 + its restarts
  std::vector<Restart> restarts_;
  std::string failure_;
};

// The process whose clean end ends the run: the simulator, or the planner without one.
std::size_t master_of(const ProcessBackend& b);

// "SIGINT", "SIGTERM", "SIGHUP".
std::string signal_name(int sig);

}  // namespace coflow::tools
