#pragma once
// The flight's processes across computers, behind the supervisor's backend
// (flight/supervisor.hpp): each in its own ssh session under `coflow remote exec`, whose
// stdin is the launcher's lifeline (closed: the computer stops the process). Every line
// comes back into --out/logs/team.log prefixed `computer/process: ` and into the process's
// own --out/logs/<computer>.<process>.log (on the terminal too with --verbose).
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "flight/supervisor.hpp"
#include "launch/session.hpp"

namespace coflow::tools {

struct RemoteProcess {
  config::RunProcess process;
  std::string computer;               // "uav1"
  std::vector<std::string> ssh_args;  // ssh ... -- coflow remote exec ... -- <process> ...
  std::string label() const { return computer + "/" + process.label(); }    // "uav1/agent 1"
  std::string log_name() const { return computer + "." + process.name(); }  // "uav1.agent_1"
};

class SshBackend : public ProcessBackend {
 public:
  SshBackend(std::vector<RemoteProcess> processes, std::string ssh_path,
             const std::filesystem::path& log_dir, bool verbose);
  std::size_t size() const override { return p_.size(); }
  const config::RunProcess& process(std::size_t i) const override { return p_[i].process; }
  std::string label(std::size_t i) const override { return p_[i].label(); }
  std::string start() override;
  double now_s() const override { return steady_s(); }
  void wait(double timeout_s, int stop_fd) override;
  std::optional<ProcessEnd> ended(std::size_t i) override;
  std::string last_line(std::size_t i) override { return s_[i].last_line; }
  void tell_stop(std::size_t i) override { s_[i].session->close_stdin(); }
  void force_stop(std::size_t i) override;
  // The computer's `coflow remote exec` has its own grace before SIGKILL, and a round trip.
  double stop_margin_s() const override { return 3.0; }

  int up_count() const;
  // The processes their computers started again (restart: on-failure), as they said.
  const std::vector<Restart>& restarts() const { return restarts_; }
  void note(const std::string& line);  // a line of the launcher's own into team.log
  // --detach: each session says its process's pid and ends; "" or why not, per process.
  std::vector<std::string> detached(double timeout_s, std::vector<std::string>& said);

 private:
  struct Watch {
    std::unique_ptr<Session> session;
    std::ofstream raw;
    std::string last_line;  // of the process's own output
    std::string end;        // the wrapper's "exited with status 0" / "killed by SIGKILL"
    bool up{false}, done{false};
    int forced{0};
  };
  void line_of(std::size_t i, const std::string& line);

  std::vector<RemoteProcess> p_;
  std::string ssh_path_;
  std::filesystem::path log_dir_;
  bool verbose_{false};
  std::vector<Watch> s_;
  std::ofstream team_log_;
  std::vector<Restart> restarts_;
  double started_s_{0.0};
};

}  // namespace coflow::tools
