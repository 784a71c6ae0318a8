#include "coflow/view/foxglove.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace coflow::view::foxglove {

namespace {

// A JSON number that is a uint32; false for anything else.
bool u32(const nlohmann::json& j, std::uint32_t& out) {
  if (!j.is_number_integer() || j.get<std::int64_t>() < 0 ||
      j.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max())
    return false;
  out = static_cast<std::uint32_t>(j.get<std::uint64_t>());
  return true;
}

}  // namespace

bool requested(const HttpRequest& request) {
  const std::string* p = request.header("sec-websocket-protocol");
  if (p == nullptr) return false;
  std::size_t start = 0;
  while (start <= p->size()) {
    auto comma = p->find(',', start);
    if (comma == std::string::npos) comma = p->size();
    std::string_view item(p->data() + start, comma - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == kSubprotocol) return true;
    start = comma + 1;
  }
  return false;
}

std::string server_info() {
  return nlohmann::json{{"op", "serverInfo"},
                        {"name", "coflow view"},
                        {"capabilities", nlohmann::json::array()},
                        {"supportedEncodings", nlohmann::json::array()},
                        {"metadata", nlohmann::json::object()}}
      .dump();
}

std::string advertise() {
  // A schema that names the fields Foxglove's plots pick most (docs/view.md has them all).
  const nlohmann::json schema = {{"type", "object"},
                                 {"properties",
                                  {{"sim_time_s", {{"type", "number"}}},
                                   {"internal_force_n", {{"type", "number"}}},
                                   {"rotor_margin", {{"type", "number"}}},
                                   {"agents", {{"type", "array"}}},
                                   {"payload", {{"type", "array"}}},
                                   {"planner", {{"type", "object"}}},
                                   {"obstacles", {{"type", "array"}}}}}};
  return nlohmann::json{{"op", "advertise"},
                        {"channels",
                         {{{"id", kViewChannel},
                           {"topic", "/coflow/view"},
                           {"encoding", "json"},
                           {"schemaName", "coflow.view.State"},
                           {"schema", schema.dump()},
                           {"schemaEncoding", "jsonschema"}}}}}
      .dump();
}

std::optional<ClientOp> parse_client_op(std::string_view text, std::string& why) {
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    why = "not a Foxglove op";
    return std::nullopt;
  }
  const auto& op = j["op"].get_ref<const std::string&>();
  ClientOp out;
  if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
    for (const auto& s : j["subscriptions"]) {
      std::uint32_t id = 0;
      std::uint32_t channel = 0;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !u32(s["id"], id) ||
          !u32(s["channelId"], channel)) {
        why = "bad subscription";
        return std::nullopt;
      }
      out.subscribe.emplace_back(id, channel);
    }
    return out;
  }
  if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
    for (const auto& s : j["subscriptionIds"]) {
      std::uint32_t id = 0;
      if (!u32(s, id)) {
        why = "bad subscription id";
        return std::nullopt;
      }
      out.unsubscribe.push_back(id);
    }
    return out;
  }
  why = "op not offered";
  return std::nullopt;
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t time_ns,
                         std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back('\x01');
  for (unsigned shift = 0; shift < 32; shift += 8)
    out.push_back(static_cast<char>((subscription_id >> shift) & 0xFFU));
  for (unsigned shift = 0; shift < 64; shift += 8)
    out.push_back(static_cast<char>((time_ns >> shift) & 0xFFU));
  out.append(payload);
  return out;
}

}  // namespace coflow::view::foxglove
