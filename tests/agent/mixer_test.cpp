// Motor mixing and rotor limits (paper (9)-(11), erratum 8).
#include "coflow/agent/mixer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.hpp"

namespace coflow::agent {
namespace {

using scenario::Airframe;

class AgentMixer : public ::testing::TestWithParam<Airframe> {
 protected:
  RotorParams rotors_ = rotor_params_from(test::manipulator(GetParam(), 2));
  Mixer mixer_{rotors_};
  double lo_ = rotors_.thrust_min_n();
  double hi_ = rotors_.thrust_max_n();
};

TEST_P(AgentMixer, AllocationTimesPseudoInverseIsIdentity) {
  const Eigen::Matrix4d product = mixer_.allocation() * mixer_.allocation_pinv();
  EXPECT_LT((product - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST_P(AgentMixer, GeometryFollowsTheDocumentedConvention) {
  // Rotor 0 is front-left, spins counter-clockwise: reaction yaw moment is negative.
  const auto& a = mixer_.allocation();
  EXPECT_GT(a(1, 0), 0.0);  // y > 0: left
  EXPECT_LT(a(2, 0), 0.0);  // -x < 0: front
  EXPECT_LT(a(3, 0), 0.0);
  EXPECT_GT(a(3, 1), 0.0);
  EXPECT_NEAR(a.row(3).sum(), 0.0, 1e-15);  // spins alternate: no net yaw from thrust
}

TEST_P(AgentMixer, HoverSplitsThrustEquallyAndSpeedIsSqrtOfThrustOverKf) {
  const double weight_n = 20.0;
  const MixerOutput out = mixer_.mix(weight_n, Eigen::Vector3d::Zero());
  const double per_rotor_n = weight_n / rotors_.count;
  ASSERT_EQ(out.saturation_flags, 0u);
  for (int k = 0; k < rotors_.count; ++k) {
    EXPECT_NEAR(out.thrust_n[k], per_rotor_n, 1e-12);
    // Erratum 8: omega = sqrt(h / k_f), not sqrt(h) / k_f.
    EXPECT_NEAR(out.rotor_speed_rad_s[k], std::sqrt(per_rotor_n / rotors_.k_f), 1e-9);
  }
}

TEST_P(AgentMixer, RoundTripWithinLimitsReproducesTheWrench) {
  // GIVEN rotor thrusts inside the limits, WHEN their wrench is mixed, THEN the mixer
  // returns that wrench exactly and flags nothing (for the quad the thrusts themselves;
  // for the hex the minimum-norm thrusts of the same wrench, which may differ).
  std::mt19937_64 rng(42);
  const int cases = test::property_cases(500);
  for (int c = 0; c < cases; ++c) {
    VectorR h(rotors_.count);
    for (int k = 0; k < rotors_.count; ++k)
      h[k] = test::uniform(rng, lo_ + 0.3 * (hi_ - lo_), hi_ - 0.3 * (hi_ - lo_));
    const Eigen::Vector4d w = mixer_.allocation() * h;
    const MixerOutput out = mixer_.mix(w[0], w.tail<3>());
    if (rotors_.count == 4) {
      ASSERT_EQ(out.saturation_flags, 0u);
      EXPECT_LT((out.thrust_n - h).norm(), 1e-9 * hi_);
    }
    if (out.saturation_flags == 0u) {
      EXPECT_LT((out.achieved - w).norm(), 1e-9 * hi_) << "case " << c;
      EXPECT_LT((mixer_.wrench_from_speeds(out.rotor_speed_rad_s) - w).norm(), 1e-9 * hi_);
    }
  }
}

TEST_P(AgentMixer, YawIsGivenUpFirst) {
  // GIVEN moderate thrust and roll but a yaw moment far beyond what the rotors can do,
  // THEN thrust and roll/pitch are delivered exactly and only the yaw is cut.
  const double thrust_n = 0.5 * (lo_ + hi_) * rotors_.count;
  const Eigen::Vector3d moment(0.3, -0.2, 5.0);
  const MixerOutput out = mixer_.mix(thrust_n, moment);
  EXPECT_NE(out.saturation_flags, 0u);
  EXPECT_NEAR(out.achieved[0], thrust_n, 1e-9);
  EXPECT_NEAR(out.achieved[1], moment.x(), 1e-9);
  EXPECT_NEAR(out.achieved[2], moment.y(), 1e-9);
  EXPECT_GT(out.yaw_scale, 0.0);
  EXPECT_LT(out.yaw_scale, 1.0);
  EXPECT_NEAR(out.achieved[3], out.yaw_scale * moment.z(), 1e-9);
  EXPECT_DOUBLE_EQ(out.roll_pitch_scale, 1.0);
  EXPECT_DOUBLE_EQ(out.thrust_change_n, 0.0);
  // The scale is the largest that fits: at least one rotor sits on a limit.
  const double at_limit = std::min((out.thrust_n.array() - lo_).abs().minCoeff(),
                                   (out.thrust_n.array() - hi_).abs().minCoeff());
  EXPECT_LT(at_limit, 1e-9);
}

TEST_P(AgentMixer, NearFullThrustRollIsKeptAndThrustGivesWay) {
  const double thrust_n = hi_ * rotors_.count;  // every rotor at its maximum already
  const Eigen::Vector3d moment(0.5, 0.0, 0.1);
  const MixerOutput out = mixer_.mix(thrust_n, moment);
  EXPECT_NE(out.saturation_flags, 0u);
  EXPECT_NEAR(out.achieved[1], moment.x(), 1e-9);
  EXPECT_NEAR(out.achieved[2], 0.0, 1e-9);
  EXPECT_LT(out.thrust_change_n, 0.0);
  EXPECT_NEAR(out.achieved[0], thrust_n + out.thrust_change_n, 1e-9);
  EXPECT_DOUBLE_EQ(out.roll_pitch_scale, 1.0);
}

TEST_P(AgentMixer, BelowIdleThrustIsRaisedToTheMinimum) {
  const MixerOutput out = mixer_.mix(0.0, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.saturation_flags, (1u << rotors_.count) - 1u);
  for (int k = 0; k < rotors_.count; ++k)
    EXPECT_NEAR(out.rotor_speed_rad_s[k], rotors_.omega_min_rad_s, 1e-9);
}

TEST_P(AgentMixer, ImpossibleRollPitchIsScaledKeepingItsDirection) {
  const double thrust_n = 0.5 * (lo_ + hi_) * rotors_.count;
  const Eigen::Vector3d moment(40.0, 30.0, 0.0);
  const MixerOutput out = mixer_.mix(thrust_n, moment);
  EXPECT_LT(out.roll_pitch_scale, 1.0);
  EXPECT_GT(out.roll_pitch_scale, 0.0);
  EXPECT_NEAR(out.achieved[1] / out.achieved[2], moment.x() / moment.y(), 1e-9);
  EXPECT_NEAR(out.achieved[1], out.roll_pitch_scale * moment.x(), 1e-9);
}

TEST_P(AgentMixer, AnyCommandStaysWithinRotorLimitsAndYawNeverFlips) {
  std::mt19937_64 rng(7);
  const int cases = test::property_cases(2000);
  for (int c = 0; c < cases; ++c) {
    const double thrust_n = test::uniform(rng, -5.0, 1.3 * hi_ * rotors_.count);
    const Eigen::Vector3d m(test::uniform(rng, -3.0, 3.0), test::uniform(rng, -3.0, 3.0),
                            test::uniform(rng, -1.0, 1.0));
    const MixerOutput out = mixer_.mix(thrust_n, m);
    for (int k = 0; k < rotors_.count; ++k) {
      ASSERT_GE(out.rotor_speed_rad_s[k], rotors_.omega_min_rad_s);
      ASSERT_LE(out.rotor_speed_rad_s[k], rotors_.omega_max_rad_s);
    }
    ASSERT_GE(out.yaw_scale, 0.0);
    ASSERT_LE(out.yaw_scale, 1.0);
    // Yaw is only cut as far as needed, never reversed (achieved = scale * requested).
    ASSERT_NEAR(out.achieved[3], out.yaw_scale * m.z(), 1e-9) << "case " << c;
    ASSERT_EQ(out.saturation_flags == 0u, out.yaw_scale == 1.0 && out.thrust_change_n == 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Airframes, AgentMixer, ::testing::Values(Airframe::kQuadX, Airframe::kHex),
                         [](const auto& param_info) {
                           return param_info.param == Airframe::kHex ? std::string("Hex")
                                                                     : std::string("QuadX");
                         });

}  // namespace
}  // namespace coflow::agent
