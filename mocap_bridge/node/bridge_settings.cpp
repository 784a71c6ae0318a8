#include "bridge_settings.hpp"

#include "coflow/mocap/capture_replay_source.hpp"
#include "coflow/mocap/csv_replay_source.hpp"
#include "coflow/mocap/natnet_udp_client.hpp"

namespace coflow::mocap {

bool scenario_uses_bridge(const config::Node& root) { return root.optional_child("mocap").has("source"); }

BridgeSettings load_bridge_settings(const config::Node& root, int agents) {
  const config::Node m = root.optional_child("mocap");
  m.reject_unknown({"source", "server", "local", "command_port", "data_port", "multicast",
                    "multicast_group", "up_axis", "units", "bodies", "file", "files"});
  BridgeSettings s;
  s.source = m.optional_string("source", "natnet");
  const std::string up = m.optional_string("up_axis", "y");
  if (!parse_up_axis(up, s.convention.up_axis)) m.fail("up_axis", "must be y or z, not '" + up + "'");
  const std::string units = m.optional_string("units", "m");
  if (!parse_length_unit(units, s.convention.length_scale_m)) m.fail("units", "must be m or mm");
  std::vector<RigidBodyMap::Entry> entries;
  for (const config::Node& b : m.list("bodies", false)) {
    b.reject_unknown({"rigid_body", "agent"});
    entries.push_back({b.required_int("rigid_body", 0), b.required_int("agent", 1, agents)});
  }
  if (entries.empty()) {
    for (int i = 1; i <= agents; ++i) entries.push_back({i, i});  // Motive ids = agent ids
  }
  try {
    s.map = RigidBodyMap(entries);
  } catch (const std::invalid_argument& e) {
    m.fail("bodies", e.what());
  }
  if (s.source == "natnet") {
    NatNetClientConfig c;
    c.server_address = m.optional_string("server", c.server_address);
    c.local_address = m.optional_string("local", c.local_address);
    c.command_port = static_cast<std::uint16_t>(m.optional_int("command_port", c.command_port, 1, 65535));
    c.data_port = static_cast<std::uint16_t>(m.optional_int("data_port", c.data_port, 0, 65535));
    c.multicast = m.optional_bool("multicast", c.multicast);
    c.multicast_group = m.optional_string("multicast_group", c.multicast_group);
    auto client = std::make_unique<NatNetUdpClient>(c);
    client->connect();
    s.natnet = client.get();
    s.make_source = std::move(client);
  } else if (s.source == "pcap") {
    CaptureReplayConfig c;
    c.path = m.required_string("file");
    s.make_source = std::make_unique<CaptureReplaySource>(c);
  } else if (s.source == "csv") {
    CsvReplayConfig c;
    for (const config::Node& f : m.list("files", true)) {
      f.reject_unknown({"rigid_body", "path"});
      c.bodies.push_back({f.required_int("rigid_body", 0), f.required_string("path")});
    }
    s.make_source = std::make_unique<CsvReplaySource>(c);
  } else {
    m.fail("source", "must be natnet, pcap or csv, not '" + s.source + "'");
  }
  return s;
}

}  // namespace coflow::mocap
