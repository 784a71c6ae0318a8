#pragma once
// Helpers for tests that use real DDS and real processes: isolation (domain id, topic
// prefix), child processes with bounded waits, socket inspection, /dev/shm clean-up.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace coflow::testing {

// A domain id unique to this test process (pid-based, within Fast DDS's 0..232).
int test_domain_id();

// A pair of adjacent UDP ports (p, p + 1) free on 127.0.0.1 now, for a test's NatNet hop. Drawn
// below 7400 so that no DDS participant (ports 7400 + 250 * domain + ...) and no ephemeral
// socket (32768 and up) can take them while the test runs; the draw starts per process.
int free_udp_port_pair();
// A topic prefix unique to the running gtest test ("t<pid>_<Suite>_<Test>/").
std::string unique_topic_prefix();
// Path of a built coflow executable (from COFLOW_BINARY_DIR).
std::string binary(const std::string& relative);
// CLOCK_MONOTONIC in ns: the clock coflow processes stamp their wall-clock lines with.
std::int64_t monotonic_ns();
// The integer after "key=" in a "KEY=value ..." report line; -1 when absent.
std::int64_t line_field(const std::string& line, const std::string& key);

// A child process with its stdout (and stderr) read line by line.
class Child {
 public:
  Child(const std::string& path, const std::vector<std::string>& args);
  ~Child();  // SIGKILL + reap if still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  // Waits up to `timeout` for a stdout line containing `needle`, at or after line index
  // `from` (lines().size() before an event: only what came after it); returns the line.
  std::optional<std::string> wait_for_line(const std::string& needle,
                                           std::chrono::milliseconds timeout, std::size_t from = 0);
  // Reads whatever output is already waiting in the pipe (then lines().size() counts
  // everything the child printed up to now).
  void drain();
  // All lines read so far.
  const std::vector<std::string>& lines() const { return lines_; }
  void signal(int sig);
  // Waits up to `timeout` for exit; returns the exit code (128+sig when signalled).
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  bool running();

 private:
  bool read_some(std::chrono::milliseconds timeout);
  pid_t pid_{-1};
  int out_fd_{-1};
  std::string partial_;
  std::vector<std::string> lines_;
  std::optional<int> exit_code_;
};

struct UdpSocket {
  std::string local_address;  // dotted quad
  int local_port;
};
// UDP sockets (IPv4 and IPv6) owned by process `pid` (from /proc/<pid>/fd and /proc/net/udp[6]).
std::vector<UdpSocket> udp_sockets_of(pid_t pid);

// Removes the Fast DDS shared-memory files that the tracked processes had mapped and
// that no live process holds any more (a process killed with SIGKILL leaves them
// behind). Only tracked files are touched: another test's live segments are never
// removed, even while it is between two uses of them.
class ShmJanitor {
 public:
  ShmJanitor() = default;
  ~ShmJanitor() { clean(); }
  // Records the /dev/shm files `pid` has open or mapped now (call before killing it).
  void track(pid_t pid);
  std::size_t clean();

 private:
  std::set<std::string> tracked_;
};

}  // namespace coflow::testing
