#pragma once
// Exposure timestamps and latency from Motive's own clocks. NatNet 3+ frames carry three
// stamps of Motive's high-resolution clock (ticks; frequency from NAT_SERVERINFO):
// mid-exposure of the cameras, reception of the camera data, transmission of the frame.
// Software latency = transmit - camera data received; system latency = transmit -
// mid-exposure (what OptiTrack's SampleClient prints). To place the exposure on the
// receiver's clock, ClockSync estimates the offset between the clocks from NatNet echo
// round trips (request stamped by the client, response carrying Motive's clock).

#include <array>
#include <cstdint>

#include "coflow/mocap/natnet_types.hpp"

namespace coflow::mocap {

struct FrameLatency {
  bool valid = false;             // false without clock frequency or with disordered stamps
  double software_latency_s = 0;  // [s] camera data received -> transmit
  double system_latency_s = 0;    // [s] mid-exposure -> transmit
};

// Stamps further apart than this are treated as corrupt rather than as latency.
inline constexpr double kMaxPlausibleLatencyS = 1.0;

FrameLatency frame_latency(const NatNetFrame& frame, std::uint64_t clock_frequency_hz);

// Ticks -> ns without overflow for any u64 tick count (frequency below ~1.8e10 Hz).
std::int64_t ticks_to_ns(std::uint64_t ticks, std::uint64_t clock_frequency_hz);

class ClockSync {
 public:
  static constexpr std::size_t kWindow = 16;  // round trips remembered

  // One echo round trip: `sent_ns` / `received_ns` on the local clock, `server_ticks` the
  // Motive clock when the request arrived there. Round trips with received < sent are
  // ignored.
  void add_round_trip(std::int64_t sent_ns, std::int64_t received_ns, std::uint64_t server_ticks,
                      std::uint64_t clock_frequency_hz);

  bool synced() const { return count_ > 0; }
  // [ns] local = server + offset, from the round trip with the smallest delay in the
  // window (the least queuing, so the best midpoint estimate).
  std::int64_t offset_ns() const;
  std::int64_t best_round_trip_ns() const;
  std::int64_t to_local_ns(std::uint64_t server_ticks, std::uint64_t clock_frequency_hz) const {
    return ticks_to_ns(server_ticks, clock_frequency_hz) + offset_ns();
  }

 private:
  struct Sample {
    std::int64_t round_trip_ns = 0;
    std::int64_t offset_ns = 0;
  };
  std::array<Sample, kWindow> samples_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace coflow::mocap
