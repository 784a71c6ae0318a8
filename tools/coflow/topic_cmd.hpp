#pragma once
// `coflow topic list | echo TOPIC | hz TOPIC`: live inspection of a running system.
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

int topic_list(const TopicArgs& args);
int topic_echo(const TopicArgs& args);
int topic_hz(const TopicArgs& args);

}  // namespace coflow::tools
