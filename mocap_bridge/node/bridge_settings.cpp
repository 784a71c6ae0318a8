#include "coflow/mocap/node/bridge_settings.hpp"

#include <fstream>

namespace coflow::mocap {

bool scenario_uses_bridge(const config::Node& root) {
  return root.optional_child("mocap").has("source");
}

namespace {
void readable(const config::Node& n, const std::string& key, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) n.fail(key, "cannot read '" + path + "'");
}
}  // namespace

BridgeConfig parse_bridge_config(const config::Node& root, int agents) {
  const config::Node m = root.optional_child("mocap");
  m.reject_unknown({"source", "server", "local", "command_port", "data_port", "multicast",
                    "multicast_group", "up_axis", "units", "bodies", "file", "files",
                    "replay_rate"});
  BridgeConfig s;
  s.source = m.optional_string("source", "natnet");
  const std::string up = m.optional_string("up_axis", "y");
  if (!parse_up_axis(up, s.convention.up_axis))
    m.fail("up_axis", "must be y or z, not '" + up + "'");
  const std::string units = m.optional_string("units", "m");
  if (!parse_length_unit(units, s.convention.length_scale_m)) m.fail("units", "must be m or mm");
  for (const config::Node& b : m.list("bodies", false)) {
    b.reject_unknown({"rigid_body", "agent"});
    // Agent 0 is the payload (body 0 on the pose topic), when motion capture tracks it.
    s.bodies.push_back({b.required_int("rigid_body", 0), b.required_int("agent", 0, agents)});
  }
  if (s.bodies.empty()) {
    for (int i = 1; i <= agents; ++i) s.bodies.push_back({i, i});  // Motive ids = agent ids
  }
  try {
    RigidBodyMap check(s.bodies);
  } catch (const std::invalid_argument& e) {
    m.fail("bodies", e.what());
  }
  s.replay_rate = m.optional_double("replay_rate", s.replay_rate, 0.01, 100.0);
  if (s.source == "natnet") {
    NatNetClientConfig& c = s.natnet;
    c.server_address = m.optional_string("server", c.server_address);
    c.local_address = m.optional_string("local", c.local_address);
    c.command_port =
        static_cast<std::uint16_t>(m.optional_int("command_port", c.command_port, 1, 65535));
    c.data_port = static_cast<std::uint16_t>(m.optional_int("data_port", c.data_port, 0, 65535));
    c.multicast = m.optional_bool("multicast", c.multicast);
    c.multicast_group = m.optional_string("multicast_group", c.multicast_group);
  } else if (s.source == "pcap") {
    s.pcap.path = m.required_string("file");
    readable(m, "file", s.pcap.path);
  } else if (s.source == "csv") {
    const std::vector<config::Node> files = m.list("files", true);
    for (std::size_t i = 0; i < files.size(); ++i) {
      const config::Node& f = files[i];
      f.reject_unknown({"rigid_body", "path"});
      s.csv.bodies.push_back({f.required_int("rigid_body", 0), f.required_string("path")});
      readable(f, "path", s.csv.bodies.back().path);
    }
  } else {
    m.fail("source", "must be natnet, pcap or csv, not '" + s.source + "'");
  }
  return s;
}

BridgeSettings load_bridge_settings(const config::Node& root, int agents) {
  BridgeConfig c = parse_bridge_config(root, agents);
  BridgeSettings s;
  s.source = c.source;
  s.convention = c.convention;
  s.map = RigidBodyMap(c.bodies);
  s.replay_rate = c.replay_rate;
  if (c.source == "natnet") {
    auto client = std::make_unique<NatNetUdpClient>(c.natnet);
    client->connect();
    s.natnet = client.get();
    s.make_source = std::move(client);
  } else if (c.source == "pcap") {
    s.make_source = std::make_unique<CaptureReplaySource>(c.pcap);
  } else {
    s.make_source = std::make_unique<CsvReplaySource>(c.csv);
  }
  return s;
}

}  // namespace coflow::mocap
