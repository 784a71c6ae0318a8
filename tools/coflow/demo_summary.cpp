#include "demo_summary.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace coflow::tools {

using nlohmann::json;

namespace {

// `key` of `j` (times `scale`) with `decimals` digits after the point, or "n/a".
std::string num(const json& j, const char* key, int decimals, double scale = 1.0) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "n/a";
  const double v = j[key].get<double>() * scale;
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string text(const json& j, const char* key, const std::string& fallback) {
  if (j.is_object() && j.contains(key) && j[key].is_string()) return j[key].get<std::string>();
  return fallback;
}

void line(std::ostringstream& o, const char* label, const std::string& value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "  %-21s", label);
  o << buf << value << "\n";
}

}  // namespace

std::string demo_summary_text(const json& s, const DemoSummaryContext& ctx) {
  std::ostringstream o;
  const int agents = s.is_object() && s.contains("agents") && s["agents"].is_array()
                         ? static_cast<int>(s["agents"].size())
                         : 0;
  o << "coflow demo: " << text(s, "scenario", "?") << ", " << agents << " agents, clock "
    << text(s, "clock", "?") << "\n";
  const bool reached = s.is_object() && s.contains("reached") && s["reached"].is_boolean() &&
                       s["reached"].get<bool>();
  if (reached) {
    line(o, "reached the goal",
         "yes, at " + num(s, "arrival_time_s", 2) + " s (" + num(s, "wall_time_s", 1) +
             " s of wall time)");
  } else {
    const std::string why = text(s, "failure", "");
    const bool landed = why.empty() && text(s, "end", "") == "landed";
    line(o, "reached the goal",
         landed ? "no: the team landed at " + num(s, "landed_at_s", 1) + " s"
                : (why.empty() ? "no" : "no: " + why));
  }
  line(o, "min clearance", num(s, "min_clearance_m", 3) + " m (aircraft or payload to obstacle)");
  line(o, "peak internal force", num(s, "max_internal_force_n", 2) + " N");
  // The margin is what is left below omega_max, the number a pilot asks for.
  const std::string peak = num(s, "max_rotor_speed_ratio", 0, 100.0);
  std::string margin = "n/a";
  if (peak != "n/a") {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f",
                  100.0 * (1.0 - s["max_rotor_speed_ratio"].get<double>()));
    margin = buf;
  }
  line(o, "rotor margin", margin + " % (peak rotor speed " + peak + " % of omega_max)");
  line(o, "tracking error", num(s, "max_tracking_error_m", 3) + " m (max)");
  line(o, "speed, curvature",
       num(s, "max_speed_mps", 2) + " m/s, " + num(s, "max_kappa", 2) + " 1/m (max)");
  line(o, "deadline misses", num(s, "deadline_misses", 0));
  const std::string d =
      ctx.out_dir.empty() || ctx.out_dir.back() == '/' ? ctx.out_dir : ctx.out_dir + "/";
  line(o, "figure", ctx.has_figure ? d + "run.png" : "none (coflow plot " + ctx.out_dir + ")");
  line(o, "every number", d + "summary.json; truth.csv, logs/ beside it");
  return o.str();
}

}  // namespace coflow::tools
