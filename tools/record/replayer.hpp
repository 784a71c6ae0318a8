#pragma once
// `coflow replay`'s replayer: a recording's messages written again on their topics, byte for
// byte (raw_type.hpp), in log-time order at their recorded pace or `rate` times faster.
// Every channel gets a writer of its table topic and instance (the recorder's channel
// metadata) under this participant's topic prefix; a channel of no coflow topic is skipped
// and counted. Writers keep every sample until acknowledged, so that a reliable reader gets
// all of them, and the replay ends once they are acknowledged (bounded).

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "coflow/dds/participant.hpp"

namespace coflow::record {

struct ReplayOptions {
  std::string path;       // the .mcap file
  double rate{1.0};       // 1: as recorded, 2: twice as fast; 0: no pacing, as fast as acked
  int expect_readers{0};  // > 0: first wait until every writer has this many readers
  double wait_s{10.0};    // bound of that wait and of the final acknowledgements [s]
  dds::Delivery delivery{dds::Delivery::kDurable};
};

// Reads the whole file first (RecordError: unreadable; mcap::McapError: malformed), then
// replays it; `stop_requested` ends it early. Returns {"file", "messages", "channels",
// "skipped_channels", "unacked_writers", "wall_time_s", "readers_found"}.
nlohmann::json replay(const dds::ParticipantOptions& participant, const ReplayOptions& options,
                      const std::function<bool()>& stop_requested);

}  // namespace coflow::record
