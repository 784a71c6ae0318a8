#pragma once
// Live NatNet client (OptiTrack Motive, or coflow's simulator on loopback). Two sockets:
// a command socket (requests to the server's command port, default 1510: connect ->
// server info, model definitions, echo for clock sync, keep-alive in unicast) and a data
// socket (default port 1511; joined to the multicast group in multicast mode). Frames
// are accepted from either socket, since Motive's unicast mode may answer on the
// command socket. Waiting is poll() with a timeout, never a sleep.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/pose_source.hpp"
#include "coflow/mocap/timing.hpp"

namespace coflow::mocap {

struct NatNetClientConfig {
  std::string server_address = "127.0.0.1";  // Motive host (command requests go here)
  std::string local_address = "127.0.0.1";   // interface to bind and to join multicast on
  std::uint16_t command_port = 1510;         // the server's command port
  std::uint16_t data_port = 1511;            // local data port; 0 = ephemeral (tests)
  bool multicast = false;                    // Motive "Multicast" vs "Unicast" streaming
  std::string multicast_group = "239.255.42.99";
  std::optional<NatNetVersion> version;         // force a bitstream version (else server info)
  std::chrono::milliseconds echo_period{1000};  // clock-sync round trips; 0 = off
  std::chrono::milliseconds keep_alive_period{1000};  // unicast keep-alive; 0 = off
};

class NatNetUdpClient final : public PoseSource {
 public:
  using Clock = std::function<std::int64_t()>;  // [ns] receiver clock

  // Binds the sockets; throws std::runtime_error / std::invalid_argument on bad config.
  // `now_ns` defaults to the steady (monotonic) clock.
  explicit NatNetUdpClient(NatNetClientConfig config, Clock now_ns = {});
  ~NatNetUdpClient() override;

  // Sends NAT_CONNECT (the server answers with NAT_SERVERINFO) and, once, a model
  // definition request. Cheap; call again to re-connect.
  void connect();
  void request_model_definitions();

  SourceStatus next_frame(std::chrono::milliseconds timeout, MocapFrame& out) override;
  SourceCounters counters() const override;
  std::string describe() const override;

  std::uint16_t bound_data_port() const;
  const NatNetDecoder& decoder() const { return decoder_; }
  const ClockSync& clock_sync() const { return sync_; }
  bool has_model_definitions() const { return has_model_; }
  const NatNetModelDefinitions& model_definitions() const { return model_; }
  const NatNetFrame& last_natnet_frame() const { return decoder_.frame(); }

 private:
  struct Sockets;
  void housekeeping(std::int64_t now);
  bool handle_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now,
                       MocapFrame& out);

  NatNetClientConfig config_;
  Clock now_ns_;
  std::unique_ptr<Sockets> sockets_;
  NatNetDecoder decoder_;
  ClockSync sync_;
  NatNetModelDefinitions model_;
  bool has_model_ = false;
  std::vector<std::uint8_t> rx_;
  std::int64_t last_echo_ns_ = 0;
  std::int64_t last_keep_alive_ns_ = 0;
  bool connected_ = false;
  bool have_last_frame_ = false;
  std::int32_t last_frame_number_ = 0;
  SourceCounters counters_{};
};

}  // namespace coflow::mocap
