#pragma once
// What a process knows of each of its peers: their samples of the last two ticks, kept by
// step parity. Two questions are asked of it, one per clock:
//   lockstep tick k uses each peer's sample of exactly k-1 (a faster peer's sample of k
//   must not stand in for it, or runs would differ with delivery order);
//   a wall-clock cycle uses each peer's newest sample, while it is fresh.
// Pure bookkeeping, fixed size, no allocation.

#include <array>
#include <cstddef>
#include <cstdint>

namespace coflow::runtime {

template <class T, std::size_t Capacity>
class PeerBuffer {
 public:
  enum class Put { kStored, kStale, kOutOfRange };

  // `peers`: how many indices are in use (0 .. peers-1), at most Capacity.
  explicit PeerBuffer(int peers) : peers_(peers < 0 ? 0 : (peers > kCap ? kCap : peers)) {
    for (auto& p : peer_) p = Peer{};
  }

  int peers() const { return peers_; }

  // A step this far below the peer's newest is no late delivery (a reordered sample is a few
  // ticks late) but a peer started again (restart: on-failure), counting from 0 anew: its
  // old samples are forgotten. Lockstep steps never go back.
  static constexpr std::int64_t kRestartSteps = 200;

  // Peer `index`'s sample of tick `step`, received at `heard_ns` (the run's clock). A
  // sample older than the one already held in its parity slot is stale: it is not kept
  // (it would replace a newer tick), but it still proves the peer alive.
  Put put(int index, std::uint64_t step, const T& value, std::int64_t heard_ns) {
    // (kCap too: GCC 12's -Warray-bounds does not see that peers_ <= kCap.)
    if (index < 0 || index >= peers_ || index >= kCap) return Put::kOutOfRange;
    Peer& p = peer_[static_cast<std::size_t>(index)];
    p.heard_ns = heard_ns;
    const auto s = static_cast<std::int64_t>(step);
    if (s + kRestartSteps < p.newest_step) {
      for (Slot& x : p.slot) x.step = -1;
      p.newest_step = -1;
      ++p.restarts;
    }
    Slot& slot = p.slot[step % 2];
    if (s < slot.step) return Put::kStale;
    slot.step = s;
    slot.value = value;
    if (s > p.newest_step) p.newest_step = s;
    return Put::kStored;
  }

  // The sample of exactly `step`, or nullptr.
  const T* at_step(int index, std::int64_t step) const {
    if (index < 0 || index >= peers_ || step < 0) return nullptr;
    const Slot& slot =
        peer_[static_cast<std::size_t>(index)].slot[static_cast<std::uint64_t>(step) % 2];
    return slot.step == step ? &slot.value : nullptr;
  }
  // The sample of the highest step received, or nullptr before the first.
  const T* newest(int index) const {
    if (index < 0 || index >= peers_) return nullptr;
    return at_step(index, peer_[static_cast<std::size_t>(index)].newest_step);
  }
  // The newest sample if the peer was heard within `max_age_ns` of `now_ns`, else nullptr.
  const T* newest_fresh(int index, std::int64_t now_ns, std::int64_t max_age_ns) const {
    const std::int64_t h = heard_ns(index);
    if (h < 0 || now_ns - h > max_age_ns) return nullptr;
    return newest(index);
  }
  std::int64_t newest_step(int index) const {
    return index < 0 || index >= peers_ ? -1 : peer_[static_cast<std::size_t>(index)].newest_step;
  }
  // How often the peer was seen starting again (kRestartSteps).
  int restarts(int index) const {
    return index < 0 || index >= peers_ ? 0 : peer_[static_cast<std::size_t>(index)].restarts;
  }
  // When the peer's last sample (of any step) was received; -1: never.
  std::int64_t heard_ns(int index) const {
    return index < 0 || index >= peers_ ? -1 : peer_[static_cast<std::size_t>(index)].heard_ns;
  }

 private:
  static constexpr int kCap = static_cast<int>(Capacity);
  struct Slot {
    std::int64_t step{-1};
    T value{};
  };
  struct Peer {
    std::array<Slot, 2> slot{};
    std::int64_t newest_step{-1};
    std::int64_t heard_ns{-1};
    int restarts{0};
  };
  int peers_;
  std::array<Peer, Capacity> peer_{};
};

}  // namespace coflow::runtime
