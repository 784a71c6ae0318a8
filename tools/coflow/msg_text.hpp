#pragma once
// One-line text of each IDL type, for `coflow topic echo` and logs.
#include <string>

#include "coflow/dds/validate.hpp"

namespace coflow::tools {

std::string to_text(const msg::Clock& m);
std::string to_text(const msg::MocapPose& m);
std::string to_text(const msg::OnboardState& m);
std::string to_text(const msg::Obstacle& m);
std::string to_text(const msg::CentroidSetpoint& m);
std::string to_text(const msg::PlannedPath& m);
std::string to_text(const msg::PlannerDecision& m);
std::string to_text(const msg::Mission& m);
std::string to_text(const msg::MissionReply& m);
std::string to_text(const msg::AgentState& m);
std::string to_text(const msg::ActuatorCommand& m);
std::string to_text(const msg::Truth& m);

}  // namespace coflow::tools
