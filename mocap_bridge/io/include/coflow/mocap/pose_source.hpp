#pragma once
// One interface for every source of motion-capture poses: a live NatNet stream, a
// pcap/pcapng capture, a CSV file. The bridge process reads frames from a PoseSource and
// converts them with the core's PosePipeline, so it cannot tell the sources apart.

#include <chrono>
#include <cstdint>
#include <string>

#include "coflow/mocap/mocap_frame.hpp"

namespace coflow::mocap {

enum class SourceStatus {
  kFrame,        // `out` holds a new frame
  kTimeout,      // nothing within the timeout (live sources only)
  kEndOfStream,  // replay finished
  kError,        // unrecoverable (see describe() / counters())
};

struct SourceCounters {
  std::uint64_t frames = 0;    // frames delivered
  std::uint64_t packets = 0;   // datagrams / rows read
  std::uint64_t rejected = 0;  // malformed input dropped (counted, never thrown)
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  PoseSource() = default;
  PoseSource(const PoseSource&) = delete;
  PoseSource& operator=(const PoseSource&) = delete;

  // Waits at most `timeout` for the next frame. Replay sources never wait: they return
  // frames as fast as they are asked for; pacing belongs to the caller's clock.
  virtual SourceStatus next_frame(std::chrono::milliseconds timeout, MocapFrame& out) = 0;
  virtual SourceCounters counters() const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace coflow::mocap
