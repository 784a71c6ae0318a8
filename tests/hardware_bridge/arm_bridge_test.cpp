// coflow_arm_bridge as a process against an emulated servo bus on a pseudo-terminal: the
// agent's joint commands become goal positions (joint limits enforced before sending), present
// positions become coflow/agent/arm_state, and a wrong CRC, a malformed reply, time-outs and a
// servo that stops answering are dropped, counted and reported in the state's health and
// hardware_faults (which the PX4 bridge folds into the agent's onboard state).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coflow/dds/endpoints.hpp"
#include "coflow/dds/participant.hpp"
#include "coflow/dds/topics.hpp"
#include "coflow/testing/support.hpp"
#include "servo_emulator.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using coflow::testing::Child;
using coflow::testing::ServoEmulator;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ArmBridgeBench {
 public:
  ArmBridgeBench() : emulator_({11, 12}, 1020) {
    emulator_.set(11, 132, 2048, 4);
    emulator_.set(12, 132, 2048, 4);
    out_ = fs::temp_directory_path() / ("coflow_arm_bridge_" + std::to_string(getpid()));
    fs::remove_all(out_);
    fs::create_directories(out_);
    const fs::path scenario = out_ / "scenario.yaml";
    // 0.5 s reply time-out: the emulator thread shares two loaded cores (dynamixel_bus_test).
    std::ofstream(scenario) << slurp(fs::path(COFLOW_SOURCE_DIR) / "tests/system/short_hop.yaml")
                            << "arm_servos:\n  port: " << emulator_.slave_path()
                            << "\n  baud: 1000000\n  model: xm430_w350\n  ids: [11, 12]\n"
                            << "  direction: [1, -1]\n  reply_timeout: 0.5\n  max_missed: 3\n";
    coflow::dds::ParticipantOptions o;
    o.domain_id = coflow::testing::test_domain_id();
    o.topic_prefix = coflow::testing::unique_topic_prefix() + "arm/";
    o.delivery = coflow::dds::Delivery::kLatestValue;  // as the wall-clock bridge's streams
    participant_ = std::make_unique<coflow::dds::Participant>(o);
    command_w_ = std::make_unique<coflow::dds::Writer<decltype(coflow::dds::kCommandTopic)>>(
        *participant_, coflow::dds::kCommandTopic.of(1));
    state_r_ = std::make_unique<coflow::dds::Reader<decltype(coflow::dds::kArmStateTopic)>>(
        *participant_, coflow::dds::kArmStateTopic.of(1), &waiter_);
    bridge_ = std::make_unique<Child>(
        coflow::testing::binary("hardware_bridge/dynamixel/node/coflow_arm_bridge"),
        std::vector<std::string>{"--id", "1", "--scenario", scenario.string(), "--clock", "wall",
                                 "--out", out_.string(), "--domain", std::to_string(o.domain_id),
                                 "--topic-prefix", o.topic_prefix});
  }
  ~ArmBridgeBench() {
    bridge_.reset();
    if (!::testing::Test::HasFailure()) fs::remove_all(out_);
  }

  // Publishes the joint command and takes arm states until `pred` holds for one (bounded).
  bool command_until(const std::array<double, 2>& q,
                     const std::function<bool(const coflow::msg::OnboardState&)>& pred,
                     std::chrono::seconds timeout) {
    coflow::msg::ActuatorCommand c;
    c.agent_id(1);
    c.joint_count(2);
    c.joint_command_rad()[0] = q[0];
    c.joint_command_rad()[1] = q[1];
    c.rotor_count(4);
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      const auto seen = waiter_.generation();
      c.step(c.step() + 1);
      command_w_->write(c);
      coflow::msg::OnboardState s;
      while (state_r_->take(s)) {
        ++states_;
        last_ = s;
        if (pred(s)) return true;
      }
      waiter_.wait_until(seen, std::chrono::steady_clock::now() + 20ms);
    }
    return false;
  }

  ServoEmulator& emulator() { return emulator_; }
  Child& bridge() { return *bridge_; }
  const coflow::msg::OnboardState& last() const { return last_; }
  nlohmann::json summary() const {
    std::ifstream in(out_ / "coflow_arm_bridge_1_summary.json");
    return nlohmann::json::parse(in, nullptr, false);
  }

 private:
  ServoEmulator emulator_;
  fs::path out_;
  coflow::dds::Waiter waiter_;
  std::unique_ptr<coflow::dds::Participant> participant_;
  std::unique_ptr<coflow::dds::Writer<decltype(coflow::dds::kCommandTopic)>> command_w_;
  std::unique_ptr<coflow::dds::Reader<decltype(coflow::dds::kArmStateTopic)>> state_r_;
  std::unique_ptr<Child> bridge_;
  coflow::msg::OnboardState last_;
  std::uint64_t states_{0};
};

constexpr std::int32_t ticks(double rad, int direction) {
  return 2048 + static_cast<std::int32_t>(direction * rad * 4096.0 / (2.0 * M_PI) +
                                          (rad * direction >= 0 ? 0.5 : -0.5));
}

TEST(ArmBridgeProcess, GoalsPositionsAndEveryBadReplyReachTheHealth) {
  ArmBridgeBench b;
  // Normal cycle: goals out (joint 1 within its limits), positions in, health OK.
  b.emulator().set(11, 132, static_cast<std::uint32_t>(2048 + 512), 4);  // +pi/4
  b.emulator().set(12, 132, static_cast<std::uint32_t>(2048 + 256), 4);  // direction -1: -pi/8
  ASSERT_TRUE(b.command_until(
      {0.5, -0.3},
      [&](const coflow::msg::OnboardState& s) {
        return s.health() == coflow::msg::HEALTH_OK && s.joint_count() == 2 &&
               std::fabs(s.joints_rad()[0] - M_PI / 4) < 1e-9 &&
               std::fabs(s.joints_rad()[1] + M_PI / 8) < 1e-9 &&
               static_cast<std::int32_t>(b.emulator().get(11, 116, 4)) == ticks(0.5, 1);
      },
      20s))
      << "goal " << b.emulator().get(11, 116, 4) << ", health "
      << static_cast<int>(b.last().health());
  EXPECT_EQ(static_cast<std::int32_t>(b.emulator().get(12, 116, 4)), ticks(-0.3, -1));
  // A joint command past the joint limit is clamped before it is sent.
  ASSERT_TRUE(b.command_until(
      {50.0, -0.3},
      [&](const coflow::msg::OnboardState&) {
        return static_cast<std::int32_t>(b.emulator().get(11, 116, 4)) != ticks(0.5, 1);
      },
      20s));
  const auto clamped = static_cast<std::int32_t>(b.emulator().get(11, 116, 4));
  EXPECT_GT(clamped, 2048);
  EXPECT_LT(clamped, 4096) << "a goal outside the servo's range went out";
  // A wrong CRC, then a malformed reply: dropped, counted, flagged in hardware_faults.
  // Each waits for a state flagged after the emulator has handled at least one more
  // instruction (the sync read whose reply it spoiled): a reply dropped earlier for another
  // reason on a loaded machine (a late one) must not stand in for it.
  std::uint64_t handled = 0;
  auto dropped_flag = [&](const coflow::msg::OnboardState& s) {
    return b.emulator().instructions() >= handled + 1 &&
           (s.hardware_faults() & coflow::msg::HW_FAULT_SERVO_REPLY_DROPPED) != 0;
  };
  handled = b.emulator().instructions();
  b.emulator().corrupt_crc(11, 1);
  ASSERT_TRUE(b.command_until({0.5, -0.3}, dropped_flag, 20s));
  handled = b.emulator().instructions();
  b.emulator().malformed(12, 1);
  ASSERT_TRUE(b.command_until({0.5, -0.3}, dropped_flag, 20s));
  // A servo that stops answering: time-outs, then HEALTH_FAULT with SERVO_NOT_ANSWERING.
  b.emulator().mute(12, true);
  ASSERT_TRUE(b.command_until(
      {0.5, -0.3},
      [](const coflow::msg::OnboardState& s) {
        return s.health() == coflow::msg::HEALTH_FAULT &&
               (s.hardware_faults() & coflow::msg::HW_FAULT_SERVO_NOT_ANSWERING) != 0;
      },
      30s));
  // ... and back to OK once it answers again.
  b.emulator().mute(12, false);
  ASSERT_TRUE(b.command_until(
      {0.5, -0.3},
      [](const coflow::msg::OnboardState& s) { return s.health() == coflow::msg::HEALTH_OK; },
      30s));
  b.bridge().signal(SIGINT);
  const auto code = b.bridge().wait_exit(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  const nlohmann::json s = b.summary();
  ASSERT_TRUE(s.is_object());
  EXPECT_GE(s["servos"][0].value("bad_crc", 0), 1);
  EXPECT_GE(s["servos"][1].value("malformed", 0), 1);
  // Not answering after max_missed (3) misses in a row: time-outs, and the malformed reply
  // when it fell into the same run.
  EXPECT_GE(s["servos"][1].value("timeouts", 0), 2);
  EXPECT_GE(s.value("joints_clamped", 0), 1);
  EXPECT_GE(s.value("fault_cycles", 0), 1);
  EXPECT_TRUE(s["servos"][1].value("answering", false));
}

TEST(ArmBridgeProcess, NoArmServosSectionIsExitTwo) {
  const fs::path scenario = fs::path(COFLOW_SOURCE_DIR) / "tests/system/short_hop.yaml";
  Child c(coflow::testing::binary("hardware_bridge/dynamixel/node/coflow_arm_bridge"),
          {"--id", "1", "--scenario", scenario.string(), "--clock", "wall", "--domain",
           std::to_string(coflow::testing::test_domain_id())});
  const auto code = c.wait_exit(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
}

}  // namespace
