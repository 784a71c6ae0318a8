#include "coflow/view/http.hpp"

#include <algorithm>
#include <cctype>

namespace coflow::view {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// RFC 7230 token characters (method and header names).
bool is_token(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 ||
           std::string_view("!#$%&'*+-.^_`|~").find(static_cast<char>(c)) != std::string_view::npos;
  });
}

// Visible ASCII, spaces and tabs only: no control characters in a value.
bool is_field_value(std::string_view s) {
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return c == '\t' || (c >= 0x20 && c != 0x7f); });
}

HttpParse bad(std::string why) {
  HttpParse p;
  p.status = ParseStatus::kBad;
  p.error = std::move(why);
  return p;
}

bool parse_request_line(std::string_view line, HttpRequest& r, std::string& why) {
  const auto sp1 = line.find(' ');
  const auto sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos) {
    why = "bad request line";
    return false;
  }
  r.method = std::string(line.substr(0, sp1));
  r.target = std::string(line.substr(sp1 + 1, sp2 - sp1 - 1));
  const std::string_view version = line.substr(sp2 + 1);
  if (!is_token(r.method)) {
    why = "bad method";
    return false;
  }
  if (r.target.empty() || r.target.front() != '/' || !is_field_value(r.target) ||
      r.target.find_first_of(" \t") != std::string::npos) {
    why = "bad target";
    return false;
  }
  if (version != "HTTP/1.1" && version != "HTTP/1.0") {
    why = "not HTTP/1.x";
    return false;
  }
  return true;
}

}  // namespace

const std::string* HttpRequest::header(std::string_view lower_name) const {
  for (const auto& [name, value] : headers) {
    if (name == lower_name) return &value;
  }
  return nullptr;
}

HttpParse parse_request(std::string_view buffer, const HttpLimits& limits) {
  const auto end = buffer.find("\r\n\r\n");
  if (end == std::string_view::npos) {
    if (buffer.size() > limits.max_header_bytes) return bad("request header too large");
    // A NUL or a bare control character cannot start to become a request: refuse early.
    return HttpParse{};
  }
  if (end + 4 > limits.max_header_bytes) return bad("request header too large");
  HttpParse p;
  std::string_view rest = buffer.substr(0, end + 2);  // every line ends with CRLF
  bool first = true;
  while (!rest.empty()) {
    const auto eol = rest.find("\r\n");
    const std::string_view line = rest.substr(0, eol);
    rest.remove_prefix(eol + 2);
    if (line.find('\n') != std::string_view::npos || line.find('\r') != std::string_view::npos)
      return bad("bare CR or LF in the header");
    if (first) {
      std::string why;
      if (!parse_request_line(line, p.request, why)) return bad(why);
      first = false;
      continue;
    }
    if (line.front() == ' ' || line.front() == '\t') return bad("folded header line");
    const auto colon = line.find(':');
    if (colon == std::string_view::npos || !is_token(line.substr(0, colon)))
      return bad("bad header line");
    const std::string_view value = trim(line.substr(colon + 1));
    if (!is_field_value(value)) return bad("control character in a header value");
    if (p.request.headers.size() >= limits.max_headers) return bad("too many headers");
    p.request.headers.emplace_back(lower(line.substr(0, colon)), std::string(value));
  }
  if (p.request.header("host") == nullptr) return bad("no Host header");
  const std::string* length = p.request.header("content-length");
  if ((length != nullptr && *length != "0") || p.request.header("transfer-encoding") != nullptr)
    return bad("a request body is not accepted");
  p.status = ParseStatus::kOk;
  p.consumed = end + 4;
  return p;
}

std::string http_response(int status, std::string_view reason, std::string_view content_type,
                          std::string_view body) {
  std::string r = "HTTP/1.1 " + std::to_string(status) + " " + std::string(reason) + "\r\n";
  r += "Content-Type: " + std::string(content_type) + "\r\n";
  r += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  r += "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n";
  r += body;
  return r;
}

bool host_allowed(std::string_view host, const std::vector<std::string>& allowed) {
  std::string_view name = host;
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    if (close == std::string_view::npos) return false;
    const std::string_view after = name.substr(close + 1);
    if (!after.empty() && (after.front() != ':' || after.size() == 1)) return false;
    const std::string_view inside = name.substr(1, close - 1);
    return !inside.empty() && std::all_of(inside.begin(), inside.end(), [](unsigned char c) {
      return std::isxdigit(c) != 0 || c == ':' || c == '.';
    });
  }
  if (const auto colon = name.rfind(':'); colon != std::string_view::npos) {
    const std::string_view port = name.substr(colon + 1);
    if (port.empty() || !std::all_of(port.begin(), port.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; }))
      return false;
    name = name.substr(0, colon);
  }
  if (name.empty()) return false;
  const std::string l = lower(name);
  if (l == "localhost") return true;
  if (std::find(allowed.begin(), allowed.end(), l) != allowed.end()) return true;
  // An IPv4 literal: four dot-separated numbers 0..255.
  int parts = 0;
  std::size_t start = 0;
  while (start <= l.size()) {
    const auto dot = l.find('.', start);
    const std::string part =
        l.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty() || part.size() > 3 ||
        !std::all_of(part.begin(), part.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; }) ||
        std::stoi(part) > 255)
      return false;
    ++parts;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts == 4;
}

bool origin_allowed(const HttpRequest& request) {
  const std::string* origin = request.header("origin");
  if (origin == nullptr) return true;
  const std::string* host = request.header("host");
  return host != nullptr && lower(*origin) == "http://" + lower(*host);
}

}  // namespace coflow::view
