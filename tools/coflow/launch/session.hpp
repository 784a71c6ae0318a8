#pragma once
// Programs that coflow launch runs on this computer to talk to the others (ssh, scp):
// one run to its end with its output captured, or an ssh session kept open whose stdin
// is the launcher's to write and to close (the lifeline) and whose output is read line by line.
#include <memory>
#include <string>
#include <vector>

#include "coflow/runtime/child_process.hpp"

namespace coflow::tools {

class StopSource;

double steady_s();  // [s] the steady clock
std::string last_nonempty_line(const std::string& text);

// A program run to its end with its output captured, bounded in time, stopped by a stop signal.
struct Captured {
  int code{-1};     // exit status; 255: ssh could not connect (or the session broke)
  std::string out;  // stdout and stderr
  bool timed_out{false};
  int signal{0};  // a stop signal that came meanwhile
};

Captured capture(const std::string& path, const std::vector<std::string>& args, double timeout_s,
                 const StopSource& stop);

// An ssh session kept open: its stdin is ours to write and to close, its output ours to read.
class Session {
 public:
  Session() = default;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  ~Session();

  void open(const std::string& ssh_path, const std::vector<std::string>& args);
  void close_stdin();
  int stdin_fd() const { return in_w_; }
  int output_fd() const { return out_r_; }  // -1 once the output has ended
  runtime::ChildProcess& ssh() { return *ssh_; }
  // Reads what is there; appends whole lines to `lines`. False at the end of the output.
  bool read_some(std::vector<std::string>& lines);
  // The next line, waiting up to `until` (steady seconds); false at the end or time-out.
  bool next_line(std::string& line, double until_s);
  // Closes stdin and waits up to grace_s for the session to end, then stops it.
  void finish(double grace_s);

 private:
  std::unique_ptr<runtime::ChildProcess> ssh_;
  int in_w_{-1}, out_r_{-1};
  std::string partial_;
  std::vector<std::string> queue_;
};

}  // namespace coflow::tools
