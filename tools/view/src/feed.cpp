#include "feed.hpp"

#include <algorithm>
#include <chrono>

#include "coflow/runtime/clock.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::view {

namespace {

constexpr int kMaxAgentId = scenario::kMaxTeamSize;

Xyz xyz(const msg::Vec3& v) { return Xyz{v.x(), v.y(), v.z()}; }

// The writer's stamp of a sample [ns since the epoch]: what the page's latency is from.
std::int64_t source_ns(const eprosima::fastdds::dds::SampleInfo& info) {
  return static_cast<std::int64_t>(info.source_timestamp.seconds()) * 1000000000LL +
         static_cast<std::int64_t>(info.source_timestamp.nanosec());
}

template <class ReaderT, class F>
void take_all(ReaderT& reader, ViewState& state, F&& use) {
  typename ReaderT::T sample;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader.take(sample, &info)) {
    use(sample);
    state.on_source_time(source_ns(info));
  }
}

}  // namespace

Feed::Feed(dds::Participant& p)
    : truth_r_(p, dds::kTruthTopic),
      agents_r_(dds::instance_readers(p, dds::kAgentStateTopic, 1, kMaxAgentId, nullptr)),
      setpoint_r_(p, dds::kSetpointTopic),
      path_r_(p, dds::kPathTopic),
      obstacles_r_(p, dds::kObstacleTopic),
      poses_r_(dds::instance_readers(p, dds::kMocapPoseTopic, 0, kMaxAgentId, nullptr)),
      onboard_r_(dds::instance_readers(p, dds::kOnboardTopic, 1, kMaxAgentId, nullptr)),
      command_r_(dds::instance_readers(p, dds::kCommandTopic, 1, kMaxAgentId, nullptr)),
      mission_w_(p, dds::kMissionTopic) {}

void Feed::take(ViewState& state) {
  take_all(truth_r_, state, [&](const msg::Truth& t) {
    TruthIn in;
    in.sample_time_ns = t.sample_time_ns();
    in.step = t.step();
    in.payload_m = xyz(t.payload().position_m());
    const int n = std::min<int>(t.agent_count(), msg::MAX_AGENTS);
    for (int i = 0; i < n; ++i)
      in.agents_m.push_back(xyz(t.agents()[static_cast<std::size_t>(i)].position_m()));
    in.internal_force_n = t.internal_force_n();
    in.max_rotor_speed_ratio = t.max_rotor_speed_ratio();
    state.on_truth(in);
  });
  for (auto& r : agents_r_) {
    take_all(*r, state, [&](const msg::AgentState& a) {
      state.on_agent_state(a.agent_id(), a.health(), a.step());
    });
  }
  take_all(setpoint_r_, state, [&](const msg::CentroidSetpoint& s) {
    SetpointIn in;
    in.position_m = xyz(s.position_m());
    in.desired_m = {s.desired_position_m().x(), s.desired_position_m().y()};
    in.kappa_per_m = s.kappa_per_m();
    in.status = s.status();
    state.on_setpoint(in);
  });
  take_all(path_r_, state, [&](const msg::PlannedPath& p) {
    PathIn in;
    in.revision = p.revision();
    for (const msg::Vec2& v : p.points_m()) in.points_m.push_back({v.x(), v.y()});
    in.known_obstacles = p.known_obstacles();
    in.status = p.status();
    state.on_path(in);
  });
  take_all(obstacles_r_, state, [&](const msg::Obstacle& o) {
    state.on_obstacle(o.id(), o.center_m().x(), o.center_m().y(), o.radius_m());
  });
  for (auto& r : poses_r_) {
    take_all(*r, state, [&](const msg::MocapPose& m) {
      state.on_pose(m.body_id(), xyz(m.position_m()), m.valid());
    });
  }
  for (auto& r : onboard_r_) {
    take_all(*r, state, [&](const msg::OnboardState& o) {
      state.on_onboard(o.agent_id(), o.health(), o.hardware_faults());
    });
  }
  for (auto& r : command_r_) {
    take_all(*r, state, [&](const msg::ActuatorCommand& c) {
      const int count = std::min<int>(c.rotor_count(), msg::MAX_ROTORS);
      state.on_command(c.agent_id(), c.rotor_speed_rad_s().data(), count, c.saturation_flags());
    });
  }
}

std::uint32_t Feed::send(PageCommand c, std::int64_t wall_ns) {
  msg::Mission m;
  // As `coflow mission` numbers them (milliseconds of the epoch), and always increasing.
  const auto ms = static_cast<std::uint32_t>(wall_ns / 1000000);
  last_seq_ = std::max(ms, last_seq_ + 1);
  m.sequence_number(last_seq_);
  m.sample_time_ns(static_cast<std::uint64_t>(runtime::WallClock().now_ns()));  // as coflow mission
  switch (c) {
    case PageCommand::kGo:
      m.command(msg::MISSION_GO);
      break;
    case PageCommand::kHold:
      m.command(msg::MISSION_HOLD);
      break;
    case PageCommand::kLand:
      m.command(msg::MISSION_LAND);
      break;
  }
  return mission_w_.write(m) ? last_seq_ : 0;
}

std::uint64_t Feed::dropped_invalid() const {
  std::uint64_t n =
      truth_r_.stats().dropped_invalid.load() + setpoint_r_.stats().dropped_invalid.load() +
      path_r_.stats().dropped_invalid.load() + obstacles_r_.stats().dropped_invalid.load();
  for (const auto& r : poses_r_) n += r->stats().dropped_invalid.load();
  for (const auto& r : onboard_r_) n += r->stats().dropped_invalid.load();
  for (const auto& r : agents_r_) n += r->stats().dropped_invalid.load();
  for (const auto& r : command_r_) n += r->stats().dropped_invalid.load();
  return n;
}

}  // namespace coflow::view
