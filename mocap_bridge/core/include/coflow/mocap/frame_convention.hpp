#pragma once
// Stream frame -> coflow world frame. coflow's world is x east, y north, z up (Z-up,
// right-handed); Motive streams Y-up by default (x, y up, z), in metres unless set to
// millimetres. The axis change is always a proper rotation (det +1): a Y-up stream maps
// as world = (x, -z, y), a rotation of +90 deg about x, never a swap that flips
// handedness. Orientations are re-expressed the same way on both sides
// (q_world = q_R * q_stream * q_R^-1), so a body that reads identity in Motive reads
// identity in coflow and its body axes follow the same axis change.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string_view>

namespace coflow::mocap {

enum class UpAxis { kY, kZ };                 // the stream's up axis
enum class QuaternionOrder { kXyzw, kWxyz };  // order of four numbers in a source

struct FrameConvention {
  UpAxis up_axis = UpAxis::kY;  // Motive's default
  double length_scale_m = 1.0;  // [m per stream unit]: 1 for metres, 0.001 for millimetres
};

// "y"/"Y" or "z"/"Z".
bool parse_up_axis(std::string_view text, UpAxis& out);
// "m" or "mm" -> metres per unit.
bool parse_length_unit(std::string_view text, double& scale_m);

// Builds a quaternion from four numbers in `order` (not normalised).
Eigen::Quaterniond make_quaternion(const double v[4], QuaternionOrder order);

class FrameConverter {
 public:
  explicit FrameConverter(const FrameConvention& convention);

  const Eigen::Matrix3d& stream_to_world() const { return r_; }
  double length_scale_m() const { return scale_m_; }

  // Converts one pose; returns false when a number is not finite or the quaternion is
  // degenerate (norm far from 1), leaving the outputs unchanged.
  bool convert(const Eigen::Vector3d& position_stream, const Eigen::Quaterniond& q_stream,
               Eigen::Vector3d& position_world_m, Eigen::Quaterniond& q_world) const;
  // The inverse (world, metres -> stream frame and units), for the simulator's NatNet
  // emitter.
  void to_stream(const Eigen::Vector3d& position_world_m, const Eigen::Quaterniond& q_world,
                 Eigen::Vector3d& position_stream, Eigen::Quaterniond& q_stream) const;

 private:
  Eigen::Matrix3d r_;
  Eigen::Quaterniond q_r_;
  double scale_m_;
};

}  // namespace coflow::mocap
