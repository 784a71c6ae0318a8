#pragma once
// The IDL's vector and quaternion types to and from Eigen: the one place these field-by-
// field copies live. Only the processes' adapters use it (they are where IDL and core
// types meet).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "coflow/msg/common.h"

namespace coflow::dds {

inline Eigen::Vector2d to_eigen(const msg::Vec2& m) { return {m.x(), m.y()}; }
inline Eigen::Vector3d to_eigen(const msg::Vec3& m) { return {m.x(), m.y(), m.z()}; }
// w first, as Eigen's constructor takes it; not normalised (validate.cpp checks the norm).
inline Eigen::Quaterniond to_eigen(const msg::Quat& m) { return {m.w(), m.x(), m.y(), m.z()}; }

inline msg::Vec2 to_msg(const Eigen::Vector2d& v) {
  msg::Vec2 m;
  m.x(v.x());
  m.y(v.y());
  return m;
}
inline msg::Vec3 to_msg(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline msg::Quat to_msg(const Eigen::Quaterniond& q) {
  msg::Quat m;
  m.w(q.w());
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  return m;
}

}  // namespace coflow::dds
