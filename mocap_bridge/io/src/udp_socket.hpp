#pragma once
// Minimal RAII IPv4 UDP socket for the NatNet client and sender (internal to io/).
// Errors at set-up throw std::runtime_error with the failing call and errno text.

#include <netinet/in.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace coflow::mocap::detail {

// [ns] the monotonic clock: the default clock of the NatNet client and sender.
inline std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Endpoint {
  std::uint32_t ip = 0;  // host byte order
  std::uint16_t port = 0;
  sockaddr_in to_sockaddr() const;
  static Endpoint from(const sockaddr_in& a);
};

// Parses a dotted-quad address; throws std::invalid_argument when it is not one.
std::uint32_t parse_ipv4(const std::string& text);

class UdpSocket {
 public:
  UdpSocket();  // socket(AF_INET, SOCK_DGRAM), close-on-exec
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  int fd() const { return fd_; }
  void set_reuse_address();
  void set_receive_buffer(int bytes);  // best effort
  void bind(const Endpoint& local);
  Endpoint local_endpoint() const;
  void join_multicast(std::uint32_t group, std::uint32_t interface_ip);
  void set_multicast_interface(std::uint32_t interface_ip, bool loopback);

  // Returns false (never throws) when the datagram could not be sent.
  bool send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size);
  // Non-blocking receive; returns bytes (>= 0) or -1 when nothing is waiting.
  long receive(std::uint8_t* buf, std::size_t capacity, Endpoint* from);

 private:
  int fd_ = -1;
};

// Waits until one of the sockets is readable or the timeout passes. Returns a bit mask
// of readable sockets (bit i for sockets[i]); 0 on timeout or EINTR.
unsigned wait_readable(const UdpSocket* const* sockets, std::size_t count,
                       std::chrono::milliseconds timeout);

}  // namespace coflow::mocap::detail
