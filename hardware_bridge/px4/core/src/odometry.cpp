#include "coflow/px4/odometry.hpp"

#include <cmath>

#include "coflow/px4/frames.hpp"

namespace coflow::px4 {

namespace {

template <std::size_t N>
bool finite(const std::array<float, N>& a) {
  for (float v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

Eigen::Vector3d vec(const std::array<float, 3>& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

std::array<float, 3> arr(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

const char* invalid_reason(const Px4Odometry& o, const OdometryLimits& lim) {
  if (o.pose_frame != frame::kPoseNed && o.pose_frame != frame::kPoseFrd)
    return "odometry: unknown pose frame";
  if (o.velocity_frame != frame::kVelocityNed && o.velocity_frame != frame::kVelocityFrd &&
      o.velocity_frame != frame::kVelocityBodyFrd)
    return "odometry: unknown velocity frame";
  if (!finite(o.position)) return "odometry: position not finite (invalid)";
  if (!finite(o.q)) return "odometry: attitude not finite (invalid)";
  if (!finite(o.velocity)) return "odometry: velocity not finite (invalid)";
  if (!finite(o.angular_velocity)) return "odometry: angular velocity not finite (invalid)";
  double qn2 = 0.0;
  for (float v : o.q) qn2 += static_cast<double>(v) * static_cast<double>(v);
  if (std::abs(std::sqrt(qn2) - 1.0) > lim.quaternion_norm_tolerance)
    return "odometry: quaternion not unit";
  for (float v : o.position)
    if (std::abs(static_cast<double>(v)) > lim.max_position_m)
      return "odometry: position out of range";
  if (vec(o.velocity).norm() > lim.max_speed_mps) return "odometry: velocity out of range";
  if (vec(o.angular_velocity).norm() > lim.max_rate_rad_s)
    return "odometry: angular velocity out of range";
  return nullptr;
}

OnboardEstimate to_onboard(const Px4Odometry& o) {
  OnboardEstimate e;
  const Eigen::Quaterniond q_ned_frd(static_cast<double>(o.q[0]), static_cast<double>(o.q[1]),
                                     static_cast<double>(o.q[2]), static_cast<double>(o.q[3]));
  e.orientation = q_enu_flu_from_ned_frd(q_ned_frd);
  e.position_m = enu_from_ned(vec(o.position));
  const Eigen::Vector3d v = vec(o.velocity);
  if (o.velocity_frame == frame::kVelocityBodyFrd) {
    // body FRD -> world NED by the attitude, then NED -> ENU.
    e.velocity_mps = enu_from_ned(q_ned_frd.normalized() * v);
  } else {
    e.velocity_mps = enu_from_ned(v);
  }
  e.angular_velocity_rad_s = flu_from_frd(vec(o.angular_velocity));
  return e;
}

Px4Odometry from_onboard(const OnboardEstimate& e, std::uint64_t timestamp_us) {
  Px4Odometry o;
  o.timestamp_us = timestamp_us;
  o.timestamp_sample_us = timestamp_us;
  o.pose_frame = frame::kPoseNed;
  o.velocity_frame = frame::kVelocityNed;
  o.position = arr(ned_from_enu(e.position_m));
  const Eigen::Quaterniond q = q_ned_frd_from_enu_flu(e.orientation);
  o.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  o.velocity = arr(ned_from_enu(e.velocity_mps));
  o.angular_velocity = arr(frd_from_flu(e.angular_velocity_rad_s));
  o.quality = 100;
  return o;
}

}  // namespace coflow::px4
