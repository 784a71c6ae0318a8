#pragma once
// HTTP/1.1 requests as `coflow view` takes them (pure: no sockets). Anything the server
// does not need (bodies, chunked encoding, pipelining) is refused, not guessed at.
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coflow::view {

enum class ParseStatus { kIncomplete, kOk, kBad };

struct HttpLimits {
  std::size_t max_header_bytes{8192};  // request line and headers, with the blank line
  std::size_t max_headers{64};
};

struct HttpRequest {
  std::string method;
  std::string target;                                        // as sent: "/", "/ws", "/state.json"
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-case, values trimmed
  // The first header of that (lower-case) name, or nullptr.
  const std::string* header(std::string_view lower_name) const;
};

struct HttpParse {
  ParseStatus status{ParseStatus::kIncomplete};
  std::size_t consumed{0};  // bytes of the request (kOk)
  std::string error;        // one line (kBad)
  HttpRequest request;
};

// Parses one request from the start of `buffer`: kIncomplete until the blank line arrives
// (kBad once the limit is passed without it), kBad for anything malformed or with a body.
HttpParse parse_request(std::string_view buffer, const HttpLimits& limits = {});

// A whole response that closes the connection.
std::string http_response(int status, std::string_view reason, std::string_view content_type,
                          std::string_view body);

// Whether a Host header names this server in a way DNS rebinding cannot: "localhost", an
// IPv4 literal or a bracketed IPv6 literal (with or without a port), or one of `allowed`.
bool host_allowed(std::string_view host, const std::vector<std::string>& allowed);

// The browser's Origin may only be this server itself (http://<Host>): another site's
// page cannot press the buttons. No Origin (a non-browser client) is allowed.
bool origin_allowed(const HttpRequest& request);

}  // namespace coflow::view
