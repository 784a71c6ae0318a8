#include "coflow/mocap/timing.hpp"

namespace coflow::mocap {

FrameLatency frame_latency(const NatNetFrame& f, std::uint64_t hz) {
  FrameLatency out;
  if (hz == 0 || f.transmit_ticks < f.mid_exposure_ticks ||
      f.transmit_ticks < f.camera_data_received_ticks ||
      f.camera_data_received_ticks < f.mid_exposure_ticks) {
    return out;
  }
  const double freq = static_cast<double>(hz);
  out.system_latency_s = static_cast<double>(f.transmit_ticks - f.mid_exposure_ticks) / freq;
  out.software_latency_s =
      static_cast<double>(f.transmit_ticks - f.camera_data_received_ticks) / freq;
  out.valid = out.system_latency_s <= kMaxPlausibleLatencyS;
  return out;
}

std::int64_t ticks_to_ns(std::uint64_t ticks, std::uint64_t hz) {
  if (hz == 0) return 0;
  const std::uint64_t whole_s = ticks / hz;
  const std::uint64_t rem = ticks % hz;  // < hz, so rem * 1e9 fits for hz < 1.8e10
  return static_cast<std::int64_t>(whole_s * 1000000000ull + rem * 1000000000ull / hz);
}

void ClockSync::add_round_trip(std::int64_t sent_ns, std::int64_t received_ns,
                               std::uint64_t server_ticks, std::uint64_t hz) {
  if (received_ns < sent_ns || hz == 0) return;
  Sample s;
  s.round_trip_ns = received_ns - sent_ns;
  const std::int64_t midpoint_ns = sent_ns + s.round_trip_ns / 2;
  s.offset_ns = midpoint_ns - ticks_to_ns(server_ticks, hz);
  samples_[next_] = s;
  next_ = (next_ + 1) % kWindow;
  if (count_ < kWindow) ++count_;
}

std::int64_t ClockSync::offset_ns() const {
  if (count_ == 0) return 0;
  std::size_t best = 0;
  for (std::size_t i = 1; i < count_; ++i) {
    if (samples_[i].round_trip_ns < samples_[best].round_trip_ns) best = i;
  }
  return samples_[best].offset_ns;
}

std::int64_t ClockSync::best_round_trip_ns() const {
  if (count_ == 0) return 0;
  std::int64_t best = samples_[0].round_trip_ns;
  for (std::size_t i = 1; i < count_; ++i) {
    if (samples_[i].round_trip_ns < best) best = samples_[i].round_trip_ns;
  }
  return best;
}

}  // namespace coflow::mocap
