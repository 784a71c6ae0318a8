// Determinism, motion-capture emulation and obstacle sensing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

using test::default_scenario;
using test::quiet_config;

// Every double of the state, in a fixed order.
std::vector<double> flatten(const SimState& s) {
  std::vector<double> out;
  auto body = [&](const RigidBodyState& b) {
    for (int a = 0; a < 3; ++a) out.push_back(b.position_m[a]);
    for (int a = 0; a < 4; ++a) out.push_back(b.orientation.coeffs()[a]);
    for (int a = 0; a < 3; ++a) out.push_back(b.velocity_mps[a]);
    for (int a = 0; a < 3; ++a) out.push_back(b.angular_velocity_rad_s[a]);
  };
  body(s.payload);
  for (int i = 0; i < s.agent_count; ++i) {
    const AgentState& a = s.agents[static_cast<std::size_t>(i)];
    body(a.body);
    for (int j = 0; j < kMaxArmDof; ++j) {
      out.push_back(a.joint_rad[j]);
      out.push_back(a.joint_rate_rad_s[j]);
      out.push_back(a.servo_integral_nm[j]);
    }
    for (int r = 0; r < kMaxRotors; ++r) out.push_back(a.rotor_speed_rad_s[r]);
  }
  return out;
}

SimConfig noisy_config(std::uint64_t seed) {
  SimConfig c;
  c.seed = seed;
  c.wind.mean_mps = {0.5, 0.0, 0.0};
  c.wind.gust_std_mps = 0.8;
  c.mocap.drop_probability = 0.1;
  c.mocap.latency_jitter_std_s = 0.001;
  return c;
}

struct RunRecord {
  std::vector<double> state;
  std::vector<double> mocap;
};

RunRecord run(std::uint64_t seed) {
  Simulator sim(default_scenario(), noisy_config(seed));
  RunRecord rec;
  MocapFrame f;
  for (int tick = 0; tick < 200; ++tick) {
    EXPECT_EQ(sim.advance(0.01), AdvanceResult::kOk);
    while (sim.poll_mocap(f)) {
      rec.mocap.push_back(static_cast<double>(f.frame_number));
      rec.mocap.push_back(f.samples[1].position_m.x());
      rec.mocap.push_back(f.latency_s);
    }
  }
  rec.state = flatten(sim.state());
  return rec;
}

// GIVEN wind gusts, mocap noise, jitter and drops WHEN run twice with one seed THEN the
// truth and the mocap stream are bitwise identical; another seed gives another run.
TEST(SimDeterminism, SameSeedSameTruthBitwise) {
  const RunRecord a = run(123);
  const RunRecord b = run(123);
  const RunRecord c = run(124);
  ASSERT_EQ(a.state.size(), b.state.size());
  EXPECT_EQ(std::memcmp(a.state.data(), b.state.data(), a.state.size() * sizeof(double)), 0);
  ASSERT_EQ(a.mocap.size(), b.mocap.size());
  EXPECT_EQ(std::memcmp(a.mocap.data(), b.mocap.data(), a.mocap.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.state.data(), c.state.data(), a.state.size() * sizeof(double)), 0);
}

// GIVEN mocap at 100 Hz with 5 ms latency, polled after every 1 ms step WHEN run 2 s
// THEN there are exactly 200 exposures 10 ms apart, each handed out at the first poll at
// or after exposure + latency, with consecutive frame numbers.
TEST(SimMocap, RateAndLatency) {
  SimConfig c = quiet_config();
  c.mocap.latency_s = 0.005;
  Simulator sim(default_scenario(), c);
  std::vector<MocapFrame> frames;
  std::vector<std::int64_t> polled_at;
  MocapFrame f;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(sim.step(), AdvanceResult::kOk);
    while (sim.poll_mocap(f)) {
      frames.push_back(f);
      polled_at.push_back(sim.time_ns());
    }
  }
  // Exposures at 0, 10, ..., 2000 ms: 201; those released by 2000 ms: 200.
  EXPECT_EQ(sim.mocap().frames_exposed(), 201U);
  ASSERT_EQ(frames.size(), 200U);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].frame_number, i);
    EXPECT_EQ(frames[i].body_count, 3);
    EXPECT_NEAR(frames[i].latency_s, 0.005, 1e-12);
    EXPECT_EQ(frames[i].release_time_ns, frames[i].exposure_time_ns + 5000000);
    EXPECT_GE(polled_at[i], frames[i].release_time_ns);
    EXPECT_LT(polled_at[i], frames[i].release_time_ns + 1000000);  // within one step
    EXPECT_EQ(frames[i].exposure_time_ns, static_cast<std::int64_t>(i) * 10000000);
    if (i > 0) {
      EXPECT_EQ(frames[i].exposure_time_ns - frames[i - 1].exposure_time_ns, 10000000);
    }
    for (int b = 0; b < 3; ++b) {
      EXPECT_TRUE(frames[i].samples[static_cast<std::size_t>(b)].valid);
      EXPECT_EQ(frames[i].samples[static_cast<std::size_t>(b)].body_id,
                static_cast<std::uint32_t>(b));
    }
  }
  // Noise off: the payload sample is the truth at exposure (the team hovers in place).
  EXPECT_NEAR((frames.back().samples[0].position_m - sim.payload().position_m).norm(), 0.0, 1e-9);
}

// GIVEN drop probability p = 0.2 and occlusion 0.1 WHEN 4000 frames are exposed THEN the
// dropped fraction is within 5 binomial sigmas of p, frame numbers skip exactly the
// dropped ones, occluded samples are invalid and keep the last valid pose; position noise
// has the configured standard deviation (within 5 sigmas of its estimate).
TEST(SimMocap, DropsOcclusionAndNoiseStatistics) {
  SimConfig c = quiet_config();
  c.mocap.drop_probability = 0.2;
  c.mocap.occlusion_probability = 0.1;
  c.mocap.position_noise_std_m = 0.001;
  c.mocap.latency_s = 0.0;  // every frame is out by the next poll: none left in flight
  c.seed = 99;
  Simulator sim(default_scenario(), c);
  std::uint64_t delivered = 0;
  std::uint64_t last_number = 0;
  std::uint64_t gaps = 0;
  std::uint64_t samples = 0;
  std::uint64_t invalid = 0;
  double sum_sq = 0.0;
  std::uint64_t noise_n = 0;
  MocapFrame f;
  std::array<Eigen::Vector3d, 3> last_valid{};
  std::array<bool, 3> have_valid{false, false, false};
  bool first = true;
  for (int tick = 0; tick < 4000; ++tick) {
    ASSERT_EQ(sim.advance(0.01), AdvanceResult::kOk);
    while (sim.poll_mocap(f)) {
      ++delivered;
      if (!first) gaps += f.frame_number - last_number - 1;
      if (first && f.frame_number > 0) gaps += f.frame_number;
      first = false;
      last_number = f.frame_number;
      for (int b = 0; b < 3; ++b) {
        const auto bu = static_cast<std::size_t>(b);
        const MocapSample& s = f.samples[bu];
        ++samples;
        if (!s.valid) {
          ++invalid;
          if (have_valid[bu]) {
            EXPECT_EQ(s.position_m, last_valid[bu]);
          }
          continue;
        }
        last_valid[bu] = s.position_m;
        have_valid[bu] = true;
        // The team hovers still (quiet dynamics), so the truth is the initial pose.
        const Eigen::Vector3d truth =
            b == 0 ? sim.payload().position_m : sim.agent(b).body.position_m;
        sum_sq += (s.position_m - truth).squaredNorm();
        noise_n += 3;
      }
    }
  }
  const std::uint64_t exposed = sim.mocap().frames_exposed();
  EXPECT_EQ(sim.mocap().frames_dropped(), gaps + (exposed - 1 - last_number));
  EXPECT_EQ(delivered + sim.mocap().frames_dropped(), exposed);
  const double p = static_cast<double>(sim.mocap().frames_dropped()) / static_cast<double>(exposed);
  EXPECT_NEAR(p, 0.2, 5.0 * std::sqrt(0.2 * 0.8 / static_cast<double>(exposed)));
  const double occ = static_cast<double>(invalid) / static_cast<double>(samples);
  EXPECT_NEAR(occ, 0.1, 5.0 * std::sqrt(0.1 * 0.9 / static_cast<double>(samples)));
  const double std_m = std::sqrt(sum_sq / static_cast<double>(noise_n));
  // Std of a sample standard deviation: sigma / sqrt(2 n).
  EXPECT_NEAR(std_m, 0.001, 5.0 * 0.001 / std::sqrt(2.0 * static_cast<double>(noise_n)));
}

// GIVEN gravity off and the team drifting at 1 m/s along +x from x = 0 WHEN an obstacle of
// radius 0.3 m stands at x = 5 m (sensing range 2 m) THEN it is reported once, when the
// centroid is 2 m from its surface: at t = 2.7 s within one step (1 mm of travel); one far
// off the path is never reported; one already in range is reported at t = 0.
TEST(SimObstacles, ReportedOnceAtSensingRange) {
  scenario::Scenario s = default_scenario();
  s.manipulator.omega_min_rad_s = 0.0;
  s.goal_m = {8.0, 0.0};
  s.obstacles = {{{5.0, 0.0}, 0.3}, {{4.0, 9.0}, 0.3}, {{-1.5, -1.0}, 0.2}};
  SimConfig c = test::conservative_config();
  Simulator sim(s, c);
  test::switch_off_actuators(sim);
  test::set_rigid_motion(sim, Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::Zero());
  ObstacleDetection d;
  ASSERT_TRUE(sim.poll_obstacles(d));
  EXPECT_EQ(d.id, 2U);
  EXPECT_EQ(d.first_seen_ns, 0);
  EXPECT_FALSE(sim.poll_obstacles(d));
  std::vector<ObstacleDetection> seen;
  for (int tick = 0; tick < 6000; ++tick) {
    ASSERT_EQ(sim.step(), AdvanceResult::kOk);
    while (sim.poll_obstacles(d)) seen.push_back(d);
  }
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].id, 0U);
  EXPECT_NEAR(1e-9 * static_cast<double>(seen[0].first_seen_ns), 2.7, 0.001 + 1e-9);
  EXPECT_LE(seen[0].surface_distance_m, 2.0);
  EXPECT_GT(seen[0].surface_distance_m, 2.0 - 0.001 - 1e-9);
  EXPECT_EQ(seen[0].radius_m, 0.3);
}

}  // namespace
}  // namespace coflow::sim
