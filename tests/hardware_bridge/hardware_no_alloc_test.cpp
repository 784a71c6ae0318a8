// GIVEN constructed hardware cores WHEN they run their per-cycle work (the bridge's arming
// step, setpoints in both modes, odometry checks and conversion, the land detector, the
// stand-in; the Dynamixel encoder, parser and joint conversion) THEN nothing is allocated.
#include <gtest/gtest.h>

#include "coflow/dynamixel/arm_servos.hpp"
#include "coflow/dynamixel/packet.hpp"
#include "coflow/px4/land_detector.hpp"
#include "coflow/px4/motor_map.hpp"
#include "coflow/px4/odometry.hpp"
#include "coflow/px4/offboard_arming.hpp"
#include "coflow/px4/setpoints.hpp"
#include "coflow/px4_standin/px4_standin.hpp"
#include "coflow/testing/malloc_counter.hpp"

namespace {

using namespace coflow;

TEST(HardwareNoAllocation, PerCycleWorkAllocatesNothing) {
  scenario::Manipulator m;
  const vehicle::RotorParams rotors = vehicle::rotor_params_from(m);
  const px4::MotorMapResult map =
      px4::make_motor_map(rotors, px4::with_reversed_spins(px4::px4_default_geometry(m.airframe)));
  ASSERT_EQ(map.error, px4::MotorMapError::kNone);
  const px4::SetpointBuilder builder(rotors, map.map);
  px4::OffboardArming arming;
  px4::ArmingInputs in;
  in.status_seen = in.odometry_seen = in.command_seen = true;
  in.status.pre_flight_checks_pass = true;
  px4::LandDetector land;
  sim::Px4StandIn standin;
  px4::OnboardEstimate e;
  e.position_m = {1.0, 2.0, 1.0};
  const px4::Px4Odometry odom = px4::from_onboard(e, 1);

  dynamixel::ArmServoConfig c;
  c.port = "/dev/null";
  c.model = dynamixel::find_model("xm430_w350");
  c.joint_count = 2;
  c.ids = {1, 2};
  c.zero_ticks = {2048, 2048};
  c.direction = {1, 1};
  c.joint_min_rad = {-1.0, -1.0};
  c.joint_max_rad = {1.0, 1.0};
  const dynamixel::JointServoMap joints(c);
  dynamixel::PacketParser parser;
  std::array<std::uint8_t, dynamixel::kMaxPacketBytes> wire{};

  if (!coflow::testing::malloc_counter_available())
    GTEST_SKIP() << "no allocation counter in sanitizer builds";
  coflow::testing::arm_malloc_counter();
  double sum = 0.0;
  for (int tick = 0; tick < 400; ++tick) {
    const std::int64_t t = (tick + 1) * 10'000'000LL;
    in.now_ns = in.status_rx_ns = in.odometry_rx_ns = in.command_rx_ns = t;
    if (tick == 200) in.request = {true, 1, px4::OperatorCommand::kArm, t};
    in.status = standin.status(t);
    const px4::ArmingOutput out = arming.step(in);
    if (out.stream_offboard_mode)
      standin.on_offboard_control_mode(t, px4::offboard_flags(px4::ControlMode::kDirectActuator));
    if (out.send == px4::Px4Request::kSetOffboard) {
      px4::Px4Command cmd;
      cmd.command = px4::cmd::kDoSetMode;
      cmd.param1 = px4::cmd::kBaseModeCustomEnabled;
      cmd.param2 = px4::cmd::kMainModeOffboard;
      standin.on_vehicle_command(t, cmd);
    }
    standin.step(t, false);
    const double omega[4] = {500.0 + tick, 510.0, 520.0, 530.0};
    if (builder.invalid_reason(omega, 4) == nullptr) {
      sum += static_cast<double>(builder.motors(omega).control[0]);
      sum -= static_cast<double>(builder.thrust_torque(omega).thrust_frd[2]);  // < 0: lift
    }
    if (px4::invalid_reason(odom) == nullptr) {
      const px4::OnboardEstimate est = px4::to_onboard(odom);
      sum += land.update(t, est.position_m, est.velocity_mps) ? 1.0 : 0.0;
    }
    const double q[2] = {0.001 * tick, -0.5};
    std::int32_t ticks[2];
    joints.goal_ticks(q, ticks);
    std::uint8_t data[8];
    dynamixel::write_le(static_cast<std::uint32_t>(ticks[0]), data, 4);
    dynamixel::write_le(static_cast<std::uint32_t>(ticks[1]), data + 4, 4);
    const std::size_t n = dynamixel::encode(
        dynamixel::make_sync_write(116, 4, c.ids.data(), data, 2), wire.data(), wire.size());
    parser.feed(wire.data(), n);
    dynamixel::Packet p;
    while (parser.poll(p) != dynamixel::PollResult::kNeedMore) sum += p.param_count;
  }
  EXPECT_EQ(coflow::testing::disarm_malloc_counter(), 0);
  EXPECT_GT(sum, 0.0);  // the loop did real work (every term is >= 0)
  EXPECT_EQ(parser.counters().packets, 400U);
}

}  // namespace
