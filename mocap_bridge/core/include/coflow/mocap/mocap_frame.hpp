#pragma once
// Source-neutral motion-capture frame (NatNet, capture replay, CSV replay all produce
// it) and the conversion of a decoded NatNet frame into it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "coflow/mocap/natnet_types.hpp"
#include "coflow/mocap/timing.hpp"

namespace coflow::mocap {

// One rigid body as the source gave it: stream frame and stream units.
struct StreamBody {
  std::int32_t body_id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // [stream units; stream frame]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> stream frame
  double mean_error = 0.0;                                          // [stream units]
  bool valid = false;                                               // source's tracking flag
};

struct MocapFrame {
  std::int64_t frame_number = 0;
  double source_timestamp_s = 0.0;    // [s] the source's own frame time (Motive timestamp)
  std::int64_t receive_time_ns = 0;   // [ns; receiver clock] when the frame arrived
  std::int64_t exposure_time_ns = 0;  // [ns; receiver clock] mid-exposure (best estimate)
  double system_latency_s = std::numeric_limits<double>::quiet_NaN();    // [s] NaN: unknown
  double software_latency_s = std::numeric_limits<double>::quiet_NaN();  // [s] NaN: unknown
  std::size_t body_count = 0;
  std::array<StreamBody, kMaxRigidBodies> bodies{};
};

// Fills `out` from a decoded NatNet frame. Exposure time on the receiver's clock: from
// `sync` when it has round trips, else receive time minus the system latency (network
// transit taken as zero), else the receive time.
void to_mocap_frame(const NatNetFrame& in, std::uint64_t clock_frequency_hz,
                    std::int64_t receive_time_ns, const ClockSync* sync, MocapFrame& out);

}  // namespace coflow::mocap
