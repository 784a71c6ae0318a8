#include "coflow/view/view_state.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "coflow/scenario/scenario.hpp"

namespace coflow::view {

namespace {

// The largest team's ids (idl/truth.idl's MAX_AGENTS is the same number).
constexpr auto kMaxAgentId = static_cast<std::uint32_t>(scenario::kMaxTeamSize);

nlohmann::json xyz(const Xyz& p) { return nlohmann::json::array({p.x, p.y, p.z}); }
nlohmann::json xy(const std::array<double, 2>& p) { return nlohmann::json::array({p[0], p[1]}); }

// A number the page can draw; JSON has no NaN or infinity (nlohmann writes null).
double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

std::string_view mode_name(std::uint8_t health) {
  switch (health) {
    case 0:
      return "flying";
    case 1:
      return "hold";
    case 2:
      return "landing";
    case 3:
      return "fault";
    default:
      return "unknown";
  }
}

std::string_view plan_status_name(std::uint8_t status) {
  constexpr std::array<std::string_view, 6> kNames = {"starting", "cruising", "arriving",
                                                      "arrived",  "holding",  "failed"};
  return status < kNames.size() ? kNames[status] : "unknown";
}

std::vector<std::string> fault_names(std::uint32_t hardware_faults) {
  constexpr std::array<std::string_view, 9> kBits = {
      "px4_status_stale",    "odometry_stale",      "px4_failsafe",
      "px4_in_control",      "px4_samples_dropped", "servo_not_answering",
      "servo_reply_dropped", "arm_state_stale",     "not_flying"};
  std::vector<std::string> out;
  for (std::size_t b = 0; b < kBits.size(); ++b) {
    if ((hardware_faults & (1U << b)) != 0) out.emplace_back(kBits[b]);
  }
  if ((hardware_faults >> kBits.size()) != 0) out.emplace_back("unknown_bits");
  return out;
}

std::string_view to_string(PageCommand c) {
  switch (c) {
    case PageCommand::kGo:
      return "go";
    case PageCommand::kHold:
      return "hold";
    case PageCommand::kLand:
      return "land";
  }
  return "unknown";
}

std::optional<PageCommand> parse_page_command(std::string_view text, std::string& why) {
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) {
    why = "not JSON";
    return std::nullopt;
  }
  if (!j.is_object() || !j.contains("command") || !j["command"].is_string()) {
    why = "no \"command\" string";
    return std::nullopt;
  }
  const auto& c = j["command"].get_ref<const std::string&>();
  if (c == "go") return PageCommand::kGo;
  if (c == "hold") return PageCommand::kHold;
  if (c == "land") return PageCommand::kLand;
  why = "unknown command";
  return std::nullopt;
}

ViewState::ViewState(ViewSettings settings) : settings_(std::move(settings)) {
  for (int i = 1; i <= settings_.agents && i <= static_cast<int>(kMaxAgentId); ++i)
    agents_[static_cast<std::uint32_t>(i)];
}

ViewState::Agent& ViewState::agent(std::uint32_t id) { return agents_[id]; }

void ViewState::on_truth(const TruthIn& t) {
  ++samples_;
  truth_ = t;
  for (std::size_t i = 0; i < t.agents_m.size() && i < kMaxAgentId; ++i) {
    Agent& a = agent(static_cast<std::uint32_t>(i + 1));
    a.have_position = true;
    a.position_m = t.agents_m[i];
  }
}

void ViewState::on_pose(std::uint32_t body_id, const Xyz& position_m, bool valid) {
  if (body_id > kMaxAgentId || !valid) return;
  ++samples_;
  if (truth_) return;
  have_pose_ = true;
  if (body_id == 0) {
    pose_payload_m_ = position_m;
    return;
  }
  Agent& a = agent(body_id);
  a.have_position = true;
  a.position_m = position_m;
}

void ViewState::on_agent_state(std::uint32_t id, std::uint8_t health, std::uint64_t step) {
  if (id < 1 || id > kMaxAgentId) return;
  ++samples_;
  Agent& a = agent(id);
  a.have_state = true;
  a.health = health;
  a.step = step;
}

void ViewState::on_onboard(std::uint32_t id, std::uint8_t health, std::uint32_t hardware_faults) {
  if (id < 1 || id > kMaxAgentId) return;
  ++samples_;
  Agent& a = agent(id);
  a.have_onboard = true;
  a.onboard_health = health;
  a.hardware_faults = hardware_faults;
}

void ViewState::on_command(std::uint32_t id, const double* rotor_rad_s, int count,
                           std::uint32_t saturation_flags) {
  if (id < 1 || id > kMaxAgentId) return;
  ++samples_;
  Agent& a = agent(id);
  a.have_command = true;
  a.saturation_flags = saturation_flags;
  a.max_rotor_rad_s = 0.0;
  for (int k = 0; k < count; ++k) a.max_rotor_rad_s = std::max(a.max_rotor_rad_s, rotor_rad_s[k]);
}

void ViewState::on_setpoint(const SetpointIn& s) {
  ++samples_;
  setpoint_ = s;
}

void ViewState::on_path(const PathIn& p) {
  ++samples_;
  path_ = p;
}

void ViewState::on_obstacle(std::uint32_t id, double x_m, double y_m, double radius_m) {
  ++samples_;
  obstacles_[id] = Obstacle{x_m, y_m, radius_m};
}

void ViewState::on_mission(PageCommand c, std::uint32_t sequence_number,
                           std::int64_t sent_wall_ns) {
  mission_ = Mission{c, sequence_number, sent_wall_ns};
}

void ViewState::on_source_time(std::int64_t source_wall_ns) {
  newest_source_ns_ = std::max(newest_source_ns_, source_wall_ns);
  if (oldest_new_ns_ == 0 || source_wall_ns < oldest_new_ns_) oldest_new_ns_ = source_wall_ns;
}

nlohmann::json ViewState::agent_json(std::uint32_t id, const Agent& a) const {
  nlohmann::json j;
  j["id"] = id;
  j["p"] = a.have_position ? xyz(a.position_m) : nlohmann::json();
  j["mode"] = a.have_state ? std::string(mode_name(a.health)) : std::string("unknown");
  j["step"] = a.step;
  std::vector<std::string> faults = fault_names(a.hardware_faults);
  if (a.have_onboard && a.onboard_health != 0)
    faults.insert(faults.begin(), "onboard_" + std::string(mode_name(a.onboard_health)));
  if (a.saturation_flags != 0) faults.emplace_back("rotor_saturated");
  j["faults"] = faults;
  if (a.have_command && settings_.omega_max_rad_s > 0.0) {
    const double ratio = finite_or_zero(a.max_rotor_rad_s / settings_.omega_max_rad_s);
    j["rotor_ratio"] = ratio;
    j["rotor_margin"] = 1.0 - ratio;
  } else {
    j["rotor_ratio"] = nullptr;
    j["rotor_margin"] = nullptr;
  }
  return j;
}

nlohmann::json ViewState::frame(std::uint64_t seq, std::int64_t sent_wall_ns,
                                const nlohmann::json& counters) const {
  nlohmann::json f;
  f["type"] = "state";
  f["seq"] = seq;
  f["sent_ns"] = sent_wall_ns;
  f["source_ns"] = newest_source_ns_;
  f["positions_from"] = truth_ ? "truth" : (have_pose_ ? "mocap" : "none");
  f["oldest_new_ns"] = oldest_new_ns_;
  nlohmann::json run;
  run["scenario"] = settings_.scenario_name;
  run["start"] = settings_.start_m ? xy(*settings_.start_m) : nlohmann::json();
  run["goal"] = settings_.goal_m ? xy(*settings_.goal_m) : nlohmann::json();
  run["omega_max_rad_s"] = settings_.omega_max_rad_s;
  f["run"] = run;
  if (truth_) {
    f["sim_time_s"] = static_cast<double>(truth_->sample_time_ns) * 1e-9;
    f["step"] = truth_->step;
    f["payload"] = xyz(truth_->payload_m);
    f["internal_force_n"] = finite_or_zero(truth_->internal_force_n);
    f["rotor_margin"] = 1.0 - finite_or_zero(truth_->max_rotor_speed_ratio);
  } else {
    f["sim_time_s"] = nullptr;
    f["step"] = nullptr;
    f["payload"] = pose_payload_m_ ? xyz(*pose_payload_m_) : nlohmann::json();
    f["internal_force_n"] = nullptr;
    f["rotor_margin"] = nullptr;
  }
  f["agents"] = nlohmann::json::array();
  for (const auto& [id, a] : agents_) f["agents"].push_back(agent_json(id, a));
  nlohmann::json planner;
  if (setpoint_) {
    planner["status"] = plan_status_name(setpoint_->status);
    planner["setpoint"] = xyz(setpoint_->position_m);
    planner["desired"] = xy(setpoint_->desired_m);
    planner["kappa_per_m"] = finite_or_zero(setpoint_->kappa_per_m);
  } else {
    planner["status"] = "unknown";
    planner["setpoint"] = nullptr;
    planner["desired"] = nullptr;
    planner["kappa_per_m"] = nullptr;
  }
  if (path_) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : path_->points_m) points.push_back(xy(p));
    planner["path"] = {{"revision", path_->revision},
                       {"points", points},
                       {"known_obstacles", path_->known_obstacles},
                       {"status", plan_status_name(path_->status)}};
  } else {
    planner["path"] = nullptr;
  }
  f["planner"] = planner;
  f["obstacles"] = nlohmann::json::array();
  for (const auto& [id, o] : obstacles_)
    f["obstacles"].push_back({{"id", id}, {"c", {o.x_m, o.y_m}}, {"r", o.radius_m}});
  if (mission_) {
    f["mission"] = {{"command", to_string(mission_->command)},
                    {"seq", mission_->sequence_number},
                    {"sent_ns", mission_->sent_wall_ns}};
  } else {
    f["mission"] = nullptr;
  }
  f["counters"] = counters;
  return f;
}

}  // namespace coflow::view
