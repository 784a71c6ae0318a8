#pragma once
// A benchmark binary re-run as its own peer process (the reader or echo "in another
// process"): started with --peer=<domain> and the profile flags, stopped by closing its
// stdin, which the peer polls.
#include <benchmark/benchmark.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace coflow::bench {

class PeerProcess {
 public:
  PeerProcess(const std::string& self, int domain, const std::string& profile_file,
              const std::string& profile) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    std::vector<std::string> args = {self, "--peer=" + std::to_string(domain),
                                     "--profile_file=" + profile_file, "--profile=" + profile};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, self.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[0]);
    if (rc != 0) {
      close(fds[1]);
      throw std::runtime_error("posix_spawn");
    }
    stdin_w_ = fds[1];
  }
  ~PeerProcess() {
    close(stdin_w_);
    int st = 0;
    waitpid(pid_, &st, 0);
  }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

 private:
  pid_t pid_{-1};
  int stdin_w_{-1};
};

// In the peer: has the parent closed our stdin (time to go)?
inline bool stdin_closed() {
  pollfd fd{STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, 0) <= 0) return false;
  char c;
  return read(STDIN_FILENO, &c, 1) <= 0;
}

// "--name=value" -> value.
inline bool take_flag(const char* arg, const char* name, std::string& out) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(arg, name, n) != 0 || arg[n] != '=') return false;
  out = arg + n + 1;
  return true;
}

// This executable's path (for re-running it as the peer).
inline std::string self_exe() {
  char buf[4096];
  const ssize_t len = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  return len > 0 ? std::string(buf, static_cast<std::size_t>(len)) : std::string("/proc/self/exe");
}

// main() of a benchmark that can be its own peer: --peer=<domain> runs `peer(domain)`,
// --profile_file= and --profile= are taken out for the participants, the rest goes to
// Google Benchmark; `release` (optional) runs after the benchmarks, before static
// destruction.
inline int main_with_peer(int argc, char** argv, std::string& profile_file, std::string& profile,
                          int (*peer)(int), void (*release)() = nullptr) {
  std::string peer_domain;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && (take_flag(argv[i], "--peer", peer_domain) ||
                  take_flag(argv[i], "--profile_file", profile_file) ||
                  take_flag(argv[i], "--profile", profile))) {
      continue;
    }
    rest.push_back(argv[i]);
  }
  if (!peer_domain.empty()) return peer(std::stoi(peer_domain));
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (release != nullptr) release();
  return 0;
}

}  // namespace coflow::bench
