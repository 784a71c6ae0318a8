#pragma once
// The one topic table: name, type and QoS class of every coflow topic. Processes,
// tools (`coflow topic list`) and docs/topics.md all come from here.

#include <array>
#include <string_view>

#include "coflow/msg/agentPubSubTypes.h"
#include "coflow/msg/clockPubSubTypes.h"
#include "coflow/msg/planningPubSubTypes.h"
#include "coflow/msg/sensingPubSubTypes.h"
#include "coflow/msg/truthPubSubTypes.h"

namespace coflow::dds {

// What a topic carries decides how it is delivered (see qos.cpp for the exact QoS).
enum class QosClass {
  kClock,      // reliable, transient local, keep last 1: no tick is lost, even to a late match
  kSensor,     // best effort, volatile, keep last 1, deadline: stale data is worthless
  kCommand,    // reliable, transient local, keep last 1 per key, deadline, manual liveliness
  kPeerState,  // as command, but keep last 2: at tick k a peer may still need our k-1
  kState,      // reliable, transient local, keep last 1 per key: late joiners get it
  kEvent,      // reliable, transient local, keep last 8: person or tool commands
  kLog,        // reliable, transient local, keep last 1024 per key: a log replayed whole
};

std::string_view to_string(QosClass q);

struct TopicInfo {
  std::string_view name;       // DDS topic name (a test prefix may be put in front)
  std::string_view type_name;  // registered type name
  QosClass qos;
  double period_s;         // nominal publication period; 0: event-driven (no deadline)
  std::string_view route;  // from -> to, for people
  // One DDS topic per agent (or per body), "<name>/<id>": each reader then receives its own
  // aircraft's samples only, not the team's (an agent's onboard state and command, a pose),
  // and a permissions document can name one aircraft's topics.
  bool per_instance{false};
  // Exclusive ownership: every reader takes the samples of the strongest live writer only
  // (the leading planner's of two: docs/failsafe.md, "A second planner"). Its writers give
  // a strength (Writer::set_strength); readers must ask for it too, so every endpoint of
  // such a topic gets it from here.
  bool exclusive{false};
};

// A topic bound to its IDL type T, whose fastddsgen type support is PubSub.
template <class T, class PubSub>
struct Topic {
  using Type = T;
  using TypeSupport = PubSub;
  TopicInfo info;
  int instance{-1};  // per_instance topics: the agent (or body) id; -1 otherwise
  // This topic of agent (or body) `id`.
  constexpr Topic of(int id) const {
    Topic t = *this;
    t.instance = id;
    return t;
  }
};

inline constexpr Topic<msg::Clock, msg::ClockPubSubType> kClockTopic{
    {"coflow/clock", "coflow::msg::Clock", QosClass::kClock, 0.0, "sim -> all"}};
// Per body: 0 the payload, i agent i.
inline constexpr Topic<msg::MocapPose, msg::MocapPosePubSubType> kMocapPoseTopic{
    {"coflow/mocap/pose", "coflow::msg::MocapPose", QosClass::kSensor, 0.01,
     "sim or mocap bridge -> agents, planner", true}};
inline constexpr Topic<msg::OnboardState, msg::OnboardStatePubSubType> kOnboardTopic{
    {"coflow/agent/onboard", "coflow::msg::OnboardState", QosClass::kCommand, 0.005,
     "sim or flight-controller bridge -> agent", true}};
// The arm's joints as its servos report them, with the servo bus's health: the arm bridge (or
// the simulator speaking PX4) -> the flight-controller bridge, which folds it into the
// agent's onboard state. Body fields unused.
inline constexpr Topic<msg::OnboardState, msg::OnboardStatePubSubType> kArmStateTopic{
    {"coflow/agent/arm_state", "coflow::msg::OnboardState", QosClass::kCommand, 0.005,
     "arm bridge or sim (PX4 path) -> flight-controller bridge", true}};
inline constexpr Topic<msg::Obstacle, msg::ObstaclePubSubType> kObstacleTopic{
    {"coflow/obstacles", "coflow::msg::Obstacle", QosClass::kState, 0.0,
     "sim (leader's sensing) or perception -> planner"}};
inline constexpr Topic<msg::CentroidSetpoint, msg::CentroidSetpointPubSubType> kSetpointTopic{
    {"coflow/planner/setpoint", "coflow::msg::CentroidSetpoint", QosClass::kCommand, 0.01,
     "planner -> agents", false, true}};
// Keyed by planner: each planner's decisions, which a standby applies to follow its plan.
inline constexpr Topic<msg::PlannerDecision, msg::PlannerDecisionPubSubType> kDecisionTopic{
    {"coflow/planner/decision", "coflow::msg::PlannerDecision", QosClass::kLog, 0.0,
     "planner -> standby planner"}};
inline constexpr Topic<msg::PlannedPath, msg::PlannedPathPubSubType> kPathTopic{
    {"coflow/planner/path", "coflow::msg::PlannedPath", QosClass::kState, 0.0,
     "planner -> tools, agents"}};
inline constexpr Topic<msg::Mission, msg::MissionPubSubType> kMissionTopic{
    {"coflow/mission", "coflow::msg::Mission", QosClass::kEvent, 0.0,
     "person or tool -> planner, agents"}};
inline constexpr Topic<msg::MissionReply, msg::MissionReplyPubSubType> kMissionReplyTopic{
    {"coflow/mission/reply", "coflow::msg::MissionReply", QosClass::kEvent, 0.0,
     "flight-controller bridge -> person or tool"}};
inline constexpr Topic<msg::AgentState, msg::AgentStatePubSubType> kAgentStateTopic{
    {"coflow/agent/state", "coflow::msg::AgentState", QosClass::kPeerState, 0.01,
     "agent -> peers, planner, tools", true}};
inline constexpr Topic<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> kCommandTopic{
    {"coflow/agent/command", "coflow::msg::ActuatorCommand", QosClass::kCommand, 0.005,
     "agent -> sim or flight-controller bridge", true}};
inline constexpr Topic<msg::Truth, msg::TruthPubSubType> kTruthTopic{
    {"coflow/sim/truth", "coflow::msg::Truth", QosClass::kSensor, 0.01, "sim -> tools, tests"}};

inline constexpr std::array<TopicInfo, 13> kAllTopics{
    kClockTopic.info,    kMocapPoseTopic.info,    kOnboardTopic.info,    kArmStateTopic.info,
    kObstacleTopic.info, kSetpointTopic.info,     kDecisionTopic.info,   kPathTopic.info,
    kMissionTopic.info,  kMissionReplyTopic.info, kAgentStateTopic.info, kCommandTopic.info,
    kTruthTopic.info};

}  // namespace coflow::dds
