#pragma once
// NatNet encoder: what a Motive server sends (frames of rigid bodies, server info, model
// definitions, echo responses) and what a client sends (connect, requests), so that the
// simulator can stand in for Motive on loopback. Writes into a caller-owned buffer and
// returns the number of bytes written, or 0 when the packet does not fit (in `capacity`
// or in NatNet's u16 payload length). No allocation.

#include <cstddef>
#include <cstdint>

#include "coflow/mocap/natnet_model.hpp"
#include "coflow/mocap/natnet_types.hpp"

namespace coflow::mocap {

inline constexpr std::size_t kMaxNatNetPacketBytes = 4 + 65535;

// Frame of data: rigid bodies and labeled markers of `f` (other sections empty), timecode,
// timestamps and params, in the layout of `version` (3.x, 4.0 or 4.1+).
std::size_t encode_frame(const NatNetFrame& f, NatNetVersion version, std::uint8_t* buf,
                         std::size_t capacity);
std::size_t encode_server_info(const NatNetServerInfo& info, std::uint8_t* buf,
                               std::size_t capacity);
// Connect (0) and discovery (14) carry a sender block.
std::size_t encode_sender(MessageId id, const NatNetSender& sender, std::uint8_t* buf,
                          std::size_t capacity);
// Marker sets and rigid bodies of `defs`.
std::size_t encode_model_definitions(const NatNetModelDefinitions& defs, NatNetVersion version,
                                     std::uint8_t* buf, std::size_t capacity);
std::size_t encode_echo_request(std::uint64_t stamp, std::uint8_t* buf, std::size_t capacity);
std::size_t encode_echo_response(std::uint64_t request_stamp, std::uint64_t server_ticks,
                                 std::uint8_t* buf, std::size_t capacity);
// Messages without payload: request model definitions (4), keep alive (10), ...
std::size_t encode_empty(MessageId id, std::uint8_t* buf, std::size_t capacity);

// A sender block named `name` with the given versions.
NatNetSender make_sender(const char* name, std::uint8_t app_major, std::uint8_t app_minor,
                         NatNetVersion natnet);

}  // namespace coflow::mocap
