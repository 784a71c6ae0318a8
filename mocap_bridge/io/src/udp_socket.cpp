#include "udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace coflow::mocap::detail {
namespace {
[[noreturn]] void fail(const char* what) {
  throw std::runtime_error(std::string("natnet socket: ") + what + ": " + std::strerror(errno));
}
}  // namespace

sockaddr_in Endpoint::to_sockaddr() const {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(ip);
  a.sin_port = htons(port);
  return a;
}

Endpoint Endpoint::from(const sockaddr_in& a) {
  return Endpoint{ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

std::uint32_t parse_ipv4(const std::string& text) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) {
    throw std::invalid_argument("not an IPv4 address: '" + text + "'");
  }
  return ntohl(a.s_addr);
}

UdpSocket::UdpSocket() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) fail("socket");
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpSocket::set_reuse_address() {
  const int one = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) fail("SO_REUSEADDR");
}

void UdpSocket::set_receive_buffer(int bytes) {
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
}

void UdpSocket::bind(const Endpoint& local) {
  const sockaddr_in a = local.to_sockaddr();
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) fail("bind");
}

Endpoint UdpSocket::local_endpoint() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) fail("getsockname");
  return Endpoint::from(a);
}

void UdpSocket::join_multicast(std::uint32_t group, std::uint32_t interface_ip) {
  ip_mreq m{};
  m.imr_multiaddr.s_addr = htonl(group);
  m.imr_interface.s_addr = htonl(interface_ip);
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
    fail("IP_ADD_MEMBERSHIP");
  }
}

void UdpSocket::set_multicast_interface(std::uint32_t interface_ip, bool loopback) {
  in_addr a{};
  a.s_addr = htonl(interface_ip);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &a, sizeof a) != 0) fail("IP_MULTICAST_IF");
  const unsigned char loop = loopback ? 1 : 0;
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0) {
    fail("IP_MULTICAST_LOOP");
  }
  const unsigned char ttl = 1;  // never routed off the local network
  (void)::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
}

bool UdpSocket::send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size) {
  const sockaddr_in a = to.to_sockaddr();
  const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(size);
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t capacity, Endpoint* from) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  const ssize_t n = ::recvfrom(fd_, buf, capacity, 0, reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) return -1;
  if (from != nullptr) *from = Endpoint::from(a);
  return static_cast<long>(n);
}

unsigned wait_readable(const UdpSocket* const* sockets, std::size_t count,
                       std::chrono::milliseconds timeout) {
  std::array<pollfd, 4> fds{};
  const std::size_t n = count < fds.size() ? count : fds.size();
  for (std::size_t i = 0; i < n; ++i) {
    fds[i].fd = sockets[i]->fd();
    fds[i].events = POLLIN;
  }
  const long ms = timeout.count() < 0 ? 0 : static_cast<long>(timeout.count());
  const int r = ::poll(fds.data(), static_cast<nfds_t>(n), static_cast<int>(ms));
  if (r <= 0) return 0;
  unsigned mask = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((fds[i].revents & (POLLIN | POLLERR)) != 0) mask |= 1u << i;
  }
  return mask;
}

}  // namespace coflow::mocap::detail
