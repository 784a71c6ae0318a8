#pragma once
// RFC 6455 WebSocket, the server's side (pure: no sockets): the opening handshake and
// frames. The page sends only small unfragmented text frames; anything else is refused.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "coflow/view/http.hpp"

namespace coflow::view {

enum class Opcode : std::uint8_t {
  kContinuation = 0x0,
  kText = 0x1,
  kBinary = 0x2,
  kClose = 0x8,
  kPing = 0x9,
  kPong = 0xA,
};

// base64(SHA-1(key + RFC 6455's GUID)): the Sec-WebSocket-Accept value.
std::string websocket_accept(std::string_view client_key);

// "" when the request is a valid RFC 6455 upgrade (GET, Upgrade: websocket, Connection:
// upgrade, version 13, a key of 16 bytes in base64), else why not (one line).
std::string upgrade_problem(const HttpRequest& request);

// The 101 response to a valid upgrade, with the subprotocol chosen when not empty.
std::string upgrade_response(const HttpRequest& request, std::string_view subprotocol = {});

// One unmasked final frame (a server's).
std::string encode_frame(Opcode opcode, std::string_view payload);

struct Frame {
  Opcode opcode{Opcode::kText};
  std::string payload;  // unmasked
};

struct FrameParse {
  ParseStatus status{ParseStatus::kIncomplete};
  std::size_t consumed{0};
  std::string error;
  Frame frame;
};

// One client frame from the start of `buffer`. kBad: unmasked, reserved bits, unknown
// opcode, fragmented, a control frame over 125 bytes, or a payload over `max_payload`
// (judged from the header, before any of it is buffered).
FrameParse decode_client_frame(std::string_view buffer, std::size_t max_payload);

}  // namespace coflow::view
