#pragma once
// Child processes, started and waited for in one way everywhere (`coflow run`'s
// launcher, `coflow plot`, the plan command's plot):
//   - an argument vector, never a shell, built before fork(), so that nothing allocates
//     between fork() and exec() (the child of a multi-threaded parent may only make
//     async-signal-safe calls);
//   - the child dies with its parent: PR_SET_PDEATHSIG(SIGTERM) between fork and exec,
//     then a check that the parent has not died already (it would never be signalled);
//   - waited for through a pidfd with poll(), never by sleeping and polling.
// PR_SET_PDEATHSIG fires when the *thread* that forked exits: spawn from a thread that
// lives as long as the children (the main thread, in coflow).

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace coflow::runtime {

struct SpawnOptions {
  std::string output_path;       // stdout and stderr to this file (truncated); "" inherits ours
  bool append_output{false};     // output_path appended to instead (a restarted process's log)
  std::string error_path;        // stderr to this file instead (truncated); "" as stdout
  bool own_process_group{true};  // a Ctrl-C in the terminal reaches only the parent
  bool die_with_parent{true};    // SIGTERM when the parent dies (PR_SET_PDEATHSIG)
  // Descriptors the caller keeps owning (make them O_CLOEXEC), handed to the child: its
  // stdin instead of /dev/null, and its stdout and stderr instead of output_path. The
  // launcher over ssh uses them for a stdin whose end is the launcher's life and for
  // output it reads line by line.
  int stdin_fd{-1};
  int stdout_fd{-1};
};

class ChildProcess {
 public:
  // Starts `path` with `args` (argv[0] is `path`). Throws std::runtime_error with one line
  // when it cannot be started (fork, or an executable that exec cannot run: its exit
  // status is then 127, reported by the first wait).
  ChildProcess(const std::string& path, const std::vector<std::string>& args,
               const SpawnOptions& options = {});
  ~ChildProcess();  // closes the pidfd; a child still running is left running (stop() it first)
  ChildProcess(ChildProcess&& other) noexcept;
  // Takes the other's child; this one's must have been reaped (its pidfd is closed).
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  int pidfd() const { return pidfd_; }  // readable once the child has exited
  // Reaps the child if it has exited (never blocks); true once it has.
  bool reap();
  bool exited() const { return exited_; }
  int status() const { return status_; }  // waitpid() status, once exited
  // Blocks until the child exits (up to `timeout`; negative: no limit). True when it did.
  bool wait(std::chrono::milliseconds timeout = std::chrono::milliseconds(-1));
  void signal(int sig) const;
  // SIGTERM, then SIGKILL after `grace` if it is still there; reaped either way.
  void stop(std::chrono::milliseconds grace);
  // "exited with status 3", "killed by SIGKILL", ...
  std::string describe() const;

 private:
  pid_t pid_{-1};
  int pidfd_{-1};
  bool exited_{false};
  int status_{0};
};

// "exited with status 3", "killed by SIGKILL" (the signal's name, not its description).
std::string describe_wait_status(int status);

// Waits until one of `children` that was still running exits, `extra_fd` (>= 0) is
// readable, or `timeout` passes. Returns the index of the child that exited (reaped), -2
// when extra_fd woke it, -1 on time-out.
int wait_any(std::vector<ChildProcess>& children, int extra_fd, std::chrono::milliseconds timeout);

// Runs `path args...` to its end with inherited output; returns its exit status, or -1
// when it could not run or was killed.
int run_to_end(const std::string& path, const std::vector<std::string>& args);

// A data file shipped with the tools (e.g. "plot_run.py"), found relative to this
// executable: <prefix>/share/coflow/tools/<name>, installed or in the build tree (which
// mirrors that layout). "" when there is none.
std::string find_tool_file(const std::string& name);

}  // namespace coflow::runtime
