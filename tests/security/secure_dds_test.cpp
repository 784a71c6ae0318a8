// In-process DDS Security tests: real Fast DDS participants with the built-in plugins, on
// coflow's real topic types and names (runtime/dds Writer/Reader), keys made at set-up by
// the real `coflow security init`.
#include <algorithm>
#include <filesystem>
#include <memory>

#include "coflow/dds/security.hpp"
#include "coflow/security/folder.hpp"
#include "coflow/security/policy.hpp"
#include "security_support.hpp"

namespace {

using namespace std::chrono_literals;
using namespace coflow::testing;
namespace cdds = coflow::dds;
namespace msg = coflow::msg;
using cdds::DdsError;
using cdds::Participant;
using cdds::Reader;
using cdds::Waiter;
using cdds::Writer;
using SetpointTopic = decltype(cdds::kSetpointTopic);
using MissionTopic = decltype(cdds::kMissionTopic);

// Discovery plus the PKI-DH handshake and key exchange take well under a second here; the
// bound only keeps a broken build from hanging.
constexpr auto kBound = 20s;

class SecureDds : public ::testing::Test {
 protected:
  void SetUp() override { security_init(dir_); }
  TempDir tmp_;
  std::string dir_ = tmp_ / "keys";  // after tmp_: members are made in this order
  ShmJanitor janitor_;
};

msg::CentroidSetpoint setpoint(std::uint64_t step) {
  msg::CentroidSetpoint s;
  s.step(step);
  s.position_m().x(1.0 + static_cast<double>(step));
  s.position_m().z(1.2);
  s.status(msg::PLAN_CRUISING);
  return s;
}

msg::Mission mission(std::uint8_t command, std::uint32_t seq) {
  msg::Mission m;
  m.command(command);
  m.sequence_number(seq);
  return m;
}

// Writes `sample` again every 100 ms until `reader` has taken one for which `is_it`
// holds (a lost first sample on a reliable stream still arrives by repair; this only
// bounds the wait). Returns false after kBound.
template <class W, class R, class Pred>
bool publish_until_taken(W& writer, R& reader, const typename W::T& sample, Waiter& w, Pred is_it) {
  const auto until = std::chrono::steady_clock::now() + kBound;
  typename R::T got;
  while (std::chrono::steady_clock::now() < until) {
    writer.write(sample);
    const auto resend = std::chrono::steady_clock::now() + 100ms;
    for (;;) {
      const auto seen = w.generation();
      while (reader.take(got)) {
        if (is_it(got)) return true;
      }
      if (!w.wait_until(seen, std::min(resend, until))) break;
    }
  }
  return false;
}

TEST_F(SecureDds, SecureWriterAndReaderWithTheRightPermissionsExchangeSamples) {
  Participant planner(participant_options(dir_, "planner"));
  Participant agent(participant_options(dir_, "agent_1"));
  Participant op(participant_options(dir_, "operator"));
  ASSERT_TRUE(planner.secure());
  EXPECT_EQ(agent.security_identity(), "agent_1");
  Waiter w;
  Writer<SetpointTopic> setpoint_w(planner, cdds::kSetpointTopic);
  Reader<SetpointTopic> setpoint_r(agent, cdds::kSetpointTopic, &w);
  Writer<MissionTopic> mission_w(op, cdds::kMissionTopic);
  Reader<MissionTopic> planner_mission_r(planner, cdds::kMissionTopic, &w);
  Reader<MissionTopic> agent_mission_r(agent, cdds::kMissionTopic, &w);

  ASSERT_TRUE(setpoint_w.wait_matched(1, kBound, w)) << "planner -> agent_1 never matched";
  EXPECT_TRUE(publish_until_taken(
      setpoint_w, setpoint_r, setpoint(7), w,
      [](const msg::CentroidSetpoint& s) { return s.step() == 7 && s.position_m().x() == 8.0; }));
  ASSERT_TRUE(mission_w.wait_matched(2, kBound, w))
      << "operator -> planner + agent_1 never matched";
  EXPECT_TRUE(
      publish_until_taken(mission_w, planner_mission_r, mission(msg::MISSION_HOLD, 1), w,
                          [](const msg::Mission& m) { return m.command() == msg::MISSION_HOLD; }));
  EXPECT_TRUE(
      publish_until_taken(mission_w, agent_mission_r, mission(msg::MISSION_GO, 2), w,
                          [](const msg::Mission& m) { return m.command() == msg::MISSION_GO; }));
}

TEST_F(SecureDds, PlainParticipantDiscoversNoSecureEndpointAndChangesNothing) {
  Participant planner(participant_options(dir_, "planner"));
  Participant agent(participant_options(dir_, "agent_1"));
  Participant op(participant_options(dir_, "operator"));
  Participant outsider(participant_options());  // same domain, same names, no security
  ASSERT_FALSE(outsider.secure());
  Waiter w;
  Writer<SetpointTopic> setpoint_w(planner, cdds::kSetpointTopic);
  Reader<SetpointTopic> setpoint_r(agent, cdds::kSetpointTopic, &w);
  Writer<MissionTopic> mission_w(op, cdds::kMissionTopic);
  Reader<MissionTopic> mission_r(planner, cdds::kMissionTopic, &w);
  Reader<SetpointTopic> spy_r(outsider, cdds::kSetpointTopic, &w);
  Writer<MissionTopic> abort_w(outsider, cdds::kMissionTopic);
  Reader<MissionTopic> outsider_mission_r(outsider, cdds::kMissionTopic, &w);

  // The outsider's abort is really on the wire: its own plain reader takes it.
  ASSERT_TRUE(abort_w.wait_matched(1, kBound, w));
  ASSERT_TRUE(
      publish_until_taken(abort_w, outsider_mission_r, mission(msg::MISSION_ABORT, 99), w,
                          [](const msg::Mission& m) { return m.command() == msg::MISSION_ABORT; }));
  // The secure pair demonstrably exchanges samples meanwhile, after the abort was sent.
  ASSERT_TRUE(setpoint_w.wait_matched(1, kBound, w));
  ASSERT_TRUE(publish_until_taken(setpoint_w, setpoint_r, setpoint(3), w,
                                  [](const msg::CentroidSetpoint& s) { return s.step() == 3; }));
  ASSERT_TRUE(mission_w.wait_matched(1, kBound, w));
  ASSERT_TRUE(
      publish_until_taken(mission_w, mission_r, mission(msg::MISSION_HOLD, 5), w,
                          [](const msg::Mission& m) { return m.command() == msg::MISSION_HOLD; }));
  // Then: the outsider matched no secure endpoint and received nothing, and the planner's
  // mission reader matched the operator only and never took the abort.
  EXPECT_EQ(spy_r.matched(), 0);
  msg::CentroidSetpoint leaked;
  EXPECT_FALSE(spy_r.take(leaked)) << "a plain reader took a secure setpoint";
  EXPECT_EQ(spy_r.stats().samples.load(), 0u);
  EXPECT_EQ(abort_w.matched(), 1) << "the outsider's writer matched a secure reader";
  EXPECT_EQ(mission_r.matched(), 1);
  msg::Mission m;
  while (mission_r.take(m)) EXPECT_NE(m.command(), msg::MISSION_ABORT);
  EXPECT_EQ(setpoint_w.matched(), 1) << "only agent_1's reader";
}

// Revocation without a new CA: agent_1's computer was stolen with its files (no crl.pem
// there); the planner has the CRL that lists agent_1, so the handshake fails and agent_1
// gets nothing, while agent_2 still does.
TEST_F(SecureDds, RevokedIdentityOnAnOldFolderGetsNothingFromAPeerWithTheCrl) {
  const std::string stolen = tmp_ / "stolen";
  copy_folder(dir_, stolen);
  coflow::security::revoke(dir_, "agent_1");
  ASSERT_TRUE(std::filesystem::exists(dir_ + "/crl.pem"));
  Participant planner(participant_options(dir_, "planner"));
  Participant thief(participant_options(stolen, "agent_1"));  // its own checks pass
  Participant agent2(participant_options(dir_, "agent_2"));
  Waiter w;
  Writer<SetpointTopic> setpoint_w(planner, cdds::kSetpointTopic);
  Reader<SetpointTopic> thief_r(thief, cdds::kSetpointTopic, &w);
  Reader<SetpointTopic> agent2_r(agent2, cdds::kSetpointTopic, &w);
  ASSERT_TRUE(setpoint_w.wait_matched(1, kBound, w));
  ASSERT_TRUE(publish_until_taken(setpoint_w, agent2_r, setpoint(11), w,
                                  [](const msg::CentroidSetpoint& s) { return s.step() == 11; }));
  EXPECT_EQ(thief_r.matched(), 0);
  EXPECT_EQ(thief_r.stats().samples.load(), 0u);
  msg::CentroidSetpoint leaked;
  EXPECT_FALSE(thief_r.take(leaked));
  EXPECT_EQ(setpoint_w.matched(), 1) << "agent_2 only";
}

// Writer / reader creation on one topic: true when Fast DDS's access control allowed it.
template <class TopicT>
bool can_write(Participant& p, const TopicT& t) {
  try {
    Writer<TopicT> w(p, t);
    return true;
  } catch (const DdsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("refused by the permissions of identity '" + p.security_identity() + "'"),
              std::string::npos)
        << what;
    return false;
  }
}
template <class TopicT>
bool can_read(Participant& p, const TopicT& t) {
  try {
    Reader<TopicT> r(p, t);
    return true;
  } catch (const DdsError&) {
    return false;
  }
}

template <class F>
void for_each_topic(F&& f) {
  f(cdds::kClockTopic);
  f(cdds::kMocapPoseTopic.of(1));  // one per body or agent: any id is granted alike
  f(cdds::kOnboardTopic.of(1));
  f(cdds::kObstacleTopic);
  f(cdds::kSetpointTopic);
  f(cdds::kPathTopic);
  f(cdds::kMissionTopic);
  f(cdds::kAgentStateTopic.of(1));
  f(cdds::kCommandTopic.of(1));
  f(cdds::kTruthTopic);
}

bool listed(const std::vector<std::string_view>& v, std::string_view name) {
  return std::find(v.begin(), v.end(), name) != v.end();
}

// Least privilege, enforced by Fast DDS itself: every identity may create exactly the
// writers and readers of its row in coflow::security::grants_for, on every topic.
TEST_F(SecureDds, PermissionsEnforceTheTableForEveryRoleAndTopic) {
  for (const char* id :
       {"planner", "agent_1", "sim", "mocap_bridge", "px4_bridge_1", "arm_bridge_1", "operator"}) {
    const auto role = coflow::security::role_of(id);
    ASSERT_TRUE(role.has_value()) << id;
    const auto grants = coflow::security::grants_for(*role);
    Participant p(participant_options(dir_, id));
    int allowed = 0;
    for_each_topic([&](const auto& topic) {
      const bool w = can_write(p, topic);
      const bool r = can_read(p, topic);
      EXPECT_EQ(w, listed(grants.publish, topic.info.name)) << id << " writes " << topic.info.name;
      EXPECT_EQ(r, listed(grants.subscribe, topic.info.name)) << id << " reads " << topic.info.name;
      allowed += (w ? 1 : 0) + (r ? 1 : 0);
    });
    EXPECT_GT(allowed, 0) << id;
  }
}

TEST_F(SecureDds, OperatorPublishesMissionsButItsSetpointWriterIsRefused) {
  Participant op(participant_options(dir_, "operator"));
  EXPECT_NO_THROW(Writer<MissionTopic>(op, cdds::kMissionTopic));
  try {
    Writer<SetpointTopic> w(op, cdds::kSetpointTopic);
    FAIL() << "the operator made a setpoint writer";
  } catch (const DdsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot create a writer for " + op.full_name(cdds::kSetpointTopic.info)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("identity 'operator'"), std::string::npos) << what;
    EXPECT_NE(what.find(identity_file(dir_, "operator", "permissions.p7s")), std::string::npos)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

TEST_F(SecureDds, AgentCannotPublishSetpointsOrMissions) {
  Participant agent(participant_options(dir_, "agent_1"));
  EXPECT_THROW(Writer<SetpointTopic>(agent, cdds::kSetpointTopic), DdsError);
  EXPECT_THROW(Writer<MissionTopic>(agent, cdds::kMissionTopic), DdsError);
  EXPECT_NO_THROW(Writer<decltype(cdds::kCommandTopic)>(agent, cdds::kCommandTopic.of(1)));
}

// GIVEN agent_1's key in a thief's hands (or a confused process) WHEN it tries to command
// aircraft 2 or read its onboard state, or px4_bridge_1's to report aircraft 2's state, or
// arm_bridge_1's its arm THEN Fast DDS refuses the endpoint: permissions grant each aircraft's
// processes its own instances of the per-aircraft topics only; their own still work.
TEST_F(SecureDds, AnAircraftsKeyReachesOnlyItsOwnAircraftsTopics) {
  using CommandTopic = decltype(cdds::kCommandTopic);
  using OnboardTopic = decltype(cdds::kOnboardTopic);
  using ArmStateTopic = decltype(cdds::kArmStateTopic);
  Participant agent(participant_options(dir_, "agent_1"));
  EXPECT_THROW(Writer<CommandTopic>(agent, cdds::kCommandTopic.of(2)), DdsError);
  EXPECT_THROW(Reader<OnboardTopic>(agent, cdds::kOnboardTopic.of(2)), DdsError);
  EXPECT_NO_THROW(Writer<CommandTopic>(agent, cdds::kCommandTopic.of(1)));
  EXPECT_NO_THROW(Reader<OnboardTopic>(agent, cdds::kOnboardTopic.of(1)));
  Participant px4(participant_options(dir_, "px4_bridge_1"));
  EXPECT_THROW(Writer<OnboardTopic>(px4, cdds::kOnboardTopic.of(2)), DdsError);
  EXPECT_THROW(Reader<CommandTopic>(px4, cdds::kCommandTopic.of(2)), DdsError);
  EXPECT_NO_THROW(Writer<OnboardTopic>(px4, cdds::kOnboardTopic.of(1)));
  Participant arm(participant_options(dir_, "arm_bridge_1"));
  EXPECT_THROW(Writer<ArmStateTopic>(arm, cdds::kArmStateTopic.of(2)), DdsError);
  EXPECT_NO_THROW(Writer<ArmStateTopic>(arm, cdds::kArmStateTopic.of(1)));
  // The simulator stands in for every aircraft's flight controller: all of them.
  Participant sim(participant_options(dir_, "sim"));
  EXPECT_NO_THROW(Writer<OnboardTopic>(sim, cdds::kOnboardTopic.of(2)));
  EXPECT_NO_THROW(Reader<CommandTopic>(sim, cdds::kCommandTopic.of(2)));
}

// GIVEN a stolen agent_1 key WHEN it tries to report agent 2's state THEN Fast DDS refuses the
// writer; it still reads every peer's state (the formation needs them) and writes its own. The
// planner reads them all.
TEST_F(SecureDds, AStolenAgentKeyCannotSpeakForAnotherAgent) {
  using StateTopic = decltype(cdds::kAgentStateTopic);
  Participant agent(participant_options(dir_, "agent_1"));
  EXPECT_THROW(Writer<StateTopic>(agent, cdds::kAgentStateTopic.of(2)), DdsError);
  EXPECT_NO_THROW(Writer<StateTopic>(agent, cdds::kAgentStateTopic.of(1)));
  EXPECT_NO_THROW(Reader<StateTopic>(agent, cdds::kAgentStateTopic.of(2)));
  Participant planner(participant_options(dir_, "planner"));
  EXPECT_NO_THROW(Reader<StateTopic>(planner, cdds::kAgentStateTopic.of(2)));
  EXPECT_THROW(Writer<StateTopic>(planner, cdds::kAgentStateTopic.of(2)), DdsError);
}

// The guard against running plain by accident: the participant's GUID prefix is the one
// PKI-DH derives from its certificate.
TEST_F(SecureDds, SecureParticipantCarriesTheGuidPrefixOfItsCertificate) {
  Participant agent(participant_options(dir_, "agent_2"));
  const auto expected = cdds::expected_guid_prefix(identity_file(dir_, "agent_2", "cert.pem"));
  const auto& prefix = agent.get().guid().guidPrefix.value;
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), prefix));
  EXPECT_EQ(prefix[0] & 0x80, 0x80);
  Participant plain(participant_options());
  EXPECT_FALSE(std::equal(expected.begin(), expected.end(), plain.get().guid().guidPrefix.value));
}

TEST_F(SecureDds, IdentityDefaultsToTheProcessNameWithoutCoflowPrefix) {
  EXPECT_EQ(cdds::default_identity("coflow_agent_2"), "agent_2");
  EXPECT_EQ(cdds::default_identity("coflow_sim"), "sim");
  cdds::ParticipantOptions o = participant_options(dir_);
  o.name = "coflow_planner";
  Participant p(o);
  EXPECT_EQ(p.security_identity(), "planner");
}

}  // namespace
