#pragma once
// `coflow replay`'s replayer: a recording's messages written again on their topics, byte for
// byte (raw_type.hpp), in log-time order at their recorded pace or `rate` times faster.
// Every channel gets a writer of its table topic and instance (the recorder's channel
// metadata) under this participant's topic prefix; a channel of no coflow topic is skipped
// and counted. Writers keep every sample until acknowledged, so that a reliable reader gets
// all of them, and the replay ends once they are acknowledged (bounded).
//
// To feed one process under test (a planner) with a lockstep recording's inputs: `exclude`
// leaves out its own outputs (the recorded setpoints), `await_topic` paces the replay by its
// answers (after each new tick of the clock, one sample of that topic before going on, as
// the simulator's barrier does), and `by_publish_time` orders the messages as they were
// written rather than as the recorder received them.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coflow/dds/participant.hpp"

namespace coflow::record {

struct ReplayOptions {
  std::string path;       // the .mcap file
  double rate{1.0};       // 1: as recorded, 2: twice as fast; 0: no pacing, as fast as acked
  int expect_readers{0};  // > 0: first wait until every writer has this many readers
  double wait_s{10.0};    // bound of that wait and of the final acknowledgements [s]
  dds::Delivery delivery{dds::Delivery::kDurable};
  // Channels not replayed: a table topic (every instance of it) or a DDS topic name.
  std::vector<std::string> exclude;
  // "" or a team topic of the table: after each clock tick of a new step (not the finished
  // one), wait (at most wait_s) until that topic has carried one more sample.
  std::string await_topic;
  // Order by publish time (the source timestamp: the writers' order, one host's clock)
  // instead of log time (the recorder's reception).
  bool by_publish_time{false};
};

// Reads the whole file first (RecordError: unreadable; mcap::McapError: malformed), then
// replays it; `stop_requested` ends it early. Returns {"file", "messages", "channels",
// "skipped_channels", "excluded_channels", "unacked_writers", "wall_time_s",
// "readers_found", "ticks_awaited", "answers", "answer_timeouts"}. RecordError for an
// await_topic that is not a team topic of the table.
nlohmann::json replay(const dds::ParticipantOptions& participant, const ReplayOptions& options,
                      const std::function<bool()>& stop_requested);

}  // namespace coflow::record
