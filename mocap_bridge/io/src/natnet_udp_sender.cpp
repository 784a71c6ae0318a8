#include "coflow/mocap/natnet_udp_sender.hpp"

#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "coflow/mocap/timing.hpp"
#include "udp_socket.hpp"

namespace coflow::mocap {

struct NatNetUdpSender::Sockets {
  detail::UdpSocket command;
  detail::UdpSocket data;
  detail::Endpoint data_destination;
};

NatNetUdpSender::NatNetUdpSender(NatNetSenderConfig config, Clock now_ns)
    : config_(std::move(config)),
      now_ns_(now_ns ? std::move(now_ns) : Clock(detail::steady_now_ns)),
      sockets_(std::make_unique<Sockets>()),
      tx_(kMaxNatNetPacketBytes),
      rx_(kMaxNatNetPacketBytes) {
  const std::uint32_t local = detail::parse_ipv4(config_.local_address);
  sockets_->command.bind({local, config_.command_port});
  sockets_->data.bind({local, 0});
  if (config_.multicast) sockets_->data.set_multicast_interface(local, true);
  sockets_->data_destination = {detail::parse_ipv4(config_.data_address), config_.data_port};
}

NatNetUdpSender::~NatNetUdpSender() = default;

std::uint16_t NatNetUdpSender::command_port() const {
  return sockets_->command.local_endpoint().port;
}

void NatNetUdpSender::set_data_destination(const std::string& address, std::uint16_t port) {
  sockets_->data_destination = {detail::parse_ipv4(address), port};
}

std::uint64_t NatNetUdpSender::ticks_now() const {
  const std::int64_t ns = now_ns_();
  if (ns <= 0) return 0;
  const auto u = static_cast<std::uint64_t>(ns);
  const std::uint64_t hz = config_.clock_frequency_hz;
  return (u / 1000000000ull) * hz + (u % 1000000000ull) * hz / 1000000000ull;
}

bool NatNetUdpSender::send_frame(const NatNetFrame& frame) {
  const std::size_t n = encode_frame(frame, config_.version, tx_.data(), tx_.size());
  if (n == 0 || !sockets_->data.send_to(sockets_->data_destination, tx_.data(), n)) {
    ++counters_.send_failures;
    return false;
  }
  ++counters_.frames_sent;
  return true;
}

std::size_t NatNetUdpSender::service_commands(std::chrono::milliseconds timeout) {
  const detail::UdpSocket* socks[1] = {&sockets_->command};
  if (timeout.count() > 0 && detail::wait_readable(socks, 1, timeout) == 0) return 0;
  std::size_t answered = 0;
  NatNetDecoder decoder;
  decoder.set_version(config_.version);
  for (;;) {
    detail::Endpoint from;
    const long got = sockets_->command.receive(rx_.data(), rx_.size(), &from);
    if (got < 0) break;
    if (decoder.decode(rx_.data(), static_cast<std::size_t>(got)) != ParseError::kOk) {
      ++counters_.requests_rejected;
      continue;
    }
    std::size_t n = 0;
    switch (decoder.message()) {
      case MessageId::kConnect:
      case MessageId::kDiscovery: {
        NatNetServerInfo info;
        info.sender = make_sender(config_.app_name.c_str(), 0, 1, config_.version);
        info.clock_frequency_hz = config_.clock_frequency_hz;
        info.data_port = sockets_->data_destination.port;
        info.is_multicast = config_.multicast;
        const std::uint32_t g = sockets_->data_destination.ip;
        info.multicast_group = {
            static_cast<std::uint8_t>(g >> 24), static_cast<std::uint8_t>((g >> 16) & 0xFF),
            static_cast<std::uint8_t>((g >> 8) & 0xFF), static_cast<std::uint8_t>(g & 0xFF)};
        n = encode_server_info(info, tx_.data(), tx_.size());
        break;
      }
      case MessageId::kRequestModelDef:
        n = encode_model_definitions(model_, config_.version, tx_.data(), tx_.size());
        break;
      case MessageId::kEchoRequest:
        n = encode_echo_response(decoder.echo().request_stamp, ticks_now(), tx_.data(), tx_.size());
        break;
      case MessageId::kKeepAlive:
        ++answered;  // nothing to send back
        continue;
      default:
        n = encode_empty(MessageId::kUnrecognizedRequest, tx_.data(), tx_.size());
        break;
    }
    if (n > 0 && sockets_->command.send_to(from, tx_.data(), n)) ++answered;
  }
  counters_.requests_answered += answered;
  return answered;
}

}  // namespace coflow::mocap
