#pragma once
// `coflow topic list | echo TOPIC | hz TOPIC`: live inspection of a running system;
// `coflow mission ...`: a person's command to it.
#include <string>

#include "coflow/dds/participant.hpp"

namespace coflow::tools {

struct TopicArgs {
  dds::ParticipantOptions participant;
  std::string topic;        // full name as in the table (without the prefix)
  int count{0};             // echo: stop after this many samples (0: until Ctrl-C)
  double duration_s{0.0};   // stop after this long (0: until Ctrl-C)
  double window_s{1.0};     // hz: averaging window
};

// `coflow mission go|hold|land|abort`: a person's command to the planner and the agents.
struct MissionArgs {
  dds::ParticipantOptions participant;
  std::string command;
  int expect{1};            // readers (planner + agents) to wait for before sending
  double timeout_s{5.0};    // for discovery, then for the acknowledgements
};
int mission_send(const MissionArgs& args);

int topic_list(const TopicArgs& args);
int topic_echo(const TopicArgs& args);
int topic_hz(const TopicArgs& args);

}  // namespace coflow::tools
