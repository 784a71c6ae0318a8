#include "coflow/netem/team_flight.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

namespace coflow::netem {

namespace fs = std::filesystem;
using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

namespace {

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return json();
  return json::parse(in, nullptr, false);
}

// A number of `j` (missing, null or not a number: `fallback`).
double num(const json& j, const char* key, double fallback) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return fallback;
  return j[key].get<double>();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

// "... FAILSAFE agent=2 mode=hold faults=peer t_ns=123 step=4" -> (2, "hold", 123).
bool failsafe_line(const std::string& line, int& agent, std::string& mode, std::int64_t& t_ns) {
  const auto at = line.find("FAILSAFE agent=");
  if (at == std::string::npos) return false;
  std::istringstream in(line.substr(at + 15));
  std::string rest;
  in >> agent;
  while (in >> rest) {
    if (rest.rfind("mode=", 0) == 0) mode = rest.substr(5);
    if (rest.rfind("t_ns=", 0) == 0) t_ns = std::stoll(rest.substr(5));
  }
  return !mode.empty();
}

double epoch_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Drains the launcher's output until `until` (or its exit).
void run_until(coflow::testing::Child& c, SteadyClock::time_point until) {
  while (SteadyClock::now() < until && c.running()) {
    c.drain();
    std::this_thread::sleep_for(
        std::min<SteadyClock::duration>(std::chrono::milliseconds(20), until - SteadyClock::now()));
  }
}

}  // namespace

bool truth_column(const fs::path& truth_csv, const std::string& column,
                  std::vector<double>& values) {
  std::ifstream in(truth_csv);
  std::string line;
  if (!std::getline(in, line)) return false;
  int index = -1, k = 0;
  std::istringstream header(line);
  for (std::string name; std::getline(header, name, ','); ++k) {
    if (name == column) index = k;
  }
  if (index < 0) return false;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int i = 0; i <= index && std::getline(row, cell, ','); ++i) {
    }
    try {
      values.push_back(std::stod(cell));
    } catch (const std::exception&) {
      // a row cut short by a killed writer: not a value
    }
  }
  return true;
}

FlightOutcome fly(NetTeam& team, const fs::path& team_file, const FlightPlan& plan,
                  const fs::path& out) {
  using namespace std::chrono_literals;
  FlightOutcome o;
  for (const auto& [i, link] : plan.links) {
    if (!team.impair(i, link.impairment, link.flight_controller_too, link.exempt)) {
      o.failure = "cannot impair computer " + std::to_string(i) + ": " + team.why();
      return o;
    }
  }
  fs::remove_all(out);
  std::unique_ptr<coflow::testing::Child> capture;
  if (!plan.capture.empty() && fs::exists("/usr/bin/tshark")) {
    capture = std::make_unique<coflow::testing::Child>(
        "/usr/sbin/ip", std::vector<std::string>{"netns", "exec", team.hub(), "/usr/bin/tshark",
                                                 "-q", "-i", "br0", "-w", plan.capture.string()});
    if (!capture->wait_for_line("Capturing on", std::chrono::seconds(10))) {
      o.failure = "tshark did not start";
      return o;
    }
  }
  coflow::testing::Child c(
      "/usr/sbin/ip", team.launcher({"--team", team_file.string(), "--scenario", plan.scenario,
                                     "--out", out.string(), "--clock", plan.clock, "--verbose"}));
  const auto deadline = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                 std::chrono::duration<double>(plan.timeout_s));
  const auto cruising = c.wait_for_line(
      "-> cruising",
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now()));
  std::int64_t cut_ns = -1, restore_ns = -1;
  if (cruising) {
    const auto t0 = SteadyClock::now();
    auto at = [&](double s) {
      return t0 +
             std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
    };
    // The events in time order: traffic window, cut, restore.
    struct Event {
      double t_s;
      int kind;  // 0 window opens, 1 window closes, 2 cut, 3 restore
    };
    std::vector<Event> events = {{plan.traffic_from_cruise_s, 0},
                                 {plan.traffic_from_cruise_s + plan.traffic_window_s, 1}};
    if (plan.cut) {
      events.push_back({plan.cut->after_cruise_s, 2});
      events.push_back({plan.cut->after_cruise_s + plan.cut->for_s, 3});
    }
    std::sort(events.begin(), events.end(),
              [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
    std::map<int, LinkBytes> first;
    SteadyClock::time_point opened{};
    for (const Event& e : events) {
      run_until(c, at(e.t_s));
      if (!c.running() && e.kind != 1) continue;
      switch (e.kind) {
        case 0:
          for (int i = 1; i <= team.size(); ++i) first[i] = team.bytes(i);
          opened = SteadyClock::now();
          o.window_from_epoch_s = epoch_s();
          break;
        case 1:
          if (opened == SteadyClock::time_point{}) break;
          o.window_s = std::chrono::duration<double>(SteadyClock::now() - opened).count();
          o.window_to_epoch_s = epoch_s();
          for (int i = 1; i <= team.size(); ++i) {
            const LinkBytes b = team.bytes(i), a = first[i];
            LinkBytes r;
            const double w = std::max(o.window_s, 1e-3);
            r.rx = static_cast<long long>(static_cast<double>(b.rx - a.rx) / w);
            r.tx = static_cast<long long>(static_cast<double>(b.tx - a.tx) / w);
            r.rx_flight_controller = static_cast<long long>(
                static_cast<double>(b.rx_flight_controller - a.rx_flight_controller) / w);
            r.tx_flight_controller = static_cast<long long>(
                static_cast<double>(b.tx_flight_controller - a.tx_flight_controller) / w);
            o.rate[i] = r;
          }
          break;
        case 2:
          team.cut(plan.cut->computer);
          cut_ns = coflow::testing::monotonic_ns();
          break;
        case 3:
          team.restore(plan.cut->computer);
          restore_ns = coflow::testing::monotonic_ns();
          break;
      }
    }
  } else {
    o.failure = "the team never cruised";
  }
  const auto code = c.wait_exit(std::chrono::duration_cast<std::chrono::milliseconds>(
      std::max<SteadyClock::duration>(deadline - SteadyClock::now(), 1s)));
  o.exit_code = code ? *code : -1;
  if (!code && o.failure.empty()) o.failure = "the launch did not end in time";
  for (const auto& [i, link] : plan.links) team.clear_impairment(i);
  if (capture) {
    capture->signal(SIGINT);
    capture->wait_exit(10s);
  }
  if (plan.cut && cut_ns >= 0 && restore_ns < 0) team.restore(plan.cut->computer);
  c.drain();
  for (std::size_t i = c.lines().size() > 30 ? c.lines().size() - 30 : 0; i < c.lines().size(); ++i)
    o.log_tail += c.lines()[i] + "\n";

  o.summary = read_json(out / "summary.json");
  if (o.summary.is_object()) {
    o.reached = o.summary.contains("reached") && o.summary["reached"].is_boolean() &&
                o.summary["reached"].get<bool>();
    o.arrival_time_s = num(o.summary, "arrival_time_s", -1.0);
    o.max_speed_mps = num(o.summary, "max_speed_mps", 0.0);
    o.min_clearance_m = num(o.summary, "min_clearance_m", 0.0);
  } else if (o.failure.empty()) {
    o.failure = "no summary.json";
  }
  std::vector<double> force, z;
  truth_column(out / "truth.csv", "internal_force_n", force);
  truth_column(out / "truth.csv", "payload_z", z);
  o.internal_force_p50_n = quantile(force, 0.50);
  o.internal_force_p99_n = quantile(force, 0.99);
  o.internal_force_max_n = force.empty() ? 0.0 : *std::max_element(force.begin(), force.end());
  o.final_altitude_m = z.empty() ? 0.0 : z.back();
  o.planner_holds = static_cast<int>(num(read_json(out / "planner_summary.json"), "team_holds", 0));
  for (int i = 1;; ++i) {
    const json a = read_json(out / ("coflow_agent_" + std::to_string(i) + "_summary.json"));
    if (!a.is_object()) break;
    AgentOutcome ag;
    ag.final_mode = a.contains("final_mode") && a["final_mode"].is_string()
                        ? a["final_mode"].get<std::string>()
                        : std::string();
    const json events = a.contains("failsafe_events") ? a["failsafe_events"] : json::array();
    for (const auto& e : events) {
      if (e.value("mode", "") == "hold") ++ag.holds;
      if (e.value("mode", "") == "land") ++ag.lands;
    }
    ag.input_gaps = a.value("input_gaps", json::object());
    for (const char* k : {"setpoint", "pose"}) {
      if (ag.input_gaps.contains(k))
        ag.silences_over_timeout +=
            static_cast<std::uint64_t>(num(ag.input_gaps[k], "over_timeout", 0));
    }
    if (ag.input_gaps.contains("peers")) {
      for (const auto& [id, g] : ag.input_gaps["peers"].items())
        ag.silences_over_timeout += static_cast<std::uint64_t>(num(g, "over_timeout", 0));
    }
    o.agents.push_back(ag);
  }
  // How soon each agent held after the cut, and came back after it ended.
  for (const std::string& line : c.lines()) {
    int agent = 0;
    std::string mode;
    std::int64_t t_ns = -1;
    if (!failsafe_line(line, agent, mode, t_ns) || agent < 1 ||
        agent > static_cast<int>(o.agents.size()))
      continue;
    AgentOutcome& ag = o.agents[static_cast<std::size_t>(agent - 1)];
    if (cut_ns >= 0 && mode == "hold" && t_ns >= cut_ns && ag.hold_after_cut_ms < 0)
      ag.hold_after_cut_ms = 1e-6 * static_cast<double>(t_ns - cut_ns);
    if (restore_ns >= 0 && mode == "nominal" && t_ns >= restore_ns &&
        ag.nominal_after_restore_ms < 0)
      ag.nominal_after_restore_ms = 1e-6 * static_cast<double>(t_ns - restore_ns);
  }
  return o;
}

json outcome_json(const FlightOutcome& o) {
  json j;
  j["exit_code"] = o.exit_code;
  j["reached"] = o.reached;
  j["arrival_time_s"] = o.arrival_time_s;
  j["internal_force_n"] = {{"p50", o.internal_force_p50_n},
                           {"p99", o.internal_force_p99_n},
                           {"max", o.internal_force_max_n}};
  j["max_speed_mps"] = o.max_speed_mps;
  j["min_clearance_m"] = o.min_clearance_m;
  j["final_altitude_m"] = o.final_altitude_m;
  j["planner_holds"] = o.planner_holds;
  json agents = json::array();
  for (const AgentOutcome& a : o.agents) {
    agents.push_back({{"final_mode", a.final_mode},
                      {"holds", a.holds},
                      {"lands", a.lands},
                      {"hold_after_cut_ms", a.hold_after_cut_ms},
                      {"nominal_after_restore_ms", a.nominal_after_restore_ms},
                      {"silences_over_timeout", a.silences_over_timeout},
                      {"input_gaps", a.input_gaps}});
  }
  j["agents"] = agents;
  json rate = json::object();
  for (const auto& [i, r] : o.rate) {
    rate[std::to_string(i)] = {
        {"rx_Bps", r.rx}, {"tx_Bps", r.tx}, {"rx_air_Bps", r.rx_air()}, {"tx_air_Bps", r.tx_air()}};
  }
  j["traffic"] = rate;
  j["traffic_window_s"] = o.window_s;
  j["traffic_window_epoch_s"] = {o.window_from_epoch_s, o.window_to_epoch_s};
  if (!o.failure.empty()) j["failure"] = o.failure;
  return j;
}

}  // namespace coflow::netem
