#include "coflow/config/run_settings.hpp"

#include <cmath>
#include <string_view>
#include <utility>

namespace coflow::config {

int RealtimePriorities::of_process(std::string_view process_name) const {
  constexpr std::string_view kPrefix = "coflow_";
  if (process_name.substr(0, kPrefix.size()) != kPrefix) return 0;
  std::string_view kind = process_name.substr(kPrefix.size());
  // The standby planner is a planner.
  constexpr std::string_view kStandby = "_standby";
  if (kind.size() > kStandby.size() && kind.substr(kind.size() - kStandby.size()) == kStandby)
    kind = kind.substr(0, kind.size() - kStandby.size());
  // An agent's and a bridge's name end in "_<id>".
  const auto last = kind.find_last_of('_');
  if (last != std::string_view::npos && last + 1 < kind.size() &&
      kind.find_first_not_of("0123456789", last + 1) == std::string_view::npos) {
    kind = kind.substr(0, last);
  }
  const std::pair<std::string_view, int> table[] = {{"sim", sim},
                                                    {"planner", planner},
                                                    {"agent", agent},
                                                    {"mocap_bridge", mocap_bridge},
                                                    {"px4_bridge", px4_bridge},
                                                    {"arm_bridge", arm_bridge}};
  for (const auto& [name, priority] : table)
    if (kind == name) return priority;
  return 0;
}

RunSettings load_run_settings(const Node& root) {
  const Node r = root.optional_child("run");
  r.reject_unknown({"control_rate_hz", "max_sim_time_s", "lockstep_timeout_s", "record_rate_hz",
                    "settle_time_s", "peer_loss_s", "realtime", "standby_planner"});
  RunSettings s;
  s.control_rate_hz = r.optional_double("control_rate_hz", s.control_rate_hz, 10.0, 2000.0);
  s.max_sim_time_s = r.optional_double("max_sim_time_s", s.max_sim_time_s, 0.1, 3600.0);
  s.lockstep_timeout_s = r.optional_double("lockstep_timeout_s", s.lockstep_timeout_s, 0.05, 600.0);
  s.record_rate_hz = r.optional_double("record_rate_hz", s.record_rate_hz, 1.0, 2000.0);
  s.settle_time_s = r.optional_double("settle_time_s", s.settle_time_s, 0.0, 60.0);
  s.peer_loss_s = r.optional_double("peer_loss_s", s.peer_loss_s, 0.05, 600.0);
  const Node rt = r.optional_child("realtime");
  rt.reject_unknown({"sim", "planner", "agent", "mocap_bridge", "px4_bridge", "arm_bridge"});
  // 99 is left to the kernel's own watchdog threads.
  s.realtime.sim = rt.optional_int("sim", 0, 0, 98);
  s.realtime.planner = rt.optional_int("planner", 0, 0, 98);
  s.realtime.agent = rt.optional_int("agent", 0, 0, 98);
  s.realtime.mocap_bridge = rt.optional_int("mocap_bridge", 0, 0, 98);
  s.realtime.px4_bridge = rt.optional_int("px4_bridge", 0, 0, 98);
  s.realtime.arm_bridge = rt.optional_int("arm_bridge", 0, 0, 98);
  if (s.record_rate_hz > s.control_rate_hz)
    r.fail("record_rate_hz", "must not exceed control_rate_hz");
  // Every control tick is a whole number of nanoseconds (the clock topic carries ns).
  const double period_ns = 1e9 / s.control_rate_hz;
  if (std::fabs(period_ns - std::round(period_ns)) > 1e-6) {
    r.fail("control_rate_hz", "must give a whole number of nanoseconds per tick");
  }
  return s;
}

}  // namespace coflow::config
