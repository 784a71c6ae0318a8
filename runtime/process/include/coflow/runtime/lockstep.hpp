#pragma once
// The simulator's side of lockstep: tick k is complete when every expected participant
// has answered for k. Pure bookkeeping; the process supplies the ids and the waiting.

#include <cstdint>
#include <vector>

namespace coflow::runtime {

enum class Arrival { kAccepted, kDuplicate, kStale, kFuture, kUnknownId };

class LockstepBarrier {
 public:
  explicit LockstepBarrier(std::vector<std::uint32_t> expected_ids);

  void begin(std::uint64_t step);
  Arrival arrive(std::uint32_t id, std::uint64_t step);
  bool complete() const { return remaining_ == 0; }
  std::uint64_t step() const { return step_; }
  // Ids that have not answered the current step (for the fault message).
  std::vector<std::uint32_t> missing() const;

  std::uint64_t stale() const { return stale_; }
  std::uint64_t unknown() const { return unknown_; }

 private:
  std::vector<std::uint32_t> ids_;
  std::vector<bool> arrived_;
  std::size_t remaining_{0};
  std::uint64_t step_{0};
  std::uint64_t stale_{0};
  std::uint64_t unknown_{0};
};

}  // namespace coflow::runtime
