#include "coflow/node/main.hpp"

#include "coflow/mocap/node/bridge_node.hpp"

int main(int argc, char** argv) {
  return coflow::node::node_main<coflow::mocap::BridgeNode>(argc, argv,
                                                            {"coflow_mocap_bridge", false});
}
