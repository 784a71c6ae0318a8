#include "run_registry.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>

namespace coflow::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path registry_dir() {
  const char* xdg = std::getenv("XDG_RUNTIME_DIR");
  const fs::path base = xdg != nullptr && *xdg != '\0'
                            ? fs::path(xdg) / "coflow"
                            : fs::path("/tmp") / ("coflow-" + std::to_string(getuid()));
  return base / "runs";
}

// True when a live process holds `lock_path` (its run is flying).
bool held(const fs::path& lock_path) {
  const int fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return busy;
}

RunRecord from_json(const json& j) {
  RunRecord r;
  r.name = j.value("name", "");
  r.domain_id = j.value("domain_id", 0);
  r.partition = j.value("partition", "");
  r.topic_prefix = j.value("topic_prefix", "");
  r.out_dir = j.value("out_dir", "");
  r.scenario = j.value("scenario", "");
  r.clock = j.value("clock", "");
  r.pid = j.value("pid", 0);
  return r;
}

}  // namespace

std::string check_run_name(const std::string& name) {
  static const std::regex kName(R"([A-Za-z0-9_.-]{1,64})");
  if (!std::regex_match(name, kName) || name == "." || name == "..") {
    return "a run name is 1 to 64 letters, digits, '_', '.' or '-'";
  }
  return {};
}

RunRegistration::RunRegistration(const RunRecord& r) {
  const fs::path dir = registry_dir();
  std::error_code ec;
  fs::create_directories(dir, ec);
  fs::permissions(dir.parent_path(), fs::perms::owner_all, ec);
  lock_path_ = (dir / (r.name + ".lock")).string();
  json_path_ = (dir / (r.name + ".json")).string();
  lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd_ < 0) throw std::runtime_error(lock_path_ + ": cannot be made");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    const auto other = find_run(r.name);
    throw std::runtime_error("a run named " + r.name + " is flying already" +
                             (other ? " (pid " + std::to_string(other->pid) + ")" : std::string()) +
                             "; choose another --name");
  }
  const json j = {{"name", r.name},           {"domain_id", r.domain_id},
                  {"partition", r.partition}, {"topic_prefix", r.topic_prefix},
                  {"out_dir", r.out_dir},     {"scenario", r.scenario},
                  {"clock", r.clock},         {"pid", r.pid}};
  const std::string tmp = json_path_ + ".tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  fs::rename(tmp, json_path_, ec);
}

RunRegistration::~RunRegistration() {
  std::error_code ec;
  fs::remove(json_path_, ec);
  if (lock_fd_ >= 0) {
    fs::remove(lock_path_, ec);
    ::close(lock_fd_);
  }
}

std::vector<RunRecord> live_runs() {
  std::vector<RunRecord> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(registry_dir(), ec)) {
    if (e.path().extension() != ".json") continue;
    fs::path lock = e.path();
    lock.replace_extension(".lock");
    if (!held(lock)) {
      fs::remove(e.path(), ec);  // its run was killed: nobody holds the lock
      continue;
    }
    std::ifstream in(e.path());
    const json j = json::parse(in, nullptr, false);
    if (j.is_object()) out.push_back(from_json(j));
  }
  std::sort(out.begin(), out.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.name < b.name; });
  return out;
}

std::optional<RunRecord> find_run(const std::string& name) {
  for (const RunRecord& r : live_runs()) {
    if (r.name == name) return r;
  }
  return std::nullopt;
}

}  // namespace coflow::tools
