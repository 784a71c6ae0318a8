#pragma once
// The DDS side of `coflow view`: every topic the page shows, read as a tool reads them
// (latest value), into a ViewState; the buttons' missions written as `coflow mission` does.
#include <cstdint>
#include <memory>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/dds/topics.hpp"
#include "coflow/view/view_state.hpp"

namespace coflow::view {

class Feed {
 public:
  explicit Feed(dds::Participant& p);
  // Takes every sample waiting into `state`.
  void take(ViewState& state);
  // Writes the mission; its sequence number, or 0 when the write failed.
  std::uint32_t send(PageCommand c, std::int64_t wall_ns);
  int mission_readers() const { return mission_w_.matched(); }
  std::uint64_t dropped_invalid() const;

 private:
  template <class TopicT>
  using Readers = std::vector<std::unique_ptr<dds::Reader<const TopicT>>>;
  dds::Reader<const decltype(dds::kTruthTopic)> truth_r_;
  Readers<decltype(dds::kAgentStateTopic)> agents_r_;
  dds::Reader<const decltype(dds::kSetpointTopic)> setpoint_r_;
  dds::Reader<const decltype(dds::kPathTopic)> path_r_;
  dds::Reader<const decltype(dds::kObstacleTopic)> obstacles_r_;
  Readers<decltype(dds::kMocapPoseTopic)> poses_r_;
  Readers<decltype(dds::kOnboardTopic)> onboard_r_;
  Readers<decltype(dds::kCommandTopic)> command_r_;
  dds::Writer<decltype(dds::kMissionTopic)> mission_w_;
  std::uint32_t last_seq_{0};
};

}  // namespace coflow::view
