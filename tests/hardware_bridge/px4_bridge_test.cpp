// coflow_px4_bridge as a process, with this test playing PX4 (its topics, type names and QoS,
// release 1.16, namespace uav_1) and the agent: bad options are exit 2; a NaN or out-of-range
// odometry sample never reaches coflow/agent/onboard and is counted; an operator's arm request
// with stale odometry is refused and nothing is sent to PX4; with fresh odometry the same
// request switches PX4 to offboard; `coflow mission arm` reports the refusal (exit 1, reason).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "coflow/dds/endpoints.hpp"
#include "coflow/dds/participant.hpp"
#include "coflow/dds/topics.hpp"
#include "coflow/px4/constants.hpp"
#include "coflow/px4/io/convert.hpp"
#include "coflow/px4/io/topics.hpp"
#include "coflow/px4/odometry.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/testing/support.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using coflow::testing::Child;
namespace px4 = coflow::px4;
namespace io = coflow::px4::io;
using W = io::Wire<px4::Release::kV1_16>;
using P = io::Px4Topics<px4::Release::kV1_16>;

std::string short_hop() {
  return (fs::path(COFLOW_SOURCE_DIR) / "tests/system/short_hop.yaml").string();
}

int exit_code_of(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"--id", "1", "--scenario", short_hop(), "--clock", "wall"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child c(coflow::testing::binary("hardware_bridge/px4/node/coflow_px4_bridge"), args);
  const auto code = c.wait_exit(20s);
  return code ? *code : -1;
}

TEST(Px4BridgeProcess, UnknownReleaseNamespaceOrModeIsExitTwo) {
  EXPECT_EQ(exit_code_of({"--px4-release", "1.13"}), 2);
  EXPECT_EQ(exit_code_of({"--px4-release", "banana"}), 2);
  EXPECT_EQ(exit_code_of({"--px4-release", "1.16", "--namespace", "9uav"}), 2);
  EXPECT_EQ(exit_code_of({"--px4-release", "1.16", "--namespace", "uav/1"}), 2);
  EXPECT_EQ(exit_code_of({"--px4-release", "1.16", "--mode", "attitude"}), 2);
  EXPECT_EQ(exit_code_of({"--px4-release", "1.14", "--mode", "actuator_motors"}),
            2);                                          // 1.14 has no direct actuator
  EXPECT_EQ(exit_code_of({"--namespace", "uav_1"}), 2);  // no release
}

// GIVEN no release WHEN asked for --version (as coflow launch's pre-flight asks every binary)
// THEN it answers like every coflow process, not with "--px4-release: required".
TEST(Px4BridgeProcess, VersionNeedsNoRelease) {
  Child c(coflow::testing::binary("hardware_bridge/px4/node/coflow_px4_bridge"), {"--version"});
  const auto code = c.wait_exit(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

class Px4Bench {
 public:
  Px4Bench()
      : out_(fs::temp_directory_path() / ("coflow_px4_bridge_" + std::to_string(getpid()))),
        participant_(options()),
        odometry_w_(participant_, P::VehicleOdometry::in("uav_1")),
        status_w_(participant_, P::VehicleStatus::in("uav_1")),
        command_r_(participant_, P::VehicleCommand::in("uav_1"), &waiter_),
        mode_r_(participant_, P::OffboardControlMode::in("uav_1"), &waiter_),
        motors_r_(participant_, P::ActuatorMotors::in("uav_1"), &waiter_),
        agent_w_(participant_, coflow::dds::kCommandTopic.of(1)),
        arm_w_(participant_, coflow::dds::kArmStateTopic.of(1)),
        mission_w_(participant_, coflow::dds::kMissionTopic),
        onboard_r_(participant_, coflow::dds::kOnboardTopic.of(1), &waiter_) {
    fs::remove_all(out_);
    fs::create_directories(out_);
    bridge_ = std::make_unique<Child>(
        coflow::testing::binary("hardware_bridge/px4/node/coflow_px4_bridge"),
        std::vector<std::string>{"--id", "1", "--scenario", short_hop(), "--clock", "wall", "--out",
                                 out_.string(), "--domain", std::to_string(o_.domain_id),
                                 "--topic-prefix", o_.topic_prefix, "--px4-release", "1.16",
                                 "--mode", "actuator_motors", "--namespace", "uav_1"});
  }
  ~Px4Bench() {
    bridge_.reset();
    if (!::testing::Test::HasFailure()) fs::remove_all(out_);
  }

  // One cycle of PX4 and agent: status, odometry (unless `odometry` is false), agent command.
  void cycle(bool odometry, const px4::Px4Odometry& o) {
    const auto us = static_cast<std::uint64_t>(coflow::runtime::WallClock().now_ns() / 1000);
    px4::Px4Status s;
    s.timestamp_us = us;
    s.arming = px4::ArmingState::kDisarmed;
    s.nav_state = px4::nav::kPosition;
    s.pre_flight_checks_pass = true;
    W::VehicleStatus sm;
    io::from_core(s, sm);
    status_w_.write(sm);
    if (odometry) {
      W::VehicleOdometry om;
      io::from_core(o, om);
      odometry_w_.write(om);
    }
    coflow::msg::ActuatorCommand c;
    c.agent_id(1);
    c.rotor_count(4);
    for (int k = 0; k < 4; ++k) c.rotor_speed_rad_s()[static_cast<std::size_t>(k)] = 600.0;
    c.health(coflow::msg::HEALTH_OK);
    agent_w_.write(c);
    // The arm bridge's part: two joints and the servo bus's health.
    coflow::msg::OnboardState a;
    a.agent_id(1);
    a.orientation().w(1.0);
    a.joint_count(2);
    a.joints_rad()[0] = 0.25;
    a.joints_rad()[1] = -0.5;
    a.health(arm_health_);
    a.hardware_faults(arm_faults_);
    arm_w_.write(a);
  }
  std::uint8_t arm_health_{coflow::msg::HEALTH_OK};
  std::uint32_t arm_faults_{0};

  // Runs cycles every 10 ms for `duration` (or until `stop` says so), taking what the bridge
  // sends; returns whether `stop` held.
  template <class Stop>
  bool run(std::chrono::milliseconds duration, bool odometry, const px4::Px4Odometry& o,
           Stop stop) {
    const auto until = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < until) {
      const auto seen = waiter_.generation();
      cycle(odometry, o);
      take();
      if (stop()) return true;
      waiter_.wait_until(seen, std::chrono::steady_clock::now() + 10ms);
    }
    take();
    return stop();
  }

  void take() {
    coflow::msg::OnboardState s;
    while (onboard_r_.take(s)) {
      onboard_.push_back(s);
    }
    W::VehicleCommand c;
    while (command_r_.take(c)) commands_.push_back(c.command_());
    W::OffboardControlMode m;
    while (mode_r_.take(m)) ++modes_;
  }

  void mission(std::uint8_t command) {
    coflow::msg::Mission m;
    m.sequence_number(++sequence_);
    m.sample_time_ns(static_cast<std::uint64_t>(coflow::runtime::WallClock().now_ns()));
    m.command(command);
    mission_w_.write(m);
  }

  std::vector<coflow::msg::OnboardState> onboard_;
  std::vector<std::uint32_t> commands_;
  std::uint64_t modes_{0};
  Child& bridge() { return *bridge_; }
  const coflow::dds::ParticipantOptions& dds() const { return o_; }
  nlohmann::json summary() const {
    std::ifstream in(out_ / "coflow_px4_bridge_1_summary.json");
    return nlohmann::json::parse(in, nullptr, false);
  }

 private:
  coflow::dds::ParticipantOptions options() {
    o_.domain_id = coflow::testing::test_domain_id();
    o_.topic_prefix = coflow::testing::unique_topic_prefix() + "px4b/";
    o_.delivery = coflow::dds::Delivery::kLatestValue;  // as the wall-clock bridge's streams
    return o_;
  }
  coflow::dds::ParticipantOptions o_;
  fs::path out_;
  coflow::dds::Waiter waiter_;
  coflow::dds::Participant participant_;
  coflow::dds::Writer<P::VehicleOdometry> odometry_w_;
  coflow::dds::Writer<P::VehicleStatus> status_w_;
  coflow::dds::Reader<P::VehicleCommand> command_r_;
  coflow::dds::Reader<P::OffboardControlMode> mode_r_;
  // PX4 reads the setpoints (the bridge arms nothing that does not).
  coflow::dds::Reader<P::ActuatorMotors> motors_r_;
  coflow::dds::Writer<decltype(coflow::dds::kCommandTopic)> agent_w_;
  coflow::dds::Writer<decltype(coflow::dds::kArmStateTopic)> arm_w_;
  coflow::dds::Writer<decltype(coflow::dds::kMissionTopic)> mission_w_;
  coflow::dds::Reader<decltype(coflow::dds::kOnboardTopic)> onboard_r_;
  std::unique_ptr<Child> bridge_;
  std::uint32_t sequence_{100};
};

px4::Px4Odometry odometry_at(const Eigen::Vector3d& enu_m) {
  px4::OnboardEstimate e;
  e.position_m = enu_m;
  return px4::from_onboard(
      e, static_cast<std::uint64_t>(coflow::runtime::WallClock().now_ns() / 1000));
}

TEST(Px4BridgeProcess, BadSamplesNeverReachTheAgentAndStaleOdometryNeverArms) {
  Px4Bench b;
  const Eigen::Vector3d where(1.0, 2.0, 0.5);  // ENU
  const px4::Px4Odometry good = odometry_at(where);
  // Good odometry becomes the onboard state in coflow's frames (NED x = ENU y).
  ASSERT_TRUE(b.run(20s, true, good, [&] {
    return !b.onboard_.empty() && std::fabs(b.onboard_.back().position_m().y() - 2.0) < 1e-5;
  })) << "no onboard state";
  EXPECT_NEAR(b.onboard_.back().position_m().x(), 1.0, 1e-5);
  EXPECT_NEAR(b.onboard_.back().position_m().z(), 0.5, 1e-5);
  ASSERT_TRUE(
      b.run(10s, true, good, [&] { return b.onboard_.back().health() == coflow::msg::HEALTH_OK; }))
      << "health " << static_cast<int>(b.onboard_.back().health()) << " faults "
      << b.onboard_.back().hardware_faults();
  // The arm's joints come from the arm bridge's state.
  ASSERT_EQ(b.onboard_.back().joint_count(), 2);
  EXPECT_DOUBLE_EQ(b.onboard_.back().joints_rad()[0], 0.25);
  EXPECT_DOUBLE_EQ(b.onboard_.back().joints_rad()[1], -0.5);
  EXPECT_TRUE(b.commands_.empty()) << "a command before the operator asked";
  // A servo that stops answering (the arm bridge's health) is the agent's onboard health.
  b.arm_health_ = coflow::msg::HEALTH_FAULT;
  b.arm_faults_ = coflow::msg::HW_FAULT_SERVO_NOT_ANSWERING;
  ASSERT_TRUE(b.run(10s, true, good, [&] {
    return b.onboard_.back().health() == coflow::msg::HEALTH_FAULT &&
           (b.onboard_.back().hardware_faults() & coflow::msg::HW_FAULT_SERVO_NOT_ANSWERING) != 0;
  }));
  b.arm_health_ = coflow::msg::HEALTH_OK;
  b.arm_faults_ = 0;
  ASSERT_TRUE(
      b.run(10s, true, good, [&] { return b.onboard_.back().health() == coflow::msg::HEALTH_OK; }));
  // NaN and out-of-range samples: dropped, counted, flagged; the agent keeps the good state.
  px4::Px4Odometry nan = good;
  nan.position[0] = std::numeric_limits<float>::quiet_NaN();
  px4::Px4Odometry far = good;
  far.position[2] = -1.0e5F;
  px4::Px4Odometry spin = good;
  spin.angular_velocity[0] = 100.0F;
  const std::size_t from = b.onboard_.size();
  for (const px4::Px4Odometry& bad : {nan, far, spin}) {
    // A good sample between: each bad one is flagged by a state of its own.
    b.run(100ms, true, good, [] { return false; });
    const std::size_t this_from = b.onboard_.size();
    ASSERT_TRUE(b.run(10s, true, bad, [&] {
      for (std::size_t i = this_from; i < b.onboard_.size(); ++i) {
        if ((b.onboard_[i].hardware_faults() & coflow::msg::HW_FAULT_PX4_SAMPLES_DROPPED) != 0)
          return true;
      }
      return false;
    }));
  }
  for (std::size_t i = from; i < b.onboard_.size(); ++i) {
    const auto& p = b.onboard_[i].position_m();
    ASSERT_TRUE(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
    EXPECT_NEAR(p.z(), 0.5, 1e-5) << "a bad sample reached the agent";
    EXPECT_LT(std::fabs(b.onboard_[i].angular_velocity_rad_s().x()), 1.0);
  }
  // Stale odometry (PX4 still reporting status, the agent still commanding): an arm request
  // after the proof-of-life warm-up is refused and nothing goes to PX4.
  const std::size_t lines = (b.bridge().drain(), b.bridge().lines().size());
  ASSERT_FALSE(b.run(2s, false, good, [] { return false; }));
  b.mission(coflow::msg::MISSION_ARM);
  ASSERT_TRUE(
      b.bridge().wait_for_line("REFUSED px4_bridge=1 odometry stale", 10s, lines).has_value());
  b.run(1s, false, good, [] { return false; });
  EXPECT_TRUE(b.commands_.empty()) << "a vehicle command with stale odometry";
  // The operator's `coflow mission arm` hears it (issue #26, item 5): the bridge's answer, not
  // only the delivery: exit 1 and the reason on one line.
  {
    Child m(coflow::testing::binary("tools/coflow"),
            {"mission", "arm", "--expect", "1", "--domain", std::to_string(b.dds().domain_id),
             "--topic-prefix", b.dds().topic_prefix, "--timeout", "10"});
    ASSERT_TRUE(b.run(30s, false, good, [&] { return !m.running(); }));
    const auto code = m.wait_exit(1s);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 1);
    bool reason = false;
    for (const std::string& l : m.lines())
      reason = reason ||
               l.find("coflow mission: arm refused by px4 bridge 1: odometry stale or invalid") !=
                   std::string::npos;
    EXPECT_TRUE(reason) << (m.lines().empty() ? "" : m.lines().back());
  }
  EXPECT_TRUE(b.commands_.empty());
  // Fresh odometry again: once the bridge says so (an onboard state without the stale flag,
  // healthy), the same kind of request switches PX4 to offboard.
  const std::size_t fresh_from = b.onboard_.size();
  ASSERT_TRUE(b.run(10s, true, good, [&] {
    for (std::size_t i = fresh_from; i < b.onboard_.size(); ++i) {
      if ((b.onboard_[i].hardware_faults() & coflow::msg::HW_FAULT_ODOMETRY_STALE) == 0 &&
          b.onboard_[i].health() == coflow::msg::HEALTH_OK)
        return true;
    }
    return false;
  })) << "the bridge never took the odometry as fresh again";
  b.mission(coflow::msg::MISSION_ARM);
  ASSERT_TRUE(b.run(10s, true, good, [&] { return !b.commands_.empty(); }));
  EXPECT_EQ(b.commands_.front(), px4::cmd::kDoSetMode);
  EXPECT_GT(b.modes_, 100U);  // OffboardControlMode streamed all along
  b.bridge().signal(SIGINT);
  ASSERT_TRUE(b.bridge().wait_exit(20s).has_value());
  const nlohmann::json s = b.summary();
  ASSERT_TRUE(s.is_object());
  EXPECT_GE(s.value("odometry_dropped", 0), 3);
  EXPECT_GE(s.value("requests_refused", 0), 1);
  EXPECT_EQ(s.value("incompatible_qos", 1), 0);
}

}  // namespace
