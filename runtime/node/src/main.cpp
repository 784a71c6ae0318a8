#include "coflow/node/main.hpp"

#include <iostream>

#include "coflow/config/scenario_loader.hpp"

namespace coflow::node {

int run_main(int argc, char** argv, const NodeSpec& spec,
             const std::function<int(NodeContext&)>& body) {
  int rc = 0;
  auto ctx = NodeContext::create(argc, argv, spec.name, spec.with_id, rc,
                                 spec.with_flight_controller_side);
  if (!ctx) return rc;
  try {
    rc = body(*ctx);
  } catch (const config::ConfigError& e) {
    rc = config::report_config_error(e);
  } catch (const BadInput& e) {
    // One write, so that no other thread's output (Fast DDS's logger) splits the line.
    const std::string line = ctx->name() + ": " + e.what() + "\n";
    std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
    rc = 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    rc = 1;
  }
  runtime::flush_logging();
  return rc;
}

}  // namespace coflow::node
