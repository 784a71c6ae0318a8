#include "px4_sitl.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/mount.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, not in unistd.h

namespace coflow::testing::px4sitl {

namespace fs = std::filesystem;

namespace {

// A file that the copy flattened from a symbolic link holds the link's target: a sibling's
// name (px4-commander -> "px4", libmicroxrcedds_agent.so.2.3 -> "...so.2.3.0").
std::string flattened_link_target(const fs::path& file) {
  std::error_code ec;
  if (fs::is_symlink(file, ec) || !fs::is_regular_file(file, ec)) return "";
  if (fs::file_size(file, ec) > 255 || ec) return "";
  std::ifstream in(file);
  std::string name;
  std::getline(in, name);
  if (name.empty() || name.find('/') != std::string::npos) return "";
  return fs::exists(file.parent_path() / name, ec) && name != file.filename().string() ? name : "";
}

// `to` mirrors folder `from` with symbolic links: to the originals, and flattened links
// restored as links (PX4 runs its modules through px4-<module> links to itself).
void mirror_with_links(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const fs::path link = to / e.path().filename();
    const std::string target = flattened_link_target(e.path());
    if (!target.empty()) {
      fs::create_symlink(target, link);
    } else {
      fs::create_symlink(fs::absolute(e.path()), link);
    }
  }
}

std::string tail_of(const fs::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& l : last) out += l + '\n';
  return out;
}

}  // namespace

std::string sitl_dir() {
  const char* env = std::getenv("COFLOW_PX4_SITL");
  if (env != nullptr && *env != '\0') return env;
  return COFLOW_PX4_SITL_DIR;
}

std::string missing(const std::string& release) {
  const fs::path d = sitl_dir();
  std::error_code ec;
  if (!fs::exists(d / release / "bin" / "px4", ec) || !fs::is_directory(d / release / "etc", ec))
    return "PX4 " + release + " SITL not found in " + d.string() +
           " (set COFLOW_PX4_SITL to a folder as ../shared/px4-sitl/README.md describes)";
  if (!fs::exists(d / "agent" / "MicroXRCEAgent", ec))
    return "MicroXRCEAgent not found in " + (d / "agent").string() + " (set COFLOW_PX4_SITL)";
  return "";
}

std::string enter_private_network() {
  if (::unshare(CLONE_NEWNET) != 0)
    return std::string("no network namespace of the test's own (unshare: ") + std::strerror(errno) +
           ")";
  // From here on only this new namespace is touched.
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) return std::string("socket: ") + std::strerror(errno);
  std::string error;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  if (::ioctl(s, SIOCGIFFLAGS, &ifr) != 0) {
    error = std::string("lo flags: ") + std::strerror(errno);
  } else {
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP | IFF_MULTICAST);  // NOLINT
    if (::ioctl(s, SIOCSIFFLAGS, &ifr) != 0) error = std::string("lo up: ") + std::strerror(errno);
  }
  if (error.empty()) {
    rtentry rt{};
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_addr.s_addr = htonl(0xE0000000U);  // 224.0.0.0/4
    sockaddr_in mask{};
    mask.sin_family = AF_INET;
    mask.sin_addr.s_addr = htonl(0xF0000000U);
    std::memcpy(&rt.rt_dst, &dst, sizeof dst);
    std::memcpy(&rt.rt_genmask, &mask, sizeof mask);
    rt.rt_flags = RTF_UP;
    char dev[] = "lo";
    rt.rt_dev = dev;
    if (::ioctl(s, SIOCADDRT, &rt) != 0 && errno != EEXIST)
      error = std::string("multicast route on lo: ") + std::strerror(errno);
  }
  ::close(s);
  return error;
}

void SitlProcess::start(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                        const std::string& cwd, const std::string& log_path,
                        const std::string& private_tmp, std::string keep_path) {
  // Everything the child needs is built before fork(): it may only make system calls then.
  std::vector<std::string> env_all;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    bool replaced = false;  // ours replace the inherited ones of the same name
    for (const std::string& mine : env)
      replaced =
          replaced || entry.compare(0, entry.find('=') + 1, mine, 0, mine.find('=') + 1) == 0;
    if (!replaced) env_all.push_back(entry);
  }
  env_all.insert(env_all.end(), env.begin(), env.end());
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> envp;
  for (const std::string& e : env_all) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (log < 0 || devnull < 0) throw std::runtime_error("cannot open " + log_path);
  // A folder of the test's own under /tmp (keep_path) must stay reachable under the private
  // /tmp: it is bound at its own name inside private_tmp.
  std::string keep;
  std::string keep_at;
  if (!private_tmp.empty() && !keep_path.empty()) {
    const fs::path rel = fs::path(keep_path).lexically_relative("/tmp");
    if (!rel.empty() && *rel.begin() != "..") {
      keep = keep_path;
      keep_at = (fs::path(private_tmp) / rel).string();
      fs::create_directories(keep_at);
    } else {
      keep_path.clear();  // not under /tmp: nothing hides it
    }
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    ::dup2(devnull, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    // Only system calls from here on; a failure leaves one line in the log.
    const auto fail = [](const char* what) {
      const char* e = std::strerror(errno);  // a static table's string on glibc
      (void)!::write(2, what, std::strlen(what));
      (void)!::write(2, e, std::strlen(e));
      (void)!::write(2, "\n", 1);
      ::_exit(125);
    };
    if (!private_tmp.empty()) {
      if (::unshare(CLONE_NEWNS) != 0) fail("private /tmp: unshare: ");
      if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
        fail("private /tmp: mount private: ");
      // The test's folder stays where it was when it lies in /tmp: bound into the private
      // one at its own name first, that bind carried along onto /tmp.
      if (!keep_path.empty() &&
          ::mount(keep.c_str(), keep_at.c_str(), nullptr, MS_BIND, nullptr) != 0)
        fail("private /tmp: keep the test's folder: ");
      if (::mount(private_tmp.c_str(), "/tmp", nullptr, MS_BIND | MS_REC, nullptr) != 0)
        fail("private /tmp: bind: ");
    }
    if (::chdir(cwd.c_str()) != 0) fail("chdir: ");
    ::execve(args[0], args.data(), envp.data());
    fail("execve: ");
  }
  ::close(log);
  ::close(devnull);
  ::setpgid(pid, pid);  // both sides, so that kill_group never races the child's setpgid
  pid_ = pid;
}

void SitlProcess::kill_group() {
  if (pid_ <= 0) return;
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

bool SitlProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    ::kill(-pid_, SIGKILL);  // what it left in its group
    pid_ = -1;
    return false;
  }
  return true;
}

Px4Sitl::Px4Sitl(const std::string& release, int domain_id, const std::vector<Px4Param>& params)
    : release_(release),
      dir_((fs::temp_directory_path() /
            ("coflow_px4_sitl_" + std::to_string(::getpid()) + "_" + release))
               .string()) {
  const fs::path s = sitl_dir();
  const fs::path d = dir_;
  fs::remove_all(d);
  mirror_with_links(s / release / "bin", d / "bin");
  mirror_with_links(s / "agent", d / "agent");
  fs::create_directories(d / "rootfs");
  fs::create_directories(d / "tmp");
  fs::create_directories(d / "params");
  std::vector<std::string> env = {"PX4_SIM_MODEL=sihsim_quadx", "PX4_SIMULATOR=sihsim",
                                  "ROS_DOMAIN_ID=" + std::to_string(domain_id)};
  {
    std::ofstream rc(d / "params" / "px4-rc.params");
    rc << "#!/bin/sh\n# the test's parameters (1.14, 1.15: rcS sources px4-rc.params from PATH)\n";
    for (const Px4Param& p : params) {
      rc << "param set " << p.name << ' ' << p.value << '\n';
      env.push_back("PX4_PARAM_" + p.name + "=" + p.value);  // 1.16
    }
  }
  const char* path = std::getenv("PATH");
  env.push_back("PATH=" + (d / "params").string() + ":" +
                (path != nullptr ? path : "/usr/bin:/bin"));
  start_agent();
  // PX4 writes its parameters, logs and dataman into its working folder.
  px4_.start({(d / "bin" / "px4").string(), "-d", (s / release / "etc").string()}, env,
             (d / "rootfs").string(), (d / "px4.log").string(), (d / "tmp").string(), d.string());
}

void Px4Sitl::start_agent() {
  const fs::path d = dir_;
  kill_agent();
  agent_.start({(d / "agent" / "MicroXRCEAgent").string(), "udp4", "-p", "8888"},
               {"LD_LIBRARY_PATH=" + (d / "agent").string()}, d.string(),
               (d / "agent.log").string(), "");
}

Px4Sitl::~Px4Sitl() {
  px4_.kill_group();
  kill_agent();
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string Px4Sitl::log_tail(std::size_t lines) const {
  return "--- PX4 " + release_ + " log (tail) ---\n" + tail_of(fs::path(dir_) / "px4.log", lines) +
         "--- Agent log (tail) ---\n" + tail_of(fs::path(dir_) / "agent.log", lines / 4);
}

bool Px4Sitl::px4_log_has(const std::string& needle) const {
  std::ifstream in(fs::path(dir_) / "px4.log");
  std::string line;
  while (std::getline(in, line))
    if (line.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace coflow::testing::px4sitl
