#pragma once
// NatNet 3.x / 4.x packet decoder. Pure: bytes in, plain structs out, no I/O.
// Every read is bounds-checked (ByteReader); a malformed, truncated or hostile packet
// is rejected with a ParseError and counted, never read past its end.

#include <array>
#include <cstddef>
#include <cstdint>

#include "coflow/mocap/natnet_model.hpp"
#include "coflow/mocap/natnet_types.hpp"

namespace coflow::mocap {

struct NatNetHeader {
  std::uint16_t message_id = 0;
  std::uint16_t payload_bytes = 0;
};

// Header of a datagram: the payload starts at data + 4 and is header.payload_bytes long
// (bytes after it, e.g. link-layer padding, are ignored).
ParseError parse_header(const std::uint8_t* data, std::size_t size, NatNetHeader& out);

// Payload decoders (payload = the bytes after the 4-byte header). `strict` also demands
// that the payload ends exactly where the frame ends and that every NatNet 4.1 section
// byte count matches its content (used to detect the version of a stream with no server
// info); non-strict trusts a larger section byte count (forward compatible).
ParseError parse_frame(const std::uint8_t* payload, std::size_t size, NatNetVersion version,
                       NatNetFrame& out, bool strict = false);
ParseError parse_sender(const std::uint8_t* payload, std::size_t size, NatNetSender& out);
ParseError parse_server_info(const std::uint8_t* payload, std::size_t size, NatNetServerInfo& out);
ParseError parse_model_definitions(const std::uint8_t* payload, std::size_t size,
                                   NatNetVersion version, NatNetModelDefinitions& out);
ParseError parse_echo(const std::uint8_t* payload, std::size_t size, bool is_response,
                      NatNetEcho& out);

struct DecodeStats {
  std::uint64_t packets = 0;   // datagrams offered
  std::uint64_t frames = 0;    // frames decoded
  std::uint64_t rejected = 0;  // datagrams rejected (any error)
  std::array<std::uint64_t, static_cast<std::size_t>(ParseError::kCount_)> by_error{};
  std::uint64_t errors(ParseError e) const { return by_error[static_cast<std::size_t>(e)]; }
};

// Stateful decoder for one stream: remembers the server's NatNet version and clock
// frequency from NAT_SERVERINFO. Until a server info arrives (or set_version() is called)
// the version of each frame is detected from its layout (4.1+ vs 3.x/4.0).
class NatNetDecoder {
 public:
  NatNetDecoder() = default;

  // Decodes one datagram; on kOk, message() says which accessor holds the result.
  ParseError decode(const std::uint8_t* data, std::size_t size);

  MessageId message() const { return message_; }
  const NatNetFrame& frame() const { return frame_; }
  const NatNetServerInfo& server_info() const { return server_info_; }
  const NatNetModelDefinitions& model_definitions() const { return model_; }
  const NatNetEcho& echo() const { return echo_; }
  const NatNetSender& sender() const { return sender_; }  // connect / discovery

  bool has_server_info() const { return has_server_info_; }
  bool version_known() const { return version_known_; }
  NatNetVersion version() const { return version_; }
  void set_version(NatNetVersion v) {
    version_ = v;
    version_known_ = true;
  }
  // [ticks/s] 0 until known (server info, or set_clock_frequency()).
  std::uint64_t clock_frequency_hz() const { return clock_frequency_hz_; }
  void set_clock_frequency(std::uint64_t hz) { clock_frequency_hz_ = hz; }

  const DecodeStats& stats() const { return stats_; }

 private:
  ParseError count(ParseError e);

  MessageId message_ = MessageId::kFrameOfData;
  NatNetFrame frame_{};
  NatNetServerInfo server_info_{};
  NatNetModelDefinitions model_{};
  NatNetEcho echo_{};
  NatNetSender sender_{};
  bool has_server_info_ = false;
  bool version_known_ = false;
  NatNetVersion version_{};
  std::uint64_t clock_frequency_hz_ = 0;
  DecodeStats stats_{};
};

}  // namespace coflow::mocap
