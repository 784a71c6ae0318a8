// GIVEN coflow's Fast DDS writer of the mocap pose topic WHEN a Cyclone DDS subscriber,
// built from the same IDL by Cyclone's idlc, joins on loopback THEN it receives the
// samples with their values intact.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>

#include "coflow/dds/endpoints.hpp"
#include "coflow/testing/support.hpp"

namespace {

using namespace std::chrono_literals;

TEST(Interop, CycloneSubscriberReceivesCoflowMocapPoses) {
  coflow::testing::ShmJanitor janitor;
  coflow::dds::ParticipantOptions o;
  o.domain_id = coflow::testing::test_domain_id();
  o.topic_prefix = coflow::testing::unique_topic_prefix();
  const std::string topic =
      o.topic_prefix + std::string(coflow::dds::kMocapPoseTopic.info.name) + "/2";  // body 2's
  // Cyclone on loopback only, unicast discovery to 127.0.0.1 (as coflow's profile does).
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
         "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40"
         "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         "</Domain></CycloneDDS>",
         1);
  coflow::testing::Child sub(coflow::testing::binary("tests/interop/coflow_cyclone_subscriber"),
                             {std::to_string(o.domain_id), topic, "5", "20"});
  ASSERT_TRUE(sub.wait_for_line("READY", 10s));

  coflow::dds::Participant p(o);
  coflow::dds::Writer<decltype(coflow::dds::kMocapPoseTopic)> writer(
      p, coflow::dds::kMocapPoseTopic.of(2));
  coflow::msg::MocapPose m;
  m.body_id(2);
  m.valid(true);
  m.orientation().w(1.0);
  m.position_m().y(-0.5);
  m.position_m().z(1.25);
  // Keep publishing at 100 Hz until the subscriber has its five samples (bounded).
  std::optional<std::string> done;
  for (std::uint64_t k = 0; k < 2000 && !done; ++k) {
    m.frame_number(k);
    m.position_m().x(0.001 * static_cast<double>(k));
    writer.write(m);
    done = sub.wait_for_line("DONE", 10ms);
  }
  ASSERT_TRUE(done) << (sub.lines().empty() ? "no output" : sub.lines().back());
  int samples = 0;
  for (const auto& line : sub.lines()) {
    if (line.rfind("sample ", 0) != 0) continue;
    ++samples;
    EXPECT_NE(line.find("body_id=2 "), std::string::npos) << line;
    EXPECT_NE(line.find("y=-0.500 z=1.250 qw=1.000 valid=1"), std::string::npos) << line;
  }
  EXPECT_EQ(samples, 5);
  EXPECT_EQ(sub.wait_exit(5s), 0);
}

}  // namespace
