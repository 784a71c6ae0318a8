#pragma once
// Rigid-body id (Motive) -> agent id (coflow), set from config. Unknown ids are not an
// error: the pipeline ignores and counts them, and the node warns at a limited rate
// (WarnRateLimiter).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

namespace coflow::mocap {

class RigidBodyMap {
 public:
  struct Entry {
    std::int32_t body_id = 0;   // Motive rigid-body id (streaming id)
    std::int32_t agent_id = 0;  // coflow agent id
  };

  // Every streamed body passes with agent id = body id (tools such as `mocap decode`).
  static RigidBodyMap passthrough() {
    RigidBodyMap m;
    m.passthrough_ = true;
    return m;
  }

  RigidBodyMap() = default;
  // Throws std::invalid_argument on a duplicate body id or agent id (config time only).
  explicit RigidBodyMap(std::vector<Entry> entries);

  std::optional<std::int32_t> agent_for(std::int32_t body_id) const {
    if (passthrough_) return body_id;
    for (const Entry& e : entries_) {
      if (e.body_id == body_id) return e.agent_id;
    }
    return std::nullopt;
  }
  std::size_t size() const { return entries_.size(); }
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
  bool passthrough_ = false;
};

// Allows one message per `period_ns` and counts what it held back.
class WarnRateLimiter {
 public:
  explicit WarnRateLimiter(std::int64_t period_ns) : period_ns_(period_ns) {}
  bool allow(std::int64_t now_ns) {
    if (!armed_ || now_ns - last_ns_ >= period_ns_) {
      armed_ = true;
      last_ns_ = now_ns;
      return true;
    }
    ++suppressed_;
    return false;
  }
  std::uint64_t suppressed() const { return suppressed_; }

 private:
  std::int64_t period_ns_;
  std::int64_t last_ns_ = 0;
  bool armed_ = false;
  std::uint64_t suppressed_ = 0;
};

}  // namespace coflow::mocap
