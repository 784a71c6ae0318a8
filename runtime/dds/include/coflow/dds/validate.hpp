#pragma once
// Structural checks of received samples: non-finite numbers, counts past their arrays,
// impossible values. Returns nullptr when the sample is usable, else why it is not.
// Checks that need the scenario (agent id within 1..N) are the node's.

#include "coflow/msg/agent.h"
#include "coflow/msg/clock.h"
#include "coflow/msg/planning.h"
#include "coflow/msg/sensing.h"
#include "coflow/msg/truth.h"

namespace coflow::dds {

const char* invalid_reason(const msg::Clock& m);
const char* invalid_reason(const msg::MocapPose& m);
const char* invalid_reason(const msg::OnboardState& m);
const char* invalid_reason(const msg::Obstacle& m);
const char* invalid_reason(const msg::CentroidSetpoint& m);
const char* invalid_reason(const msg::PlannedPath& m);
const char* invalid_reason(const msg::PlannerDecision& m);
const char* invalid_reason(const msg::Mission& m);
const char* invalid_reason(const msg::MissionReply& m);
const char* invalid_reason(const msg::AgentState& m);
const char* invalid_reason(const msg::ActuatorCommand& m);
const char* invalid_reason(const msg::Truth& m);

// Per-instance topics (topics.hpp): whether a sample is of agent (or body) `id`.
bool of_instance(const msg::MocapPose& m, int id);
bool of_instance(const msg::OnboardState& m, int id);
bool of_instance(const msg::ActuatorCommand& m, int id);
template <class T>
bool of_instance(const T&, int) {
  return true;  // a type with no id of its own
}

}  // namespace coflow::dds
