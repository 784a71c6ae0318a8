#include "coflow/node/main.hpp"

#include "coflow/planner/node/planner_node.hpp"

int main(int argc, char** argv) {
  return coflow::node::node_main<coflow::planner::PlannerNode>(
      argc, argv, {"coflow_planner", false, false, true});
}
