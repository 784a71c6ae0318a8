#include "coflow/view/websocket.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <cctype>

namespace coflow::view {

namespace {

constexpr std::string_view kGuid = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11";  // RFC 6455 1.3
constexpr std::size_t kMaxControlPayload = 125;

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Whether a comma-separated header value holds `token` (case-insensitive).
bool has_token(const std::string* value, std::string_view token) {
  if (value == nullptr) return false;
  const std::string v = lower(*value);
  std::size_t start = 0;
  while (start <= v.size()) {
    auto comma = v.find(',', start);
    if (comma == std::string::npos) comma = v.size();
    std::string_view item(v.data() + start, comma - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == token) return true;
    start = comma + 1;
  }
  return false;
}

// 16 bytes in base64: 22 characters of the alphabet and "==".
bool is_key(const std::string* key) {
  if (key == nullptr || key->size() != 24 || key->compare(22, 2, "==") != 0) return false;
  return std::all_of(key->begin(), key->begin() + 22,
                     [](unsigned char c) { return std::isalnum(c) != 0 || c == '+' || c == '/'; });
}

FrameParse bad(std::string why) {
  FrameParse p;
  p.status = ParseStatus::kBad;
  p.error = std::move(why);
  return p;
}

}  // namespace

std::string websocket_accept(std::string_view client_key) {
  const std::string joined = std::string(client_key) + std::string(kGuid);
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int digest_len = 0;
  if (EVP_Digest(joined.data(), joined.size(), digest.data(), &digest_len, EVP_sha1(), nullptr) !=
      1)
    return {};
  std::array<unsigned char, 4 * ((EVP_MAX_MD_SIZE + 2) / 3) + 1> text{};
  const int n = EVP_EncodeBlock(text.data(), digest.data(), static_cast<int>(digest_len));
  return std::string(reinterpret_cast<const char*>(text.data()), static_cast<std::size_t>(n));
}

std::string upgrade_problem(const HttpRequest& request) {
  if (request.method != "GET") return "a WebSocket upgrade must be a GET";
  if (!has_token(request.header("upgrade"), "websocket")) return "no Upgrade: websocket";
  if (!has_token(request.header("connection"), "upgrade")) return "no Connection: upgrade";
  const std::string* version = request.header("sec-websocket-version");
  if (version == nullptr || *version != "13") return "Sec-WebSocket-Version is not 13";
  if (!is_key(request.header("sec-websocket-key"))) return "bad Sec-WebSocket-Key";
  return {};
}

std::string upgrade_response(const HttpRequest& request, std::string_view subprotocol) {
  const std::string* key = request.header("sec-websocket-key");
  std::string r =
      "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Accept: " +
      websocket_accept(key != nullptr ? *key : std::string()) + "\r\n";
  if (!subprotocol.empty()) r += "Sec-WebSocket-Protocol: " + std::string(subprotocol) + "\r\n";
  return r + "\r\n";
}

std::string encode_frame(Opcode opcode, std::string_view payload) {
  std::string out;
  out.reserve(payload.size() + 10);
  out.push_back(static_cast<char>(0x80U | static_cast<unsigned>(opcode)));
  const std::size_t n = payload.size();
  if (n < 126) {
    out.push_back(static_cast<char>(n));
  } else if (n <= 0xFFFF) {
    out.push_back(static_cast<char>(126));
    out.push_back(static_cast<char>((n >> 8U) & 0xFFU));
    out.push_back(static_cast<char>(n & 0xFFU));
  } else {
    out.push_back(static_cast<char>(127));
    for (int shift = 56; shift >= 0; shift -= 8)
      out.push_back(static_cast<char>(
          (static_cast<std::uint64_t>(n) >> static_cast<unsigned>(shift)) & 0xFFU));
  }
  out.append(payload);
  return out;
}

FrameParse decode_client_frame(std::string_view buffer, std::size_t max_payload) {
  if (buffer.size() < 2) return FrameParse{};
  const auto b0 = static_cast<unsigned char>(buffer[0]);
  const auto b1 = static_cast<unsigned char>(buffer[1]);
  const bool fin = (b0 & 0x80U) != 0;
  if ((b0 & 0x70U) != 0) return bad("reserved bits set (no extension was agreed)");
  const unsigned op = b0 & 0x0FU;
  const bool control = op >= 0x8U;
  if (op != 0x1U && op != 0x2U && op != 0x8U && op != 0x9U && op != 0xAU) {
    return bad(op == 0x0U ? "fragmented messages are not accepted" : "unknown opcode");
  }
  if (!fin)
    return bad(control ? "fragmented control frame" : "fragmented messages are not accepted");
  if ((b1 & 0x80U) == 0) return bad("client frame not masked");
  std::uint64_t length = b1 & 0x7FU;
  std::size_t at = 2;
  if (length == 126 || length == 127) {
    const std::size_t bytes = length == 126 ? 2 : 8;
    if (buffer.size() < at + bytes) return FrameParse{};
    length = 0;
    for (std::size_t i = 0; i < bytes; ++i)
      length = (length << 8U) | static_cast<unsigned char>(buffer[at + i]);
    at += bytes;
    if (bytes == 8 && (length >> 63U) != 0) return bad("payload length's top bit set");
  }
  if (control && length > kMaxControlPayload) return bad("control frame over 125 bytes");
  if (length > max_payload) return bad("frame over the size limit");
  if (buffer.size() < at + 4 + length) return FrameParse{};
  const std::string_view mask = buffer.substr(at, 4);
  at += 4;
  FrameParse p;
  p.status = ParseStatus::kOk;
  p.frame.opcode = static_cast<Opcode>(op);
  p.frame.payload.resize(static_cast<std::size_t>(length));
  for (std::size_t i = 0; i < length; ++i)
    p.frame.payload[i] = static_cast<char>(static_cast<unsigned char>(buffer[at + i]) ^
                                           static_cast<unsigned char>(mask[i % 4]));
  p.consumed = at + static_cast<std::size_t>(length);
  return p;
}

}  // namespace coflow::view
