#pragma once
// The local side of a flight (`coflow run`): every process as its own OS process on this
// computer, behind the supervisor's backend (flight/supervisor.hpp). Children are
// runtime::ChildProcess: no shell, they die with the launcher, their output goes to
// logs/<name>.log, and they are waited for through pidfds; SIGINT, SIGTERM and SIGHUP
// (a closed terminal or SSH session) to the launcher stop them all.

#include <signal.h>

#include <string>
#include <vector>

#include "coflow/runtime/child_process.hpp"
#include "flight/supervisor.hpp"

namespace coflow::tools {

// The launcher's stop signals (SIGINT, SIGTERM, SIGHUP), read from a file descriptor that
// poll() watches beside the children's pidfds, instead of a handler with globals. Make it
// first, before any thread (DDS's included) exists: every thread must block them, or the
// kernel hands a signal to one that does not and the default action kills the launcher.
class StopSignals : public StopSource {
 public:
  StopSignals();
  ~StopSignals() override;  // restores the signal mask
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  int fd() const override { return fd_; }
  int take() const override;  // the signal that arrived, or 0

 private:
  sigset_t set_{}, old_{};
  int fd_{-1};
};

// One local process: its place in the layout, its executable and arguments.
struct LocalProcess {
  config::RunProcess process;
  std::string path;  // executable
  std::vector<std::string> args;
  std::string log_name() const { return "coflow_" + process.name(); }  // logs/<it>.log
};

class LocalBackend : public ProcessBackend {
 public:
  LocalBackend(std::vector<LocalProcess> processes, std::string log_dir);
  ~LocalBackend() override;  // whatever still runs is killed (the supervisor stops them first)
  std::size_t size() const override { return p_.size(); }
  const config::RunProcess& process(std::size_t i) const override { return p_[i].process; }
  std::string label(std::size_t i) const override { return p_[i].process.label(); }
  std::string start() override;
  double now_s() const override;
  void wait(double timeout_s, int stop_fd) override;
  std::optional<ProcessEnd> ended(std::size_t i) override;
  std::string last_line(std::size_t i) override;
  void tell_stop(std::size_t i) override;
  void force_stop(std::size_t i) override;
  // The same executable and arguments, with --life; its log appended to.
  std::string restart(std::size_t i, int life) override;

 private:
  std::vector<LocalProcess> p_;
  std::string log_dir_;
  std::vector<runtime::ChildProcess> children_;  // the first children_.size() of p_
};

// Where a coflow executable lives: beside this program when installed, else the build tree.
std::string find_executable(const std::string& name);

}  // namespace coflow::tools
