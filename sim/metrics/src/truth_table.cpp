#include "coflow/sim/truth_table.hpp"

#include <cmath>

namespace coflow::sim {

namespace {

struct Column {
  const char* name;
  double (*value)(const RunSample& s);
};
struct AgentColumn {
  const char* suffix;  // after "agent<i>"
  double (*value)(const RunSample& s, int index);
};

double setpoint_or_nan(const RunSample& s, double v) { return s.have_setpoint ? v : std::nan(""); }

// Before the agents, the agents (agent-major), after them.
const Column kHead[] = {
    {"t", [](const RunSample& s) { return s.t_s; }},
    {"payload_x", [](const RunSample& s) { return s.payload_position_m.x(); }},
    {"payload_y", [](const RunSample& s) { return s.payload_position_m.y(); }},
    {"payload_z", [](const RunSample& s) { return s.payload_position_m.z(); }},
};
const AgentColumn kAgent[] = {
    {"_x", [](const RunSample& s, int i) { return s.agent_position_m[i].x(); }},
    {"_y", [](const RunSample& s, int i) { return s.agent_position_m[i].y(); }},
    {"_z", [](const RunSample& s, int i) { return s.agent_position_m[i].z(); }},
};
const Column kTail[] = {
    {"internal_force_n", [](const RunSample& s) { return s.internal_force_n; }},
    {"max_rotor_speed_ratio", [](const RunSample& s) { return s.max_rotor_speed_ratio; }},
    {"payload_vx", [](const RunSample& s) { return s.payload_velocity_mps.x(); }},
    {"payload_vy", [](const RunSample& s) { return s.payload_velocity_mps.y(); }},
    {"setpoint_x", [](const RunSample& s) { return setpoint_or_nan(s, s.setpoint_m.x()); }},
    {"setpoint_y", [](const RunSample& s) { return setpoint_or_nan(s, s.setpoint_m.y()); }},
    {"setpoint_kappa",
     [](const RunSample& s) { return setpoint_or_nan(s, s.setpoint_kappa_per_m); }},
};

}  // namespace

std::vector<std::string> truth_header(int agents) {
  std::vector<std::string> h;
  for (const Column& c : kHead) h.emplace_back(c.name);
  for (int i = 1; i <= agents; ++i) {
    for (const AgentColumn& c : kAgent) h.push_back("agent" + std::to_string(i) + c.suffix);
  }
  for (const Column& c : kTail) h.emplace_back(c.name);
  return h;
}

void truth_row(const RunSample& s, std::vector<double>& row) {
  row.clear();
  for (const Column& c : kHead) row.push_back(c.value(s));
  for (int i = 0; i < s.agents; ++i) {
    for (const AgentColumn& c : kAgent) row.push_back(c.value(s, i));
  }
  for (const Column& c : kTail) row.push_back(c.value(s));
}

}  // namespace coflow::sim
