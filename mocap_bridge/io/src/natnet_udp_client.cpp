#include "coflow/mocap/natnet_udp_client.hpp"

#include "coflow/mocap/natnet_encoder.hpp"
#include "udp_socket.hpp"

namespace coflow::mocap {

struct NatNetUdpClient::Sockets {
  detail::UdpSocket command;
  detail::UdpSocket data;
  detail::Endpoint server;
};

NatNetUdpClient::NatNetUdpClient(NatNetClientConfig config, Clock now_ns)
    : config_(std::move(config)),
      now_ns_(now_ns ? std::move(now_ns) : Clock(detail::steady_now_ns)),
      sockets_(std::make_unique<Sockets>()),
      rx_(kMaxNatNetPacketBytes) {
  const std::uint32_t local = detail::parse_ipv4(config_.local_address);
  sockets_->server = {detail::parse_ipv4(config_.server_address), config_.command_port};
  sockets_->command.bind({local, 0});
  sockets_->command.set_receive_buffer(1 << 20);
  sockets_->data.set_receive_buffer(1 << 21);
  if (config_.multicast) {
    // Several clients on one host share 1511 for the group's datagrams.
    sockets_->data.set_reuse_address();
    // Bound to the group address itself (Linux delivers only that group's datagrams to
    // it, never unicast traffic of any interface); the membership picks the interface.
    const std::uint32_t group = detail::parse_ipv4(config_.multicast_group);
    sockets_->data.bind({group, config_.data_port});
    sockets_->data.join_multicast(group, local);
  } else {
    // Unicast: no address sharing. A second socket on the port would silently take part of
    // the stream (or feed us someone else's datagrams); a clash is a bind error instead.
    sockets_->data.bind({local, config_.data_port});
  }
  if (config_.version) decoder_.set_version(*config_.version);
}

NatNetUdpClient::~NatNetUdpClient() = default;

std::uint16_t NatNetUdpClient::bound_data_port() const {
  return sockets_->data.local_endpoint().port;
}

void NatNetUdpClient::connect() {
  std::uint8_t buf[300];
  const NatNetSender me =
      make_sender("coflow_mocap", 0, 1, config_.version.value_or(NatNetVersion{4, 1}));
  const std::size_t n = encode_sender(MessageId::kConnect, me, buf, sizeof buf);
  sockets_->command.send_to(sockets_->server, buf, n);
  connected_ = true;
  request_model_definitions();
}

void NatNetUdpClient::request_model_definitions() {
  std::uint8_t buf[8];
  const std::size_t n = encode_empty(MessageId::kRequestModelDef, buf, sizeof buf);
  sockets_->command.send_to(sockets_->server, buf, n);
}

void NatNetUdpClient::housekeeping(std::int64_t now) {
  if (!connected_) return;
  if (config_.echo_period.count() > 0 &&
      now - last_echo_ns_ >= std::chrono::nanoseconds(config_.echo_period).count()) {
    last_echo_ns_ = now;
    std::uint8_t buf[16];
    const std::size_t n = encode_echo_request(static_cast<std::uint64_t>(now), buf, sizeof buf);
    sockets_->command.send_to(sockets_->server, buf, n);
  }
  if (!config_.multicast && config_.keep_alive_period.count() > 0 &&
      now - last_keep_alive_ns_ >= std::chrono::nanoseconds(config_.keep_alive_period).count()) {
    last_keep_alive_ns_ = now;
    std::uint8_t buf[8];
    const std::size_t n = encode_empty(MessageId::kKeepAlive, buf, sizeof buf);
    sockets_->command.send_to(sockets_->server, buf, n);
  }
}

bool NatNetUdpClient::handle_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now,
                                      MocapFrame& out) {
  ++counters_.packets;
  if (decoder_.decode(data, size) != ParseError::kOk) {
    ++counters_.rejected;
    return false;
  }
  switch (decoder_.message()) {
    case MessageId::kFrameOfData: {
      const NatNetFrame& f = decoder_.frame();
      // The same frame may arrive on both sockets; keep the first copy.
      if (have_last_frame_ && f.frame_number == last_frame_number_) return false;
      have_last_frame_ = true;
      last_frame_number_ = f.frame_number;
      to_mocap_frame(f, decoder_.clock_frequency_hz(), now, &sync_, out);
      ++counters_.frames;
      return true;
    }
    case MessageId::kModelDef:
      model_ = decoder_.model_definitions();
      has_model_ = true;
      return false;
    case MessageId::kEchoResponse: {
      const NatNetEcho& e = decoder_.echo();
      sync_.add_round_trip(static_cast<std::int64_t>(e.request_stamp), now, e.server_ticks,
                           decoder_.clock_frequency_hz());
      return false;
    }
    default:
      return false;
  }
}

SourceStatus NatNetUdpClient::next_frame(std::chrono::milliseconds timeout, MocapFrame& out) {
  const std::int64_t deadline = now_ns_() + std::chrono::nanoseconds(timeout).count();
  detail::UdpSocket* socks[2] = {&sockets_->command, &sockets_->data};
  for (;;) {
    const std::int64_t now = now_ns_();
    housekeeping(now);
    // Drain whatever is waiting before blocking.
    for (detail::UdpSocket* s : socks) {
      for (;;) {
        const long n = s->receive(rx_.data(), rx_.size(), nullptr);
        if (n < 0) break;
        if (handle_datagram(rx_.data(), static_cast<std::size_t>(n), now_ns_(), out)) {
          return SourceStatus::kFrame;
        }
      }
    }
    const std::int64_t left_ns = deadline - now_ns_();
    if (left_ns <= 0) return SourceStatus::kTimeout;
    const auto wait =
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::nanoseconds(left_ns)) +
        std::chrono::milliseconds(1);
    detail::wait_readable(socks, 2, wait);
  }
}

SourceCounters NatNetUdpClient::counters() const { return counters_; }

std::string NatNetUdpClient::describe() const {
  return std::string("natnet ") +
         (config_.multicast ? "multicast " + config_.multicast_group : std::string("unicast")) +
         " server " + config_.server_address + ":" + std::to_string(config_.command_port) +
         " data port " + std::to_string(bound_data_port());
}

}  // namespace coflow::mocap
