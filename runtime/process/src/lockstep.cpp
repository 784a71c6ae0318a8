#include "coflow/runtime/lockstep.hpp"

#include <algorithm>

namespace coflow::runtime {

LockstepBarrier::LockstepBarrier(std::vector<std::uint32_t> expected_ids)
    : ids_(std::move(expected_ids)), arrived_(ids_.size(), false), remaining_(ids_.size()) {}

void LockstepBarrier::begin(std::uint64_t step) {
  step_ = step;
  std::fill(arrived_.begin(), arrived_.end(), false);
  remaining_ = ids_.size();
}

Arrival LockstepBarrier::arrive(std::uint32_t id, std::uint64_t step) {
  const auto it = std::find(ids_.begin(), ids_.end(), id);
  if (it == ids_.end()) {
    ++unknown_;
    return Arrival::kUnknownId;
  }
  if (step < step_) {
    ++stale_;
    return Arrival::kStale;
  }
  if (step > step_) return Arrival::kFuture;
  const auto idx = static_cast<std::size_t>(it - ids_.begin());
  if (arrived_[idx]) return Arrival::kDuplicate;
  arrived_[idx] = true;
  --remaining_;
  return Arrival::kAccepted;
}

std::vector<std::uint32_t> LockstepBarrier::missing() const {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (!arrived_[i]) out.push_back(ids_[i]);
  }
  return out;
}

}  // namespace coflow::runtime
