#pragma once
// PoseSource replaying a pcap/pcapng capture of NatNet traffic. Every UDP datagram to or
// from the NatNet ports is decoded in capture order (server info sets the version and
// clock frequency, as live); frames come out with receive time = capture time.

#include <cstdint>
#include <string>
#include <vector>

#include "coflow/mocap/capture_reader.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/pose_source.hpp"

namespace coflow::mocap {

struct CaptureReplayConfig {
  std::string path;
  // Datagrams whose source or destination port is one of these are decoded; an empty
  // list decodes every UDP datagram.
  std::vector<std::uint16_t> ports{1510, 1511};
};

class CaptureReplaySource final : public PoseSource {
 public:
  // Reads and parses the whole file; throws std::runtime_error when it cannot be read or
  // is not a capture (a truncated tail is tolerated and counted).
  explicit CaptureReplaySource(CaptureReplayConfig config);

  SourceStatus next_frame(std::chrono::milliseconds timeout, MocapFrame& out) override;
  SourceCounters counters() const override { return counters_; }
  std::string describe() const override;

  const NatNetDecoder& decoder() const { return decoder_; }
  const NatNetFrame& last_natnet_frame() const { return decoder_.frame(); }
  const CaptureStats& capture_stats() const { return capture_stats_; }
  CaptureError capture_error() const { return capture_error_; }

 private:
  CaptureReplayConfig config_;
  std::vector<UdpDatagram> datagrams_;
  std::size_t next_ = 0;
  NatNetDecoder decoder_;
  CaptureStats capture_stats_{};
  CaptureError capture_error_ = CaptureError::kOk;
  SourceCounters counters_{};
};

// Reads a whole file into memory; throws std::runtime_error naming the file.
std::vector<std::uint8_t> read_file_bytes(const std::string& path);

}  // namespace coflow::mocap
