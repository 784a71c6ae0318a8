#include "coflow/node/main.hpp"

#include "coflow/agent/node/agent_node.hpp"

int main(int argc, char** argv) {
  return coflow::node::node_main<coflow::agent::AgentNode>(argc, argv, {"coflow_agent", true});
}
