#pragma once
// The Foxglove WebSocket protocol (foxglove.websocket.v1), the server's side of the little
// `coflow view` offers (pure): one JSON channel, /coflow/view, carrying the page's frame, so
// that Foxglove can plot it. Read only: a Foxglove client cannot send missions.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coflow/view/http.hpp"

namespace coflow::view::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint32_t kViewChannel = 1;  // /coflow/view

// Whether the upgrade asks for the Foxglove subprotocol (Sec-WebSocket-Protocol).
bool requested(const HttpRequest& request);

// The server's first two text messages: serverInfo, then the channel's advertisement.
std::string server_info();
std::string advertise();

// A client's text message: the subscriptions it adds and removes. nullopt (and why) when
// it is not one the server takes (ops it does not offer are refused the same way).
struct ClientOp {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscribe;  // (subscription id, channel)
  std::vector<std::uint32_t> unsubscribe;                          // subscription ids
};
std::optional<ClientOp> parse_client_op(std::string_view text, std::string& why);

// A binary Message Data payload: opcode 1, subscription id, timestamp [ns], the message.
std::string message_data(std::uint32_t subscription_id, std::uint64_t time_ns,
                         std::string_view payload);

}  // namespace coflow::view::foxglove
