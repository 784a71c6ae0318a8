#pragma once
// The `mocap:` section of a scenario file: where poses come from and how to read them.
#include <memory>
#include <string>

#include "coflow/config/yaml_node.hpp"
#include "coflow/mocap/body_map.hpp"
#include "coflow/mocap/capture_replay_source.hpp"
#include "coflow/mocap/csv_replay_source.hpp"
#include "coflow/mocap/frame_convention.hpp"
#include "coflow/mocap/natnet_udp_client.hpp"
#include "coflow/mocap/pose_source.hpp"

namespace coflow::mocap {

class NatNetUdpClient;

// The section as read, before anything is opened (the tools check it with this).
struct BridgeConfig {
  std::string source{"natnet"};             // natnet | pcap | csv
  FrameConvention convention;               // up_axis (y), units (m)
  std::vector<RigidBodyMap::Entry> bodies;  // default: agent i = body i
  NatNetClientConfig natnet;                // source natnet
  CaptureReplayConfig pcap;                 // source pcap
  CsvReplayConfig csv;                      // source csv
  double replay_rate{1.0};  // replays: capture time runs this many times faster than ours
};
// Throws config::ConfigError naming the key (a replay file that cannot be read included).
BridgeConfig parse_bridge_config(const config::Node& root, int agents);

struct BridgeSettings {
  std::string source{"natnet"};  // natnet | pcap | csv
  FrameConvention convention;    // up_axis (y), units (m)
  RigidBodyMap map;              // bodies: [{rigid_body, agent}]; default: agent i = body i
  std::unique_ptr<PoseSource> make_source;  // built by load_bridge_settings
  NatNetUdpClient* natnet{nullptr};         // the same source when it is a live NatNet client
  double replay_rate{1.0};
};

// Reads the section and opens the source (sockets bound, files opened). Throws
// config::ConfigError for bad keys, std::runtime_error when the source cannot open.
BridgeSettings load_bridge_settings(const config::Node& root, int agents);

// Whether a scenario asks for the bridge (`mocap: {source: ...}` present).
bool scenario_uses_bridge(const config::Node& root);

}  // namespace coflow::mocap
