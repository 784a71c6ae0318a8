#include "coflow/sim/mocap_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rotation.hpp"

namespace coflow::sim {

MocapEmulator::MocapEmulator(const MocapConfig& c, int agent_count, std::uint64_t seed)
    : c_(c), body_count_(agent_count + 1), rng_(seed) {
  if (!(c.rate_hz > 0.0) || !std::isfinite(c.rate_hz))
    throw std::invalid_argument("sim.mocap.rate_hz must be finite and > 0");
  if (!(c.latency_s >= 0.0) || !(c.latency_jitter_std_s >= 0.0))
    throw std::invalid_argument("sim.mocap.latency_s and latency_jitter_std_s must be >= 0");
  if (!(c.drop_probability >= 0.0 && c.drop_probability <= 1.0) ||
      !(c.occlusion_probability >= 0.0 && c.occlusion_probability <= 1.0))
    throw std::invalid_argument("sim.mocap probabilities must be in [0, 1]");
  period_ns_ = std::llround(1e9 / c.rate_hz);
  latency_ns_ = std::llround(c.latency_s * 1e9);
  // Frames in flight: latency (+ 6 sigma of jitter) over the period, plus slack for a
  // caller that polls only once per period.
  const double in_flight = (c.latency_s + 6.0 * c.latency_jitter_std_s) * c.rate_hz;
  ring_.resize(static_cast<std::size_t>(std::ceil(in_flight)) + 4);
  for (int b = 0; b < body_count_; ++b) {
    last_valid_[static_cast<std::size_t>(b)].body_id = static_cast<std::uint32_t>(b);
  }
}

void MocapEmulator::on_step(std::int64_t time_ns, const SimState& truth) {
  const auto due_ns = static_cast<std::int64_t>(next_frame_) * period_ns_;
  if (time_ns < due_ns) return;
  const std::uint64_t frame_number = next_frame_++;
  ++exposed_;
  // Draw every random number of the frame whether or not it is dropped, so that the
  // noise of later frames does not depend on the drop outcome.
  const bool dropped = uniform_(rng_) < c_.drop_probability;
  double jitter_s = c_.latency_jitter_std_s > 0.0 ? c_.latency_jitter_std_s * normal_(rng_) : 0.0;
  MocapFrame frame;
  frame.frame_number = frame_number;
  frame.exposure_time_ns = time_ns;
  frame.body_count = body_count_;
  for (int b = 0; b < body_count_; ++b) {
    const auto bu = static_cast<std::size_t>(b);
    const RigidBodyState& body =
        b == kPayloadBodyId ? truth.payload : truth.agents[static_cast<std::size_t>(b - 1)].body;
    const Eigen::Vector3d dp(normal_(rng_), normal_(rng_), normal_(rng_));
    const Eigen::Vector3d dr(normal_(rng_), normal_(rng_), normal_(rng_));
    const bool occluded = uniform_(rng_) < c_.occlusion_probability;
    MocapSample& s = frame.samples[bu];
    if (occluded) {
      s = last_valid_[bu];
      s.valid = false;
      continue;
    }
    s.body_id = static_cast<std::uint32_t>(b);
    s.position_m = body.position_m + c_.position_noise_std_m * dp;
    s.orientation = body.orientation;
    detail::integrate_body_rotation(s.orientation, c_.orientation_noise_std_rad * dr);
    s.valid = true;
    if (!dropped) last_valid_[bu] = s;
  }
  if (dropped) {
    ++dropped_;
    return;
  }
  // Latency never negative, and frames are released in exposure order.
  const std::int64_t release =
      std::max(time_ns + std::max<std::int64_t>(0, latency_ns_ + std::llround(jitter_s * 1e9)),
               last_release_ns_);
  last_release_ns_ = release;
  frame.release_time_ns = release;
  frame.latency_s = 1e-9 * static_cast<double>(release - time_ns);
  if (size_ == ring_.size()) {  // full: the oldest frame is lost
    head_ = (head_ + 1) % ring_.size();
    --size_;
    ++overwritten_;
  }
  ring_[(head_ + size_) % ring_.size()] = frame;
  ++size_;
}

bool MocapEmulator::poll(std::int64_t now_ns, MocapFrame& out) {
  if (size_ == 0 || ring_[head_].release_time_ns > now_ns) return false;
  out = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --size_;
  return true;
}

}  // namespace coflow::sim
