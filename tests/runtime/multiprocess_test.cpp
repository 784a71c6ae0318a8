// Three real processes on the coflow runtime exchange typed samples in lockstep over
// loopback DDS; then one is killed with SIGKILL and the others must notice in bounded time.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <ctime>
#include <string>

#include "coflow/testing/support.hpp"

namespace {

using namespace std::chrono_literals;
using coflow::testing::Child;

using coflow::testing::line_field;
using coflow::testing::monotonic_ns;

TEST(MultiProcess, LockstepTicksArriveInOrderAndAKilledPeerIsNoticed) {
  coflow::testing::ShmJanitor janitor;
  const std::string node = coflow::testing::binary("tests/runtime/coflow_lockstep_node");
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  const std::string prefix = coflow::testing::unique_topic_prefix();
  const std::vector<std::string> common = {"--domain", domain, "--topic-prefix", prefix};
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  constexpr int kTicks = 2000;
  Child agent1(node, args({"--role", "agent", "--id", "1"}));
  Child agent2(node, args({"--role", "agent", "--id", "2"}));
  // Barrier time-out long enough that only liveliness can explain a quick detection.
  Child clock(node, args({"--role", "clock", "--ids", "1,2", "--ticks", std::to_string(kTicks),
                          "--timeout-ms", "3000"}));
  ASSERT_TRUE(agent1.wait_for_line("READY", 10s));
  ASSERT_TRUE(agent2.wait_for_line("READY", 10s));
  ASSERT_TRUE(clock.wait_for_line("READY", 15s)) << "discovery did not complete";
  ASSERT_TRUE(clock.wait_for_line("LOCKSTEP_DONE", 60s))
      << "lockstep stalled: " << (clock.lines().empty() ? "" : clock.lines().back());

  janitor.track(agent2.pid());  // what the killed process will leave in /dev/shm
  const std::int64_t killed_ns = monotonic_ns();
  agent2.signal(SIGKILL);
  const auto lost = clock.wait_for_line("PEER_LOST", 10s);
  ASSERT_TRUE(lost) << "the clock process never noticed the killed agent";
  EXPECT_NE(lost->find("via=liveliness"), std::string::npos) << *lost;
  EXPECT_NE(lost->find("missing=2"), std::string::npos) << *lost;
  const double detect_ms = static_cast<double>(line_field(*lost, "t_ns") - killed_ns) * 1e-6;
  // Command liveliness lease: 10 periods of 5 ms = 50 ms. 1 s bounds it with room for a
  // loaded CI machine and is 3x below the barrier time-out.
  EXPECT_GT(detect_ms, 0.0);
  EXPECT_LT(detect_ms, 1000.0) << *lost;
  RecordProperty("kill_detect_ms", static_cast<int>(detect_ms));

  // The survivor is told the run is over, after answering every tick in order.
  const auto done = agent1.wait_for_line("AGENT_DONE", 10s);
  ASSERT_TRUE(done);
  EXPECT_EQ(line_field(*done, "out_of_order"), 0) << *done;
  EXPECT_GE(line_field(*done, "answered"), kTicks) << *done;
  EXPECT_EQ(agent1.wait_exit(5s), 0);
  EXPECT_EQ(clock.wait_exit(5s), 4);
  EXPECT_EQ(agent2.wait_exit(5s), 128 + SIGKILL);
  // Removes what the killed agent left in /dev/shm (segments a live process still maps
  // are kept); a clean-up for the next test, not a check.
  janitor.clean();
}

}  // namespace
