#pragma once
// The only place where motion-capture core types and IDL types meet.
#include "coflow/dds/validate.hpp"
#include "coflow/mocap/pose_pipeline.hpp"

namespace coflow::mocap::adapter {
// A converted pose as published at `now_ns` (latency = now - exposure, never negative).
msg::MocapPose to_msg(const BodyPose& p, std::int64_t now_ns);
}  // namespace coflow::mocap::adapter
