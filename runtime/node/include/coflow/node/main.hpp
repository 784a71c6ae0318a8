#pragma once
// The one main() of every coflow process: common options, scenario and DDS participant
// (NodeContext), then the process's node object and its run(). Bad input is exit 2 with
// one line (a bad option, a bad scenario or section, a node's own unusable settings); any
// other failure is exit 1 with the reason logged; the log is flushed either way.
//
//   int main(int argc, char** argv) {
//     return coflow::node::node_main<coflow::agent::AgentNode>(argc, argv, {"coflow_agent", true});
//   }

#include <functional>

#include "coflow/node/context.hpp"

namespace coflow::node {

struct NodeSpec {
  const char* name;  // process name (an agent's gets "_<id>")
  bool with_id;      // takes --id (agents)
  // Takes --flight-controller-profile-file (the simulator: NodeContext).
  bool with_flight_controller_side{false};
  // Takes --standby (the planner).
  bool with_standby{false};
};

int run_main(int argc, char** argv, const NodeSpec& spec,
             const std::function<int(NodeContext&)>& body);

// Before a process's writers are deleted: a bounded wait (1 s; 0.2 s once a stop was
// requested, so that SIGTERM still ends a process within a second) until every matched
// reliable reader acknowledged every sample written (a deleted writer takes what a reader
// has not yet received with it: the last tick's samples, missing from a recording). A
// time-out is logged. Returns false on a time-out.
bool flush_writers(NodeContext& ctx);

// `Node(NodeContext&)` builds the process (throws config::ConfigError or BadInput on bad
// settings); `int Node::run()` runs it to the end and returns the exit code.
template <class Node>
int node_main(int argc, char** argv, const NodeSpec& spec) {
  return run_main(argc, argv, spec, [](NodeContext& ctx) {
    Node node(ctx);
    const int rc = node.run();
    flush_writers(ctx);
    return rc;
  });
}

}  // namespace coflow::node
