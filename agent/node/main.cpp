#include "agent_node.hpp"

int main(int argc, char** argv) {
  int rc = 0;
  auto ctx = coflow::node::NodeContext::create(argc, argv, "coflow_agent", true, rc);
  if (!ctx) return rc;
  try {
    rc = coflow::agent::run_agent_node(*ctx);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    rc = 1;
  }
  coflow::runtime::flush_logging();
  return rc;
}
