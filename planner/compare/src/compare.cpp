// Every planner on each scenario, and the aggregates over the set (docs/comparison.md).
#include "coflow/planner/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace coflow::planner {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : *std::max_element(v.begin(), v.end());
}

double min_of(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : *std::min_element(v.begin(), v.end());
}

// Why a flight did not succeed, one phrase (the keys of PlannerAggregate::failures).
std::string why_not(const FlightMetrics& m) {
  std::string why = m.failure;
  if (why.empty()) {
    why = m.contact ? "contact with an inflated obstacle" : "";
    if (!m.speed_ok) why += std::string(why.empty() ? "" : ", ") + "v_max exceeded";
    if (!m.kappa_ok) why += std::string(why.empty() ? "" : ", ") + "kappa_max exceeded";
  } else if (m.contact) {
    why = "contact, then: " + why;
  }
  return why;
}

// The samples one planner's medians and extremes are taken over.
struct Samples {
  std::vector<double> time, length, length_ratio, speed_ratio, kappa_ratio, clearance, accel,
      replan_ms, step_us;
};

void count(const FlightMetrics& m, const std::map<std::string, double>& hpf_length,
           PlannerAggregate& a, Samples& s) {
  ++a.runs;
  a.success += m.success ? 1 : 0;
  a.reached += m.reached ? 1 : 0;
  a.contact += m.contact ? 1 : 0;
  a.speed_violations += m.speed_ok ? 0 : 1;
  a.kappa_violations += m.kappa_ok ? 0 : 1;
  if (m.reached) {
    s.time.push_back(m.flight_time_s);
    s.length.push_back(m.path_length_m);
    const auto h = hpf_length.find(m.scenario);
    if (h != hpf_length.end() && h->second > 0.0)
      s.length_ratio.push_back(m.path_length_m / h->second);
  }
  s.speed_ratio.push_back(m.max_speed_mps / m.v_max_mps);
  s.kappa_ratio.push_back(m.max_kappa_per_m / m.kappa_max_per_m);
  if (std::isfinite(m.min_clearance_m)) s.clearance.push_back(m.min_clearance_m);
  s.accel.push_back(m.max_accel_mps2);
  s.replan_ms.insert(s.replan_ms.end(), m.replan_ms.begin(), m.replan_ms.end());
  s.step_us.push_back(m.step_us_mean);
  a.replans += m.replans;
  if (!m.success) ++a.failures[why_not(m)];
}

PlannerAggregate aggregate(const std::string& method, const std::vector<ScenarioResult>& set,
                           const std::map<std::string, double>& hpf_length) {
  PlannerAggregate a;
  a.method = method;
  Samples s;
  for (const ScenarioResult& r : set)
    for (const FlightMetrics& m : r.flights)
      if (m.method == method) count(m, hpf_length, a, s);
  a.time_med = median(s.time);
  a.length_med = median(s.length);
  a.length_ratio_med = median(s.length_ratio);
  a.speed_ratio_med = median(s.speed_ratio);
  a.speed_ratio_max = max_of(s.speed_ratio);
  a.kappa_ratio_med = median(s.kappa_ratio);
  a.kappa_ratio_max = max_of(s.kappa_ratio);
  a.clearance_med = median(s.clearance);
  a.clearance_min = min_of(s.clearance);
  a.accel_med = median(s.accel);
  a.replan_ms_med = median(s.replan_ms);
  a.replan_ms_max = max_of(s.replan_ms);
  a.step_us_mean = median(s.step_us);
  return a;
}

}  // namespace

ScenarioResult fly_scenario(const CompareCase& c, double max_time_s) {
  ScenarioResult r;
  r.file = c.file;
  r.scenario = c.scenario;
  for (Method m : kAllMethods) {
    std::vector<PlanRow> rows;
    r.flights.push_back(
        fly(c.scenario, c.base, c.baselines, m, max_time_s, c.record_paths ? &rows : nullptr));
    if (!c.record_paths) continue;
    MethodPath p{to_string(m), {}};
    for (std::size_t k = 0; k < rows.size(); k += 4) p.rows.push_back(rows[k]);
    r.paths.push_back(std::move(p));
  }
  return r;
}

CompareResult summarize(std::vector<ScenarioResult> scenarios, const CompareSettings& settings) {
  CompareResult r;
  r.settings = settings;
  r.scenarios = std::move(scenarios);
  std::map<std::string, double> hpf_length;
  for (const ScenarioResult& s : r.scenarios)
    for (const FlightMetrics& m : s.flights)
      if (m.method == "hpf" && m.reached) hpf_length[m.scenario] = m.path_length_m;
  for (Method m : kAllMethods)
    r.planners.push_back(aggregate(to_string(m), r.scenarios, hpf_length));
  return r;
}

}  // namespace coflow::planner
