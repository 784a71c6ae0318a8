// Real processes with --security: the coflow tools (operator identity) and a coflow
// process (planner) against secure participants of this test, and their one-line exit 2
// on a bad security folder.
#include <signal.h>

#include <filesystem>

#include "security_support.hpp"

namespace {

using namespace std::chrono_literals;
using namespace coflow::testing;
namespace cdds = coflow::dds;
namespace msg = coflow::msg;
namespace fs = std::filesystem;

class SecureProcesses : public ::testing::Test {
 protected:
  void SetUp() override { security_init(dir_); }
  std::vector<std::string> dds_args(const std::string& dir) {
    return {"--domain",       std::to_string(test_domain_id()),
            "--topic-prefix", unique_topic_prefix(),
            "--security",     dir};
  }
  TempDir tmp_;
  std::string dir_ = tmp_ / "keys";
  ShmJanitor janitor_;
};

TEST_F(SecureProcesses, CoflowMissionAsOperatorReachesASecurePlanner) {
  cdds::Participant planner(participant_options(dir_, "planner"));
  cdds::Waiter w;
  cdds::Reader<decltype(cdds::kMissionTopic)> mission_r(planner, cdds::kMissionTopic, &w);
  std::vector<std::string> args = {"mission", "hold", "--expect", "1", "--timeout", "20"};
  for (const auto& a : dds_args(dir_)) args.push_back(a);
  Child tool(coflow_binary(), args);
  msg::Mission m;
  bool held = false;
  EXPECT_TRUE(wait_until(w, 30s, [&] {
    while (mission_r.take(m)) held = held || m.command() == msg::MISSION_HOLD;
    return held;
  }));
  EXPECT_EQ(tool.wait_exit(30s).value_or(-1), 0) << joined(tool.lines());
  EXPECT_NE(joined(tool.lines()).find("all acknowledged"), std::string::npos)
      << joined(tool.lines());
}

TEST_F(SecureProcesses, CoflowTopicEchoAsOperatorReadsASecureSetpoint) {
  Child peer(binary("tests/security/security_peer"),
             {"--domain", std::to_string(test_domain_id()), "--prefix", unique_topic_prefix(),
              "--x", "6.5", "--security", dir_, "--identity", "planner"});
  ASSERT_TRUE(peer.wait_for_line("ready secure=1", 30s)) << joined(peer.lines());
  // --wait: secure discovery (handshakes) can take longer than the default wait for a
  // publisher on a loaded machine; the test is about what is read, not how soon.
  std::vector<std::string> args = {
      "topic", "echo", "coflow/planner/setpoint", "-n", "1", "--duration", "30", "--wait", "25"};
  for (const auto& a : dds_args(dir_)) args.push_back(a);
  const CommandResult echo = run_command(coflow_binary(), args, 40s);
  EXPECT_EQ(echo.exit_code, 0);
  EXPECT_NE(joined(echo.lines).find("position_m: [6.5"), std::string::npos) << joined(echo.lines);
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait_exit(10s).value_or(-1), 0);
}

TEST_F(SecureProcesses, ABadFolderIsExitTwoWithOneLineNamingTheFile) {
  // Tampered governance, as coflow mission (operator) sees it.
  const std::string g = dir_ + "/governance.p7s";
  std::string text = read_all(g);
  text.replace(text.find("ENCRYPT"), 7, "NONE");
  write_all(g, text);
  std::vector<std::string> args = {"mission", "abort", "--expect", "1", "--timeout", "5"};
  for (const auto& a : dds_args(dir_)) args.push_back(a);
  const CommandResult mission = run_command(coflow_binary(), args);
  EXPECT_EQ(mission.exit_code, 2) << joined(mission.lines);
  ASSERT_EQ(mission.lines.size(), 1u) << joined(mission.lines);
  EXPECT_NE(mission.lines[0].find(g), std::string::npos) << mission.lines[0];

  // A process (the planner, through NodeContext's --security) whose certificate is gone.
  TempDir other;
  security_init(other / "keys");
  const std::string cert = identity_file(other / "keys", "planner", "cert.pem");
  fs::remove(cert);
  std::vector<std::string> pargs = {
      "--scenario", std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml"};
  for (const auto& a : dds_args(other / "keys")) pargs.push_back(a);
  const CommandResult planner = run_command(binary("planner/node/coflow_planner"), pargs);
  EXPECT_EQ(planner.exit_code, 2) << joined(planner.lines);
  ASSERT_EQ(planner.lines.size(), 1u) << joined(planner.lines);
  EXPECT_NE(planner.lines[0].find(cert + ": missing"), std::string::npos) << planner.lines[0];
}

}  // namespace
