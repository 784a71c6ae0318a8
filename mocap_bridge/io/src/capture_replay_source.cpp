#include "coflow/mocap/capture_replay_source.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace coflow::mocap {

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return bytes;
}

CaptureReplaySource::CaptureReplaySource(CaptureReplayConfig config) : config_(std::move(config)) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(config_.path);
  capture_error_ = parse_capture(bytes.data(), bytes.size(), datagrams_, capture_stats_);
  if (capture_error_ == CaptureError::kNotACapture) {
    throw std::runtime_error(config_.path + ": " + to_string(capture_error_));
  }
}

SourceStatus CaptureReplaySource::next_frame(std::chrono::milliseconds, MocapFrame& out) {
  while (next_ < datagrams_.size()) {
    const UdpDatagram& d = datagrams_[next_++];
    const auto& ports = config_.ports;
    if (!ports.empty() && std::find(ports.begin(), ports.end(), d.src_port) == ports.end() &&
        std::find(ports.begin(), ports.end(), d.dst_port) == ports.end()) {
      continue;
    }
    ++counters_.packets;
    if (decoder_.decode(d.payload.data(), d.payload.size()) != ParseError::kOk) {
      ++counters_.rejected;
      continue;
    }
    if (decoder_.message() != MessageId::kFrameOfData) continue;
    // No echo round trips in a replay: exposure = capture time - system latency.
    to_mocap_frame(decoder_.frame(), decoder_.clock_frequency_hz(), d.timestamp_ns, nullptr, out);
    ++counters_.frames;
    return SourceStatus::kFrame;
  }
  return SourceStatus::kEndOfStream;
}

std::string CaptureReplaySource::describe() const {
  return "capture replay " + config_.path + " (" + std::to_string(datagrams_.size()) +
         " UDP datagrams)";
}

}  // namespace coflow::mocap
