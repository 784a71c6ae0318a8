#include "coflow/node/main.hpp"

#include "coflow/sim/node/sim_node.hpp"

int main(int argc, char** argv) {
  return coflow::node::node_main<coflow::sim::SimNode>(argc, argv, {"coflow_sim", false, true});
}
