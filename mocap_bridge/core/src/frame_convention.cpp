#include "coflow/mocap/frame_convention.hpp"

#include <cmath>

namespace coflow::mocap {

bool parse_up_axis(std::string_view text, UpAxis& out) {
  if (text == "y" || text == "Y") {
    out = UpAxis::kY;
    return true;
  }
  if (text == "z" || text == "Z") {
    out = UpAxis::kZ;
    return true;
  }
  return false;
}

bool parse_length_unit(std::string_view text, double& scale_m) {
  if (text == "m") {
    scale_m = 1.0;
    return true;
  }
  if (text == "mm") {
    scale_m = 0.001;
    return true;
  }
  return false;
}

Eigen::Quaterniond make_quaternion(const double v[4], QuaternionOrder order) {
  if (order == QuaternionOrder::kWxyz) return Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
  return Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
}

FrameConverter::FrameConverter(const FrameConvention& convention)
    : scale_m_(convention.length_scale_m) {
  if (convention.up_axis == UpAxis::kY) {
    // Columns are the world images of stream x, y, z: x -> x, y (up) -> z, z -> -y.
    r_ << 1, 0, 0,  //
        0, 0, -1,   //
        0, 1, 0;
  } else {
    r_.setIdentity();
  }
  q_r_ = Eigen::Quaterniond(r_);
}

bool FrameConverter::convert(const Eigen::Vector3d& position_stream,
                             const Eigen::Quaterniond& q_stream, Eigen::Vector3d& position_world_m,
                             Eigen::Quaterniond& q_world) const {
  if (!position_stream.allFinite() || !q_stream.coeffs().allFinite()) return false;
  const double norm = q_stream.norm();
  // Motive sends unit quaternions as float32; anything far from unit length is corrupt.
  if (!(norm > 0.5 && norm < 1.5)) return false;
  position_world_m = scale_m_ * (r_ * position_stream);
  q_world = (q_r_ * q_stream.normalized() * q_r_.conjugate()).normalized();
  if (q_world.w() < 0.0) q_world.coeffs() = -q_world.coeffs();  // one sign: w >= 0
  return true;
}

void FrameConverter::to_stream(const Eigen::Vector3d& position_world_m,
                               const Eigen::Quaterniond& q_world, Eigen::Vector3d& position_stream,
                               Eigen::Quaterniond& q_stream) const {
  position_stream = (r_.transpose() * position_world_m) / scale_m_;
  q_stream = (q_r_.conjugate() * q_world.normalized() * q_r_).normalized();
}

}  // namespace coflow::mocap
