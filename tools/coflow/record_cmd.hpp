#pragma once
// `coflow record`: every topic of a flying run into an MCAP file; `coflow replay`: a
// recording's messages on their topics again (tools/record, docs/recording.md).
#include <map>
#include <string>
#include <vector>

#include "coflow/dds/participant.hpp"

namespace coflow::tools {

struct RecordArgs {
  dds::ParticipantOptions participant;
  std::string described;  // which system it is, for messages
  std::string out;        // the .mcap file
  std::string compression{"none"};
  double duration_s{0.0};  // stop after this long (0: until Ctrl-C or the run's end)
  bool reliable{false};    // every reader reliable (recording a coflow replay)
  std::string clock;       // the run's clock (lockstep, wall); "": the run's record says
};
int record(const RecordArgs& args);

struct ReplayArgs {
  dds::ParticipantOptions participant;
  std::string described;
  std::string file;
  double rate{1.0};
  int expect_readers{0};
  double wait_s{10.0};
  std::string clock{"lockstep"};     // how the replayed streams are delivered, as in such a run
  std::vector<std::string> exclude;  // channels not replayed (table topics or DDS names)
  std::string await_topic;           // "" or the answer topic that paces each tick
  std::string order{"log"};          // log: by log time; publish: by publish time
};
int replay(const ReplayArgs& args);

// The metadata of a run's recording: scenario name and file, team size, version, clock.
std::map<std::string, std::string> recording_metadata(const std::string& scenario_file,
                                                      const std::string& clock,
                                                      const std::string& run_name);

}  // namespace coflow::tools
