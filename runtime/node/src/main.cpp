#include "coflow/node/main.hpp"

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "coflow/config/scenario_loader.hpp"

namespace coflow::node {

namespace {
// A process's readers acknowledge within milliseconds on loopback, a remote one within a
// few heartbeats (100 ms each); one that never does (a peer killed, its lease not yet out)
// holds the exit no longer than this. A process told to stop (SIGTERM, Ctrl-C) waits less:
// it has a second to stop in (System.SigtermStopsAProcessWithinOneSecondWithItsLogFlushed).
constexpr std::int32_t kFlushWait_ms = 1000;
constexpr std::int32_t kFlushWaitStopping_ms = 200;

bool publisher_acked(dds::Participant& p, std::int32_t wait_ms) {
  const eprosima::fastrtps::Duration_t d(wait_ms / 1000,
                                         static_cast<std::uint32_t>(wait_ms % 1000) * 1000000U);
  return p.publisher().wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
}
// Fault injection for the restart tests: COFLOW_TEST_KILL=<name>@<seconds> (agent_2@6) makes
// that process's first life SIGKILL itself that long after it started (a restarted one
// lives on).
void arm_test_kill(const NodeContext& ctx) {
  const char* v = std::getenv("COFLOW_TEST_KILL");
  if (v == nullptr || ctx.options().life != 1) return;
  const std::string s = v;
  const std::size_t at = s.find('@');
  const std::string who = s.substr(0, at == std::string::npos ? 0 : at);
  if (at == std::string::npos || (who != ctx.name() && "coflow_" + who != ctx.name())) return;
  char* end = nullptr;
  const double after_s = std::strtod(s.c_str() + at + 1, &end);
  if (end == s.c_str() + at + 1 || !(after_s >= 0.0)) {
    spdlog::error("COFLOW_TEST_KILL={}: not <name>@<seconds>: ignored", s);
    return;
  }
  spdlog::warn("test: {} kills itself {} s from now", ctx.name(), after_s);
  std::thread([after_s] {
    std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
    ::raise(SIGKILL);
  }).detach();
}
}  // namespace

bool flush_writers(NodeContext& ctx) {
  const std::int32_t wait_ms = ctx.stop_requested() ? kFlushWaitStopping_ms : kFlushWait_ms;
  bool ok = publisher_acked(ctx.participant(), wait_ms);
  if (&ctx.flight_controller_participant() != &ctx.participant())
    ok = publisher_acked(ctx.flight_controller_participant(), wait_ms) && ok;
  if (!ok)
    spdlog::warn(
        "exit: a reliable reader did not acknowledge this process's last samples within "
        "{} ms: it may not have them",
        wait_ms);
  return ok;
}

int run_main(int argc, char** argv, const NodeSpec& spec,
             const std::function<int(NodeContext&)>& body) {
  int rc = 0;
  auto ctx = NodeContext::create(argc, argv, spec.name, spec.with_id, rc,
                                 spec.with_flight_controller_side, spec.with_standby);
  if (!ctx) return rc;
  arm_test_kill(*ctx);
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
