#pragma once
// `coflow topic list | echo TOPIC | hz TOPIC`: live inspection of a running system;
// `coflow mission ...`: a person's command to it.
#include <optional>
#include <string>

#include "coflow/dds/participant.hpp"
#include "run_registry.hpp"

namespace coflow::tools {

struct TopicArgs {
  dds::ParticipantOptions participant;
  std::string described;   // which system it is, for messages ("run NAME, domain D")
  double wait_s{3.0};      // echo, hz: how long to look for a publisher before saying there is none
  std::string topic;       // full name as in the table (without the prefix)
  int count{0};            // echo: stop after this many samples (0: until Ctrl-C)
  double duration_s{0.0};  // stop after this long (0: until Ctrl-C)
  double window_s{1.0};    // hz: averaging window
};

// `coflow mission go|hold|land|abort`: a person's command to the planner and the agents.
struct MissionArgs {
  dds::ParticipantOptions participant;
  std::string described;
  std::string command;
  // Readers to wait for before sending: by default every process of the run that reads
  // missions (mission_readers), or 1 for a system started by hand.
  int expect{1};
  double timeout_s{5.0};  // for discovery, then for the acknowledgements, then the answers
  // Flight-controller bridges whose answer to arm, disarm and land to wait for
  // (coflow/mission/reply): a run's PX4 bridges (mission_bridges); -1: every bridge whose
  // answer writer has matched by the time the mission is acknowledged.
  int bridges{-1};
};
// Sends the mission; for arm, disarm, land and abort waits for every bridge's answer: exit 1
// with one line per refusal ("arm refused by px4 bridge 1: <reason>") or silent bridge.
int mission_send(const MissionArgs& args);
// The PX4 bridges of run `r` (0 unless it flies through PX4). Throws as mission_readers.
int mission_bridges(const RunRecord& r);
// The processes of run `r` that read missions: the planner, every agent and, through PX4,
// every PX4 bridge (they arm and disarm), from the run's scenario and clock as its layout
// resolves them. Throws config::ConfigError when the scenario no longer loads.
int mission_readers(const RunRecord& r);

// Which system a tool talks to: the run named `run` (coflow run --name), or exactly the
// DDS options given (`explicit_dds`: --domain, --partition or --topic-prefix), or else the
// one run flying on this host, or else a system started by hand (domain 0, no partition).
// "" when resolved (options and `described` filled, and `record` with the run when it is
// one), else the one-line reason (exit 2).
std::string resolve_target(const std::string& run, bool explicit_dds,
                           dds::ParticipantOptions& options, std::string& described,
                           std::optional<RunRecord>* record = nullptr);

int topic_list(const TopicArgs& args);
int topic_echo(const TopicArgs& args);
int topic_hz(const TopicArgs& args);

}  // namespace coflow::tools
