#pragma once
// `coflow record`: every topic of a flying run into an MCAP file; `coflow replay`: a
// recording's messages on their topics again (tools/record, docs/recording.md).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coflow/dds/participant.hpp"

namespace coflow::record {
class Recorder;
}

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

// A flight's recorder (`coflow run --record`, `coflow launch --record`), its readers made and
// started before any process starts, so that it is discovered with the others. `me` begins
// each line ("coflow run: "); bad compression or a file that cannot be written is one line
// and `exit_code` 2 (nullptr then).
std::unique_ptr<record::Recorder> start_flight_recorder(
    const std::string& me, const std::string& path, const std::string& compression,
    const dds::ParticipantOptions& participant, const std::string& clock,
    const std::map<std::string, std::string>& metadata, int& exit_code);

}  // namespace coflow::tools
