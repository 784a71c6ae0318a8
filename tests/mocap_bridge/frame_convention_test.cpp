// Stream frame -> coflow world: always a proper rotation, never a handedness flip.
#include "coflow/mocap/frame_convention.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "coflow/mocap/pose_pipeline.hpp"

namespace coflow::mocap {
namespace {

Eigen::Quaterniond random_unit_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

TEST(FrameConvention, AxisChangeIsAProperRotationForEveryConfig) {
  for (const UpAxis up : {UpAxis::kY, UpAxis::kZ}) {
    for (const double scale : {1.0, 0.001}) {
      const FrameConverter c({up, scale});
      const Eigen::Matrix3d& r = c.stream_to_world();
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_TRUE((r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    }
  }
}

TEST(FrameConvention, YUpStreamMapsUpToWorldZ) {
  const FrameConverter c({UpAxis::kY, 1.0});
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  ASSERT_TRUE(c.convert({0.0, 2.0, 0.0}, Eigen::Quaterniond::Identity(), p, q));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0, 0, 2)));
  ASSERT_TRUE(c.convert({1.0, 0.0, 0.0}, Eigen::Quaterniond::Identity(), p, q));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(1, 0, 0)));
  ASSERT_TRUE(c.convert({0.0, 0.0, 1.0}, Eigen::Quaterniond::Identity(), p, q));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0, -1, 0)));
  // A body at identity in Motive is at identity in coflow.
  EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(FrameConvention, MillimetresBecomeMetres) {
  const FrameConverter c({UpAxis::kZ, 0.001});
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  ASSERT_TRUE(c.convert({1500.0, -250.0, 1000.0}, Eigen::Quaterniond::Identity(), p, q));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(1.5, -0.25, 1.0), 1e-12));
}

// GIVEN random poses WHEN converted THEN cross products are preserved (no reflection),
// the rotation stays proper, and the conversion is the same whichever way it is computed:
// rotating a body-frame vector then converting == converting the pose then rotating.
TEST(FrameConvention, HandednessIsNeverFlipped) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const UpAxis up : {UpAxis::kY, UpAxis::kZ}) {
    const FrameConverter c({up, 1.0});
    const Eigen::Matrix3d& r = c.stream_to_world();
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng));
      const Eigen::Vector3d b(u(rng), u(rng), u(rng));
      EXPECT_TRUE((r * a.cross(b)).isApprox((r * a).cross(r * b), 1e-9));
      const Eigen::Quaterniond qs = random_unit_quaternion(rng);
      Eigen::Vector3d p;
      Eigen::Quaterniond qw;
      ASSERT_TRUE(c.convert(a, qs, p, qw));
      EXPECT_NEAR(qw.toRotationMatrix().determinant(), 1.0, 1e-9);
      EXPECT_GE(qw.w(), 0.0);
      // A point fixed on the body, expressed in world both ways. Body axes are
      // re-expressed with the same axis change (see frame_convention.hpp).
      const Eigen::Vector3d body_point_stream(u(rng), u(rng), u(rng));
      const Eigen::Vector3d via_stream = r * (qs * body_point_stream + a);
      const Eigen::Vector3d via_world = qw * (r * body_point_stream) + p;
      EXPECT_TRUE(via_stream.isApprox(via_world, 1e-9));
    }
  }
}

TEST(FrameConvention, InverseRecoversStreamPose) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const FrameConverter c({UpAxis::kY, 0.001});
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p_s(u(rng) * 1000, u(rng) * 1000, u(rng) * 1000);
    const Eigen::Quaterniond q_s = random_unit_quaternion(rng);
    Eigen::Vector3d p_w;
    Eigen::Quaterniond q_w;
    ASSERT_TRUE(c.convert(p_s, q_s, p_w, q_w));
    Eigen::Vector3d p_back;
    Eigen::Quaterniond q_back;
    c.to_stream(p_w, q_w, p_back, q_back);
    EXPECT_TRUE(p_back.isApprox(p_s, 1e-9));
    EXPECT_NEAR(q_back.angularDistance(q_s), 0.0, 1e-9);
  }
}

TEST(FrameConvention, NonFiniteOrDegenerateIsRejected) {
  const FrameConverter c({UpAxis::kY, 1.0});
  Eigen::Vector3d p(9, 9, 9);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_FALSE(c.convert({NAN, 0, 0}, Eigen::Quaterniond::Identity(), p, q));
  EXPECT_FALSE(c.convert({0, 0, 0}, Eigen::Quaterniond(0, 0, 0, 0), p, q));
  EXPECT_FALSE(c.convert({0, 0, 0}, Eigen::Quaterniond(INFINITY, 0, 0, 0), p, q));
  EXPECT_EQ(p, Eigen::Vector3d(9, 9, 9));  // outputs untouched
}

TEST(FrameConvention, ParsesConfigWords) {
  UpAxis up = UpAxis::kZ;
  EXPECT_TRUE(parse_up_axis("y", up));
  EXPECT_EQ(up, UpAxis::kY);
  EXPECT_TRUE(parse_up_axis("Z", up));
  EXPECT_EQ(up, UpAxis::kZ);
  EXPECT_FALSE(parse_up_axis("x", up));
  double s = 0;
  EXPECT_TRUE(parse_length_unit("mm", s));
  EXPECT_EQ(s, 0.001);
  EXPECT_FALSE(parse_length_unit("cm", s));
  const double wxyz[4] = {0.5, 0.1, 0.2, 0.3};
  const Eigen::Quaterniond q1 = make_quaternion(wxyz, QuaternionOrder::kWxyz);
  EXPECT_EQ(q1.w(), 0.5);
  EXPECT_EQ(q1.z(), 0.3);
  const double xyzw[4] = {0.1, 0.2, 0.3, 0.5};
  const Eigen::Quaterniond q2 = make_quaternion(xyzw, QuaternionOrder::kXyzw);
  EXPECT_EQ(q2.coeffs(), q1.coeffs());
}

// The pipeline: untracked -> invalid pose; non-finite -> invalid pose; unknown id
// ignored and counted; mapped agent ids.
TEST(PosePipeline, ValidityUnknownIdsAndMapping) {
  PosePipeline pipe({UpAxis::kY, 1.0}, RigidBodyMap({{2, 1}, {7, 2}}));
  MocapFrame f;
  f.frame_number = 42;
  f.exposure_time_ns = 123;
  f.system_latency_s = 0.005;
  f.body_count = 4;
  f.bodies[0] = {2, {0.0, 1.0, 0.0}, Eigen::Quaterniond::Identity(), 0.001, true};
  f.bodies[1] = {7, {0.0, 1.0, 0.0}, Eigen::Quaterniond::Identity(), 0.0, false};
  f.bodies[2] = {9, {0.0, 1.0, 0.0}, Eigen::Quaterniond::Identity(), 0.0, true};
  f.bodies[3] = {7, {NAN, 1.0, 0.0}, Eigen::Quaterniond::Identity(), 0.0, true};
  PoseArray out;
  ASSERT_EQ(pipe.process(f, out), 3u);
  EXPECT_EQ(out[0].agent_id, 1);
  EXPECT_TRUE(out[0].valid);
  EXPECT_TRUE(out[0].position_m.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_EQ(out[0].exposure_time_ns, 123);
  EXPECT_EQ(out[0].frame_number, 42);
  EXPECT_EQ(out[0].latency_s, 0.005);
  EXPECT_EQ(out[1].agent_id, 2);
  EXPECT_FALSE(out[1].valid);
  EXPECT_FALSE(out[2].valid);
  EXPECT_TRUE(out[2].position_m.allFinite());
  EXPECT_EQ(pipe.stats().unknown_bodies, 1u);
  EXPECT_EQ(pipe.stats().last_unknown_body_id, 9);
  EXPECT_EQ(pipe.stats().invalid_poses, 2u);
  EXPECT_EQ(pipe.stats().non_finite, 1u);
}

TEST(RigidBodyMap, RejectsDuplicatesAndRateLimitsWarnings) {
  EXPECT_THROW(RigidBodyMap({{1, 1}, {1, 2}}), std::invalid_argument);
  EXPECT_THROW(RigidBodyMap({{1, 1}, {2, 1}}), std::invalid_argument);
  const RigidBodyMap m({{5, 1}});
  EXPECT_EQ(m.agent_for(5), 1);
  EXPECT_FALSE(m.agent_for(6).has_value());
  WarnRateLimiter w(1'000'000'000);
  EXPECT_TRUE(w.allow(0));
  EXPECT_FALSE(w.allow(500'000'000));
  EXPECT_TRUE(w.allow(1'000'000'000));
  EXPECT_EQ(w.suppressed(), 1u);
}

}  // namespace
}  // namespace coflow::mocap
