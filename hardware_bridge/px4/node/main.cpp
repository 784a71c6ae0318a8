// coflow_px4_bridge: the bridge's own options are taken out first, the rest is every coflow
// process's (node_main). A bad release, namespace or mode is exit 2 with one line.
#include "coflow/node/main.hpp"

#include <iostream>

#include "bridge_options.hpp"
#include "px4_bridge_node.hpp"

int main(int argc, char** argv) {
  coflow::px4::node::BridgeOptions options;
  std::vector<char*> rest;
  std::string error;
  if (!coflow::px4::node::take_bridge_options(argc, argv, options, rest, error)) {
    std::cerr << "coflow_px4_bridge: " << error << '\n';
    return 2;
  }
  return coflow::node::run_main(
      static_cast<int>(rest.size()), rest.data(), {"coflow_px4_bridge", true},
      [&](coflow::node::NodeContext& ctx) { return coflow::px4::node::run_bridge(ctx, options); });
}
