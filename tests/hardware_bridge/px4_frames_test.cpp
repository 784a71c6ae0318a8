// coflow ENU/FLU <-> PX4 NED/FRD: proper rotations, round trips, known attitudes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "coflow/geometry/rotation.hpp"
#include "coflow/px4/frames.hpp"

namespace {

using namespace coflow::px4;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kTol = 1e-12;  // double round-off on unit-size quantities

int property_cases() {
  const char* env = std::getenv("COFLOW_PROPERTY_CASES");
  return env != nullptr ? std::max(1, std::atoi(env)) : 500;
}

Quaterniond random_attitude(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

Quaterniond from_euler(double roll, double pitch, double yaw) {
  return Quaterniond(coflow::geometry::rotation_from_euler(roll, pitch, yaw));
}

TEST(Px4Frames, BothFrameChangesAreProperRotations) {
  for (const Eigen::Matrix3d* r : {&r_ned_enu(), &r_frd_flu()}) {
    EXPECT_NEAR(r->determinant(), 1.0, kTol) << "a reflection would flip handedness";
    EXPECT_TRUE((*r * r->transpose()).isApprox(Eigen::Matrix3d::Identity(), kTol));
  }
  EXPECT_TRUE(q_ned_enu().toRotationMatrix().isApprox(r_ned_enu(), kTol));
  EXPECT_TRUE(q_frd_flu().toRotationMatrix().isApprox(r_frd_flu(), kTol));
}

TEST(Px4Frames, VectorsMapAxisByAxis) {
  EXPECT_TRUE(ned_from_enu({1, 0, 0}).isApprox(Vector3d(0, 1, 0)));   // east
  EXPECT_TRUE(ned_from_enu({0, 1, 0}).isApprox(Vector3d(1, 0, 0)));   // north
  EXPECT_TRUE(ned_from_enu({0, 0, 1}).isApprox(Vector3d(0, 0, -1)));  // up
  EXPECT_TRUE(frd_from_flu({0, 1, 0}).isApprox(Vector3d(0, -1, 0)));  // left = -right
  EXPECT_TRUE(frd_from_flu({0, 0, 1}).isApprox(Vector3d(0, 0, -1)));  // up = -down
  // A climb at 2 m/s heading east: NED (0, v_east, -climb).
  EXPECT_TRUE(ned_from_enu({3.0, 0.0, 2.0}).isApprox(Vector3d(0.0, 3.0, -2.0)));
}

TEST(Px4Frames, AttitudeRoundTripsOnRandomAttitudes) {
  std::mt19937 rng(1301);
  for (int i = 0; i < property_cases(); ++i) {
    const Quaterniond q = random_attitude(rng);
    const Quaterniond back = q_enu_flu_from_ned_frd(q_ned_frd_from_enu_flu(q));
    EXPECT_TRUE(back.toRotationMatrix().isApprox(q.toRotationMatrix(), 1e-10));
    EXPECT_GE(q_ned_frd_from_enu_flu(q).w(), 0.0);
  }
}

TEST(Px4Frames, AttitudeAgreesWithMappingEveryBodyVector) {
  // R_ned_frd v_frd must be the world image of the same physical vector: ned(R_enu_flu v_flu).
  std::mt19937 rng(1302);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < property_cases(); ++i) {
    const Quaterniond q = random_attitude(rng);
    const Vector3d v_flu(u(rng), u(rng), u(rng));
    const Vector3d via_px4 = q_ned_frd_from_enu_flu(q) * frd_from_flu(v_flu);
    const Vector3d via_coflow = ned_from_enu(q * v_flu);
    EXPECT_TRUE(via_px4.isApprox(via_coflow, 1e-10));
  }
}

// Yaw, pitch and roll of a body FRD -> NED rotation (aerospace Z-Y-X).
Vector3d ned_euler(const Quaterniond& q_ned_frd) {
  return coflow::geometry::euler_from_rotation(q_ned_frd.toRotationMatrix());
}

TEST(Px4Frames, HeadingNorthInEnuIsYawZeroInNed) {
  const Vector3d e = ned_euler(q_ned_frd_from_enu_flu(from_euler(0.0, 0.0, M_PI / 2.0)));
  EXPECT_NEAR(e.x(), 0.0, kTol);
  EXPECT_NEAR(e.y(), 0.0, kTol);
  EXPECT_NEAR(e.z(), 0.0, kTol);
}

TEST(Px4Frames, HeadingEastInEnuIsYawNinetyInNed) {
  const Vector3d e = ned_euler(q_ned_frd_from_enu_flu(Quaterniond::Identity()));
  EXPECT_NEAR(e.z(), M_PI / 2.0, kTol);  // NED yaw is clockwise from north
  EXPECT_NEAR(e.x(), 0.0, kTol);
  EXPECT_NEAR(e.y(), 0.0, kTol);
}

TEST(Px4Frames, NoseUpIsPositivePitchInFrd) {
  // coflow: heading north, nose 10 deg up. FLU pitch about +y (left) by -10 deg lifts the nose.
  const double a = 10.0 * M_PI / 180.0;
  const Quaterniond q_enu_flu = from_euler(0.0, -a, M_PI / 2.0);
  const Vector3d nose_enu = q_enu_flu * Vector3d::UnitX();
  EXPECT_NEAR(nose_enu.z(), std::sin(a), kTol);  // really nose up
  const Vector3d e = ned_euler(q_ned_frd_from_enu_flu(q_enu_flu));
  EXPECT_NEAR(e.y(), a, kTol);  // PX4: positive pitch = nose up
  EXPECT_NEAR(e.x(), 0.0, kTol);
  EXPECT_NEAR(e.z(), 0.0, kTol);
}

TEST(Px4Frames, RightWingDownIsPositiveRollInBoth) {
  const double a = 0.3;
  const Quaterniond q_enu_flu = from_euler(a, 0.0, M_PI / 2.0);
  const Vector3d left_wing = q_enu_flu * Vector3d::UnitY();
  EXPECT_GT(left_wing.z(), 0.0);  // left up, right down
  const Vector3d e = ned_euler(q_ned_frd_from_enu_flu(q_enu_flu));
  EXPECT_NEAR(e.x(), a, kTol);
}

TEST(Px4Frames, BodyRatesMapLikeBodyVectors) {
  // A counter-clockwise yaw seen from above (FLU r > 0) is a negative FRD yaw rate.
  const Vector3d w_frd = frd_from_flu({0.1, 0.2, 0.5});
  EXPECT_TRUE(w_frd.isApprox(Vector3d(0.1, -0.2, -0.5)));
  EXPECT_TRUE(flu_from_frd(w_frd).isApprox(Vector3d(0.1, 0.2, 0.5)));
}

}  // namespace
