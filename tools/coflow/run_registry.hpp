#pragma once
// Where the runs flying on this host are written down, so that the tools find one by name
// (or the only one) instead of guessing its DDS domain: one JSON file per live run in
// $XDG_RUNTIME_DIR/coflow/runs (else /tmp/coflow-<uid>/runs), held by a lock that its
// `coflow run` keeps for as long as it lives. An entry whose lock nobody holds is stale
// (its run was killed) and is ignored and removed.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace coflow::tools {

struct RunRecord {
  std::string name;  // [A-Za-z0-9_.-], at most 64 characters
  int domain_id{0};
  std::string partition;  // the run's own DDS partition
  std::string topic_prefix;
  std::string out_dir;
  std::string scenario;
  std::string clock;
  pid_t pid{0};  // of its coflow run
};

// "" when `name` can name a run, else why not.
std::string check_run_name(const std::string& name);

// Registers a run for the life of this object. Throws std::runtime_error (one line) when a
// live run holds the name already.
class RunRegistration {
 public:
  explicit RunRegistration(const RunRecord& r);
  ~RunRegistration();
  RunRegistration(const RunRegistration&) = delete;
  RunRegistration& operator=(const RunRegistration&) = delete;

 private:
  std::string json_path_, lock_path_;
  int lock_fd_{-1};
};

// The live runs, by name.
std::vector<RunRecord> live_runs();
std::optional<RunRecord> find_run(const std::string& name);

}  // namespace coflow::tools
