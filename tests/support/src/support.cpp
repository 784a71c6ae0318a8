#include "coflow/testing/support.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace coflow::testing {

namespace fs = std::filesystem;

int test_domain_id() { return static_cast<int>(getpid() % 230); }

namespace {
bool udp_port_free(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}
}  // namespace

int free_udp_port_pair() {
  constexpr int kFirst = 2000, kPairs = 2700;  // 2000 .. 7399
  const int start = static_cast<int>(getpid() % kPairs);
  for (int i = 0; i < kPairs; ++i) {
    const int port = kFirst + 2 * ((start + i) % kPairs);
    if (udp_port_free(port) && udp_port_free(port + 1)) return port;
  }
  throw std::runtime_error("free_udp_port_pair: no free pair below 7400");
}

std::string unique_topic_prefix() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string p = "t" + std::to_string(getpid()) + "_";
  if (info != nullptr) p += std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : p) {
    if (c == '/') c = '_';
  }
  return p + "/";
}

std::string binary(const std::string& relative) {
  return std::string(COFLOW_BINARY_DIR) + "/" + relative;
}

Child::Child(const std::string& path, const std::vector<std::string>& args) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(path.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // The test process may block signals; the child must start with a clean mask.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(path.c_str(), argv.data());
    std::perror("execv");
    _exit(127);
  }
  close(fds[1]);
  out_fd_ = fds[0];
}

Child::~Child() {
  if (running()) {
    kill(pid_, SIGKILL);
    wait_exit(std::chrono::milliseconds(5000));
  }
  if (out_fd_ >= 0) close(out_fd_);
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::int64_t line_field(const std::string& line, const std::string& key) {
  const auto pos = line.find(key + "=");
  if (pos == std::string::npos) return -1;
  return std::stoll(line.substr(pos + key.size() + 1));
}

bool Child::read_some(std::chrono::milliseconds timeout) {
  pollfd p{out_fd_, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
  char buf[4096];
  const ssize_t n = read(out_fd_, buf, sizeof buf);
  if (n <= 0) return false;
  partial_.append(buf, static_cast<std::size_t>(n));
  std::size_t pos;
  while ((pos = partial_.find('\n')) != std::string::npos) {
    lines_.push_back(partial_.substr(0, pos));
    partial_.erase(0, pos + 1);
  }
  return true;
}

void Child::drain() {
  while (read_some(std::chrono::milliseconds(0))) {
  }
}

std::optional<std::string> Child::wait_for_line(const std::string& needle,
                                                std::chrono::milliseconds timeout,
                                                std::size_t from) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  std::size_t checked = from;
  for (;;) {
    for (; checked < lines_.size(); ++checked) {
      if (lines_[checked].find(needle) != std::string::npos) return lines_[checked];
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    if (!read_some(left) && !running()) {
      // Drain what is left after exit, then give up.
      while (read_some(std::chrono::milliseconds(0))) {
      }
      for (; checked < lines_.size(); ++checked) {
        if (lines_[checked].find(needle) != std::string::npos) return lines_[checked];
      }
      return std::nullopt;
    }
  }
}

void Child::signal(int sig) {
  if (pid_ > 0 && !exit_code_) kill(pid_, sig);
}

bool Child::running() {
  if (exit_code_ || pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  return true;
}

std::optional<int> Child::wait_exit(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    // Keep the pipe drained so that a chatty child never blocks on a full pipe.
    if (!read_some(std::chrono::milliseconds(20))) {
      if (std::chrono::steady_clock::now() > until) return std::nullopt;
    }
    if (std::chrono::steady_clock::now() > until && running()) return std::nullopt;
  }
  while (read_some(std::chrono::milliseconds(0))) {
  }
  return exit_code_;
}

namespace {

std::set<unsigned long> socket_inodes(pid_t pid) {
  std::set<unsigned long> out;
  const fs::path dir = "/proc/" + std::to_string(pid) + "/fd";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    char target[256];
    const ssize_t n = readlink(e.path().c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    unsigned long inode = 0;
    if (std::sscanf(target, "socket:[%lu]", &inode) == 1) out.insert(inode);
  }
  return out;
}

std::string hex_to_ipv4(const std::string& hex) {
  const unsigned long v = std::stoul(hex, nullptr, 16);  // little-endian in /proc
  std::ostringstream s;
  s << (v & 0xff) << '.' << ((v >> 8) & 0xff) << '.' << ((v >> 16) & 0xff) << '.'
    << ((v >> 24) & 0xff);
  return s.str();
}

}  // namespace

std::vector<UdpSocket> udp_sockets_of(pid_t pid) {
  const auto inodes = socket_inodes(pid);
  std::vector<UdpSocket> out;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream s(line);
      std::string sl, local, remote, st, queues, tr, retr, uid, timeout;
      unsigned long inode = 0;
      s >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
      if (inodes.count(inode) == 0) continue;
      const auto colon = local.find(':');
      const std::string addr_hex = local.substr(0, colon);
      const int port = static_cast<int>(std::stoul(local.substr(colon + 1), nullptr, 16));
      std::string addr = addr_hex.size() == 8 ? hex_to_ipv4(addr_hex) : "ipv6:" + addr_hex;
      out.push_back({addr, port});
    }
  }
  return out;
}

namespace {

bool fastdds_shm_name(const std::string& name) {
  return name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing", 0) == 0 ||
         name.rfind("sem.fastrtps_", 0) == 0;
}

// /dev/shm names that `proc_dir` (/proc/<pid>) has open or mapped.
void shm_names_of(const fs::path& proc_dir, std::set<std::string>& out) {
  for (const char* sub : {"/fd", "/map_files"}) {
    std::error_code ec;
    for (const auto& f : fs::directory_iterator(proc_dir.string() + sub, ec)) {
      char target[512];
      const ssize_t n = readlink(f.path().c_str(), target, sizeof target - 1);
      if (n <= 0) continue;
      target[n] = '\0';
      std::string t(target);
      if (t.rfind("/dev/shm/", 0) != 0) continue;
      t = t.substr(9);
      const auto sp = t.find(' ');  // " (deleted)"
      if (sp != std::string::npos) t = t.substr(0, sp);
      out.insert(t);
    }
  }
}

std::set<std::string> shm_in_use() {
  std::set<std::string> open;
  std::error_code ec;
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    const std::string pid = p.path().filename().string();
    if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
    shm_names_of(p.path(), open);
  }
  return open;
}

}  // namespace

void ShmJanitor::track(pid_t pid) {
  std::set<std::string> names;
  shm_names_of("/proc/" + std::to_string(pid), names);
  for (const auto& n : names) {
    if (fastdds_shm_name(n)) tracked_.insert(n);
  }
}

std::size_t ShmJanitor::clean() {
  if (tracked_.empty()) return 0;
  const auto open = shm_in_use();
  std::size_t removed = 0;
  for (const auto& name : tracked_) {
    if (open.count(name) != 0) continue;
    std::error_code ec;
    if (fs::remove("/dev/shm/" + name, ec)) ++removed;
  }
  tracked_.clear();
  return removed;
}

}  // namespace coflow::testing
