#include "coflow/node/main.hpp"

#include "arm_bridge_node.hpp"

int main(int argc, char** argv) {
  return coflow::node::node_main<coflow::dynamixel::node::ArmBridgeNode>(
      argc, argv, {"coflow_arm_bridge", true});
}
