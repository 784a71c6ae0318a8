// VehicleOdometry checks and conversion to coflow's onboard estimate; VehicleStatus checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coflow/geometry/rotation.hpp"
#include "coflow/px4/odometry.hpp"
#include "coflow/px4/status.hpp"

namespace {

using namespace coflow::px4;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Px4Odometry good() {
  OnboardEstimate e;
  e.position_m = {1.0, 2.0, 1.5};
  e.velocity_mps = {0.5, -0.25, 0.1};
  e.orientation = Quaterniond(coflow::geometry::rotation_from_euler(0.1, -0.2, 0.7));
  e.angular_velocity_rad_s = {0.01, 0.02, 0.3};
  return from_onboard(e, 5000);
}

TEST(Px4Odometry, AGoodSampleRoundTripsThroughPx4Frames) {
  const Px4Odometry o = good();
  ASSERT_EQ(invalid_reason(o), nullptr);
  EXPECT_EQ(o.pose_frame, frame::kPoseNed);
  EXPECT_FLOAT_EQ(o.position[2], -1.5F);  // up is -down
  EXPECT_FLOAT_EQ(o.position[0], 2.0F);   // north = ENU y
  const OnboardEstimate e = to_onboard(o);
  EXPECT_TRUE(e.position_m.isApprox(Vector3d(1.0, 2.0, 1.5), 1e-6));
  EXPECT_TRUE(e.velocity_mps.isApprox(Vector3d(0.5, -0.25, 0.1), 1e-6));
  EXPECT_TRUE(e.angular_velocity_rad_s.isApprox(Vector3d(0.01, 0.02, 0.3), 1e-6));
  const Quaterniond q(coflow::geometry::rotation_from_euler(0.1, -0.2, 0.7));
  EXPECT_LT(e.orientation.angularDistance(q), 1e-6);
}

TEST(Px4Odometry, BodyFrameVelocityIsTurnedIntoTheWorld) {
  // Heading north (ENU yaw 90 deg = NED yaw 0), flying forward at 2 m/s in body FRD.
  OnboardEstimate e;
  e.orientation = Quaterniond(coflow::geometry::rotation_from_euler(0.0, 0.0, M_PI / 2.0));
  Px4Odometry o = from_onboard(e, 1);
  o.velocity_frame = frame::kVelocityBodyFrd;
  o.velocity = {2.0F, 0.0F, 0.0F};
  ASSERT_EQ(invalid_reason(o), nullptr);
  EXPECT_TRUE(to_onboard(o).velocity_mps.isApprox(Vector3d(0.0, 2.0, 0.0), 1e-6));
}

TEST(Px4Odometry, BadSamplesAreRejectedWithAReason) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    const char* what;
    void (*spoil)(Px4Odometry&);
  };
  const Case cases[] = {
      {"NaN position (PX4: invalid)", [](Px4Odometry& o) { o.position[1] = std::nanf(""); }},
      {"NaN q[0] (PX4: attitude invalid)", [](Px4Odometry& o) { o.q[0] = std::nanf(""); }},
      {"NaN velocity", [](Px4Odometry& o) { o.velocity[2] = std::nanf(""); }},
      {"infinite rate", [](Px4Odometry& o) { o.angular_velocity[0] = INFINITY; }},
      {"quaternion of norm 0.9",
       [](Px4Odometry& o) {
         for (float& v : o.q) v *= 0.9F;
       }},
      {"quaternion of zeros",
       [](Px4Odometry& o) {
         o.q = {0, 0, 0, 0};
       }},
      {"unknown pose frame", [](Px4Odometry& o) { o.pose_frame = frame::kPoseUnknown; }},
      {"pose frame 7", [](Px4Odometry& o) { o.pose_frame = 7; }},
      {"unknown velocity frame", [](Px4Odometry& o) { o.velocity_frame = 0; }},
      {"position 20 km away", [](Px4Odometry& o) { o.position[0] = 2.0e4F; }},
      {"100 m/s",
       [](Px4Odometry& o) {
         o.velocity = {100.0F, 0.0F, 0.0F};
       }},
      {"50 rad/s",
       [](Px4Odometry& o) {
         o.angular_velocity = {0.0F, 50.0F, 0.0F};
       }},
  };
  (void)nan;
  for (const Case& c : cases) {
    Px4Odometry o = good();
    c.spoil(o);
    EXPECT_NE(invalid_reason(o), nullptr) << c.what;
  }
}

TEST(Px4Status, NavStatesAreKnownPerRelease) {
  EXPECT_TRUE(known_nav_state(Release::kV1_14, nav::kOffboard));
  EXPECT_FALSE(known_nav_state(Release::kV1_14, nav::kPositionSlow));  // 1.15+
  EXPECT_TRUE(known_nav_state(Release::kV1_15, nav::kPositionSlow));
  EXPECT_FALSE(known_nav_state(Release::kV1_14, 23));
  EXPECT_TRUE(known_nav_state(Release::kV1_16, 30));
  EXPECT_FALSE(known_nav_state(Release::kV1_16, 31));
  for (std::uint8_t freed : {7, 8, 9, 11, 16})
    EXPECT_FALSE(known_nav_state(Release::kV1_15, freed));
  Px4Status s;
  s.nav_state = 99;
  EXPECT_NE(invalid_reason(Release::kV1_16, s), nullptr);
}

TEST(Px4Status, ModesPx4FliesItselfMapToCoflowsHealth) {
  Px4Status s;
  s.arming = ArmingState::kArmed;
  for (std::uint8_t n : {nav::kPosition, nav::kAltitude, nav::kAutoLoiter, nav::kManual}) {
    s.nav_state = n;
    EXPECT_EQ(health_when_px4_flies(s), health::kHold) << int{n};
  }
  for (std::uint8_t n : {nav::kAutoLand, nav::kDescend, nav::kAutoRtl, nav::kAutoPrecland}) {
    s.nav_state = n;
    EXPECT_EQ(health_when_px4_flies(s), health::kLanding) << int{n};
  }
  s.nav_state = nav::kTermination;
  EXPECT_EQ(health_when_px4_flies(s), health::kFault);
}

}  // namespace
