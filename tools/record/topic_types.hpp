#pragma once
// Every row of the topic table (topics.hpp) with its generated type support, for code that
// handles each topic alike whatever its type (the recorder's readers, the replayer's writers).

#include "coflow/dds/topics.hpp"

namespace coflow::record {

// Calls f(topic) for each coflow topic constant, in the table's order.
template <class F>
void for_each_topic(F&& f) {
  f(dds::kClockTopic);
  f(dds::kMocapPoseTopic);
  f(dds::kOnboardTopic);
  f(dds::kArmStateTopic);
  f(dds::kObstacleTopic);
  f(dds::kSetpointTopic);
  f(dds::kDecisionTopic);
  f(dds::kPathTopic);
  f(dds::kMissionTopic);
  f(dds::kMissionReplyTopic);
  f(dds::kAgentStateTopic);
  f(dds::kCommandTopic);
  f(dds::kTruthTopic);
}
static_assert(dds::kAllTopics.size() == 13, "for_each_topic must name every table topic");

}  // namespace coflow::record
