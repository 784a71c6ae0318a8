#pragma once
// NAT_MODELDEF (data descriptions). Sent rarely (on request, or when Motive's assets
// change), so it may allocate: names and lists are std::string / std::vector.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace coflow::mocap {

struct NatNetMarkerSetDescription {
  std::string name;
  std::vector<std::string> marker_names;
};

struct NatNetRigidBodyDescription {
  std::string name;
  std::int32_t id = 0;
  std::int32_t parent_id = -1;
  std::array<float, 3> offset{};                     // [stream units] from parent
  std::vector<std::array<float, 3>> marker_offsets;  // [stream units; body frame]
  std::vector<std::int32_t> marker_active_labels;
  std::vector<std::string> marker_names;  // NatNet 4+
};

struct NatNetModelDefinitions {
  std::vector<NatNetMarkerSetDescription> marker_sets;
  std::vector<NatNetRigidBodyDescription> rigid_bodies;  // top-level only
  std::int32_t skeleton_count = 0;
  std::int32_t force_plate_count = 0;
  std::int32_t device_count = 0;
  std::int32_t camera_count = 0;
  std::int32_t asset_count = 0;
  std::int32_t unknown_count = 0;  // NatNet 4.1+ only: skipped thanks to the size field
};

}  // namespace coflow::mocap
