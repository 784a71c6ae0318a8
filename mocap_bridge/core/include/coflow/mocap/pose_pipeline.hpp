#pragma once
// MocapFrame (stream frame) -> poses in coflow's world for mapped agents. A body that
// the source marks untracked, or whose numbers are not finite, comes out with
// valid = false (never an exception, never dropped silently); unknown body ids are
// ignored and counted.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>

#include "coflow/mocap/body_map.hpp"
#include "coflow/mocap/frame_convention.hpp"
#include "coflow/mocap/mocap_frame.hpp"

namespace coflow::mocap {

struct BodyPose {
  std::int32_t agent_id = 0;
  std::int32_t body_id = 0;
  std::int64_t frame_number = 0;
  std::int64_t exposure_time_ns = 0;                                // [ns; receiver clock]
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();             // [m; world, Z-up]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world, w >= 0
  double mean_error_m = 0.0;                                        // [m]
  double latency_s = 0.0;  // [s] system latency (mid-exposure -> transmit), NaN unknown
  bool valid = false;
};

struct PipelineStats {
  std::uint64_t frames = 0;
  std::uint64_t poses = 0;           // poses written (valid or not)
  std::uint64_t invalid_poses = 0;   // untracked or non-finite
  std::uint64_t non_finite = 0;      // of which non-finite / degenerate numbers
  std::uint64_t unknown_bodies = 0;  // body ids not in the map (ignored)
  std::int32_t last_unknown_body_id = 0;
};

using PoseArray = std::array<BodyPose, kMaxRigidBodies>;

class PosePipeline {
 public:
  PosePipeline(const FrameConvention& convention, RigidBodyMap map)
      : converter_(convention), map_(std::move(map)) {}

  // Writes one pose per mapped body of `frame` into `out`; returns how many.
  std::size_t process(const MocapFrame& frame, PoseArray& out);

  const PipelineStats& stats() const { return stats_; }
  const FrameConverter& converter() const { return converter_; }

 private:
  FrameConverter converter_;
  RigidBodyMap map_;
  PipelineStats stats_{};
};

}  // namespace coflow::mocap
