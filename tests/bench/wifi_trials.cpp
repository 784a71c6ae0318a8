// coflow_wifi_trials: the team over an emulated Wi-Fi, many flights per condition, in one
// run (docs/deployment.md, "Wi-Fi"). Four computers as network namespaces on one bridge
// (the simulator with its flight-controller side on an address of its own, the planner,
// agent 1, agent 2), `coflow launch` over ssh on the wall clock, the links impaired by
// coflow_netem: "over the air" is every computer's traffic but the simulator's
// flight-controller side (local on a real aircraft). Writes every flight's outcome to
// OUT/trials.json and the table to OUT/table.md. Needs root (namespaces, iptables).
//
//   coflow_wifi_trials --out /tmp/wifi --flights 10 [--scenario FILE ...] [--only NAME ...]
//                      [--team-size N] [--seed S] [--flights-of NAME=N ...]
//                      [--binaries BUILD_DIR --profile TEAM_XML --sim-link-clean]
//
// --binaries flies another build (an earlier commit's build tree, with its team.xml as
// --profile); --sim-link-clean then spares the simulator's computer and everything to and
// from it, as "over the air" was measured before the simulator's flight-controller side had
// an address of its own (issue #24's own measurements of main).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "coflow/netem/team_flight.hpp"

namespace {

namespace fs = std::filesystem;
using coflow::netem::FlightOutcome;
using coflow::netem::FlightPlan;
using coflow::netem::LinkImpairment;
using coflow::netem::LinkPlan;
using nlohmann::json;

// One condition of the campaign: its impairments, made for a team of n agents whose
// computers are 1 (sim), 2 (planner), 3.. (agents).
struct Condition {
  std::string name;
  std::string what;
  // The impairment of every computer over the air (flight-controller side clean), or of
  // every link (`every_link`).
  std::optional<LinkImpairment> air;
  bool every_link{false};
  std::optional<coflow::netem::CutPlan> cut;
  std::map<int, std::int64_t> clock_offset_ns;  // computer -> offset
  // A hot-standby planner on a computer of its own (the last), and the primary killed in the
  // middle of the avoidance (docs/failsafe.md, "A second planner").
  bool standby{false};
  bool kill_primary{false};
  // The last agent's computer with `restart: on-failure`, and that agent killed (SIGKILL) this
  // long after it started (docs/failsafe.md, "Restart and rejoin"); 0: not killed.
  bool restart{false};
  double kill_agent_after_s{0.0};
};

LinkImpairment loss(double p, double delay_ms = 0, double jitter_ms = 0) {
  LinkImpairment l;
  l.loss = p;
  l.delay_ms = delay_ms;
  l.jitter_ms = jitter_ms;
  return l;
}

std::vector<Condition> conditions(int agents) {
  const int last_agent = 2 + agents;  // agent n's computer
  std::vector<Condition> c;
  c.push_back({"clean", "no impairment", std::nullopt, false, std::nullopt, {}});
  c.push_back({"loss5", "5 % loss each way, over the air", loss(0.05), false, std::nullopt, {}});
  c.push_back({"loss5_delay20",
               "5 % loss + 20 +- 10 ms delay with reordering, over the air",
               loss(0.05, 20, 10),
               false,
               std::nullopt,
               {}});
  c.push_back({"loss20", "20 % loss each way, over the air", loss(0.20), false, std::nullopt, {}});
  c.push_back({"cut1",
               "agent " + std::to_string(agents) + "'s computer cut off for 1 s",
               std::nullopt,
               false,
               coflow::netem::CutPlan{last_agent, 2.0, 1.0},
               {}});
  c.push_back({"cut10",
               "agent " + std::to_string(agents) + "'s computer cut off for 10 s",
               std::nullopt,
               false,
               coflow::netem::CutPlan{last_agent, 2.0, 10.0},
               {}});
  c.push_back({"loss5_delay20_cut1",
               "5 % loss + 20 +- 10 ms over the air, and agent " + std::to_string(agents) +
                   "'s computer cut off for 1 s",
               loss(0.05, 20, 10),
               false,
               coflow::netem::CutPlan{last_agent, 1.0, 1.0},
               {}});
  c.push_back({"loss2_every_link",
               "2 % loss on every link, the flight controller's included",
               loss(0.02),
               true,
               std::nullopt,
               {}});
  c.push_back(
      {"clock_offset50",
       "the planner's clock 50 ms ahead, agent " + std::to_string(agents) + "'s 50 ms behind",
       std::nullopt,
       false,
       std::nullopt,
       {{2, 50'000'000}, {last_agent, -50'000'000}}});
  Condition standby{"standby_clean", "a standby planner on a computer of its own, no fault",
                    std::nullopt,    false,
                    std::nullopt,    {}};
  standby.standby = true;
  c.push_back(standby);
  Condition kill = standby;
  kill.name = "standby_kill_primary";
  kill.what = "the primary planner killed (SIGKILL) 0.8 s of plan after the first obstacle";
  kill.kill_primary = true;
  c.push_back(kill);
  Condition restart{"restart_kill_agent",
                    "agent " + std::to_string(agents) +
                        " killed (SIGKILL) mid-flight on a computer that restarts it",
                    std::nullopt,
                    false,
                    std::nullopt,
                    {}};
  restart.restart = true;
  restart.kill_agent_after_s = 8.0;
  c.push_back(restart);
  return c;
}

std::vector<coflow::netem::ComputerSpec> computers(int agents, const Condition& cond,
                                                   bool flight_controller_side) {
  std::vector<coflow::netem::ComputerSpec> v;
  v.push_back({"sim", {"sim"}, flight_controller_side, "", {}});
  v.push_back({"leader", {"planner"}, false, "", {}});
  for (int i = 1; i <= agents; ++i)
    v.push_back({"uav" + std::to_string(i), {"agent " + std::to_string(i)}, false, "", {}});
  if (cond.standby) v.push_back({"spare", {"planner standby"}, false, "", {}});
  if (cond.kill_primary) v[1].env["COFLOW_TEST_KILL_PLANNER_AFTER_OBSTACLE_TICKS"] = "160";
  if (cond.restart) v[1 + static_cast<std::size_t>(agents)].restart_on_failure = true;
  if (cond.kill_agent_after_s > 0)
    v[1 + static_cast<std::size_t>(agents)].env["COFLOW_TEST_KILL"] =
        "agent_" + std::to_string(agents) + "@" + std::to_string(cond.kill_agent_after_s);
  for (const auto& [i, ns] : cond.clock_offset_ns)
    v[static_cast<std::size_t>(i - 1)].env["COFLOW_CLOCK_OFFSET_NS"] = std::to_string(ns);
  return v;
}

// The scenario with a standby planner (a copy of `file` with `run: {standby_planner: true}`).
std::string with_standby(const std::string& file, const fs::path& dir) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find("\nrun:") != std::string::npos) return "";  // not this simple copy
  const fs::path out = dir / (fs::path(file).stem().string() + "_standby.yaml");
  std::ofstream(out) << text << "\nrun:\n  standby_planner: true\n";
  return out.string();
}

// The scenario with `agents` agents (a copy of `file` with team.agents replaced).
std::string with_team(const std::string& file, int agents, const fs::path& dir) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("agents:");
  if (at == std::string::npos) return file;
  const auto end = text.find('\n', at);
  text.replace(at, end - at, "agents: " + std::to_string(agents));
  const fs::path out =
      dir / (fs::path(file).stem().string() + "_n" + std::to_string(agents) + ".yaml");
  std::ofstream(out) << text;
  return out.string();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = "/tmp/coflow_wifi_trials";
  int flights = 10, agents = 2;
  std::uint64_t seed = 1;
  std::vector<std::string> scenarios;
  std::set<std::string> only;
  std::map<std::string, int> flights_of;  // condition -> flights, where not --flights
  fs::path binaries, profile;
  bool sim_link_clean = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "coflow_wifi_trials: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--out") {
      out = next();
    } else if (a == "--flights") {
      flights = std::stoi(next());
    } else if (a == "--flights-of") {
      const std::string v = next();
      const auto eq = v.find('=');
      if (eq == std::string::npos) {
        std::cerr << "coflow_wifi_trials: --flights-of needs NAME=N, not " << v << "\n";
        return 2;
      }
      flights_of[v.substr(0, eq)] = std::stoi(v.substr(eq + 1));
    } else if (a == "--scenario") {
      scenarios.push_back(next());
    } else if (a == "--only") {
      only.insert(next());
    } else if (a == "--team-size") {
      agents = std::stoi(next());
    } else if (a == "--seed") {
      seed = std::stoull(next());
    } else if (a == "--binaries") {
      binaries = next();
    } else if (a == "--profile") {
      profile = next();
    } else if (a == "--sim-link-clean") {
      sim_link_clean = true;
    } else {
      std::cerr << "coflow_wifi_trials: unknown option " << a << "\n";
      return 2;
    }
  }
  if (geteuid() != 0) {
    std::cerr << "coflow_wifi_trials: needs root (network namespaces, iptables)\n";
    return 2;
  }
  if (scenarios.empty()) {
    for (const char* s : {"single_obstacle", "multi_obstacle_k35"})
      scenarios.push_back(std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/" + s + ".yaml");
  }
  fs::create_directories(out);
  json all = json::array();
  std::ofstream table(out / "table.md");
  // The quick table of the run; tests/bench/wifi_table.py writes docs' from trials.json.
  table << "| scenario | condition | arrived | all landed | internal force p99 (median of flights) "
           "/ clean | max force (worst) | payload max speed (worst) | agent holds (total, of them "
           "with no input silent past its time-out) | planner holds "
           "| hold after cut (worst) | rx per agent computer, air / all | rx planner computer, "
           "air / all |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& scenario_file : scenarios) {
    const std::string plain_scenario = with_team(scenario_file, agents, out);
    const std::string standby_scenario = with_standby(plain_scenario, out);
    double clean_p99 = 0.0;
    for (const Condition& cond : conditions(agents)) {
      if (!only.empty() && only.count(cond.name) == 0) continue;
      const std::string scenario = cond.standby ? standby_scenario : plain_scenario;
      if (scenario.empty()) {
        std::cerr << "coflow_wifi_trials: " << plain_scenario << " has a run section already\n";
        return 2;
      }
      const fs::path dir = out / (fs::path(scenario).stem().string() + "_" + cond.name);
      fs::create_directories(dir);
      coflow::netem::NetTeam team(dir, computers(agents, cond, !sim_link_clean));
      if (!team.ok()) {
        std::cerr << "coflow_wifi_trials: " << team.why() << "\n";
        return 1;
      }
      if (!binaries.empty()) team.set_launcher(binaries / "tools/coflow");
      std::vector<fs::path> installs;
      for (int i = 1; i <= team.size(); ++i)
        installs.push_back(team.install("c" + std::to_string(i), true, binaries));
      const fs::path team_file = team.team_file(cond.name, installs, {}, profile);
      int arrived = 0, landed = 0, agent_holds = 0, uncaused_holds = 0, planner_holds = 0;
      std::vector<double> p99, speed, force_max, hold_ms;
      double rx_agent_air = 0, rx_agent = 0, rx_planner_air = 0, rx_planner = 0;
      int traffic_samples = 0;
      const int n_flights = flights_of.count(cond.name) ? flights_of[cond.name] : flights;
      for (int k = 0; k < n_flights; ++k) {
        FlightPlan plan;
        plan.scenario = scenario;
        plan.timeout_s = 240.0;
        plan.cut = cond.cut;
        // The first clean flight: its packets too, for the traffic by topic.
        if (cond.name == "clean" && k == 0) plan.capture = dir / "flight_0.pcap";
        if (cond.air) {
          for (int i = 1; i <= team.size(); ++i) {
            // The simulator's link clean, and nothing to or from it impaired, when asked.
            if (sim_link_clean && !cond.every_link && i == 1) continue;
            LinkPlan lp{*cond.air, cond.every_link, {}};
            if (sim_link_clean && !cond.every_link) lp.exempt.push_back(team.address(1));
            lp.impairment.seed = seed * 1000003ULL + static_cast<std::uint64_t>(k) * 101ULL +
                                 static_cast<std::uint64_t>(i);
            plan.links[i] = lp;
          }
        }
        const FlightOutcome o =
            coflow::netem::fly(team, team_file, plan, dir / ("flight_" + std::to_string(k)));
        json j = coflow::netem::outcome_json(o);
        j["scenario"] = fs::path(scenario).stem().string();
        j["condition"] = cond.name;
        j["flight"] = k;
        // The agents' setpoint: its largest jump and longest gap (a change of planner).
        double jump_m = 0, gap_s = 0;
        // A flight that never flew has no summary (null), or parts of one: nothing is read
        // from what is not an object (json's value() throws on anything else).
        const bool have_summary = o.summary.is_object();
        if (have_summary && o.summary.contains("agents") && o.summary["agents"].is_array()) {
          for (const json& a : o.summary["agents"]) {
            if (!a.is_object()) continue;
            jump_m = std::max(jump_m, a.value("setpoint_jump_max_m", 0.0));
            const json* gaps = a.contains("input_gaps") ? &a["input_gaps"] : nullptr;
            if (gaps != nullptr && gaps->is_object() && gaps->contains("setpoint") &&
                (*gaps)["setpoint"].is_object())
              gap_s = std::max(gap_s, (*gaps)["setpoint"].value("max_s", 0.0));
          }
        }
        j["setpoint_jump_max_m"] = jump_m;
        j["setpoint_gap_max_s"] = gap_s;
        if (have_summary && o.summary.contains("planner") && o.summary["planner"].is_object())
          j["planner_takeovers"] = o.summary["planner"].value("takeovers", 0);
        if (cond.restart)
          j["restarts"] = have_summary && o.summary.contains("restarts")
                              ? o.summary["restarts"].size()
                              : std::size_t{0};
        all.push_back(j);
        arrived += o.reached ? 1 : 0;
        p99.push_back(o.internal_force_p99_n);
        force_max.push_back(o.internal_force_max_n);
        speed.push_back(o.max_speed_mps);
        planner_holds += o.planner_holds;
        int holds = 0;
        bool all_landed = !o.agents.empty();
        for (const auto& a : o.agents) {
          holds += a.holds;
          if (a.holds > 0 && a.silences_over_timeout == 0 && !cond.cut) uncaused_holds += a.holds;
          if (a.hold_after_cut_ms >= 0) hold_ms.push_back(a.hold_after_cut_ms);
          all_landed = all_landed && a.final_mode == "land";
        }
        agent_holds += holds;
        landed += all_landed ? 1 : 0;
        if (!o.rate.empty()) {
          ++traffic_samples;
          rx_planner_air += static_cast<double>(o.rate.at(2).rx_air());
          rx_planner += static_cast<double>(o.rate.at(2).rx);
          for (int i = 3; i <= 2 + agents; ++i) {
            rx_agent_air = std::max(rx_agent_air, static_cast<double>(o.rate.at(i).rx_air()));
            rx_agent = std::max(rx_agent, static_cast<double>(o.rate.at(i).rx));
          }
        }
        std::printf(
            "%s %s flight %d: reached %d, p99 %.3f N, max %.3f N, speed %.3f m/s, holds %d, "
            "setpoint jump %.1f mm, gap %.1f ms%s\n",
            j["scenario"].get<std::string>().c_str(), cond.name.c_str(), k, o.reached ? 1 : 0,
            o.internal_force_p99_n, o.internal_force_max_n, o.max_speed_mps, holds,
            1e3 * j["setpoint_jump_max_m"].get<double>(),
            1e3 * j["setpoint_gap_max_s"].get<double>(),
            o.failure.empty() ? "" : (" (" + o.failure + ")").c_str());
        std::fflush(stdout);
        std::ofstream(out / "trials.json") << all.dump(1);
        if (!plan.capture.empty() && fs::exists(plan.capture)) {
          std::string cmd = "python3 " + std::string(COFLOW_SOURCE_DIR) +
                            "/tests/bench/traffic_by_topic.py " + plan.capture.string() +
                            " --from " + std::to_string(o.window_from_epoch_s) + " --to " +
                            std::to_string(o.window_to_epoch_s) + " --names";
          for (int i = 1; i <= team.size(); ++i) {
            cmd += " " + team.address(i) + "=" + team.spec(i).name;
            if (!team.flight_controller_address(i).empty())
              cmd += " " + team.flight_controller_address(i) + "=" + team.spec(i).name + "_fc";
          }
          cmd += " > " + (out / ("topics_" + fs::path(scenario).stem().string() + ".md")).string();
          if (std::system(cmd.c_str()) != 0)
            std::cerr << "coflow_wifi_trials: " << cmd << " failed\n";
        }
      }
      if (cond.name == "clean") clean_p99 = median(p99);
      char row[768];
      const double ratio = clean_p99 > 0 ? median(p99) / clean_p99 : 0.0;
      std::snprintf(row, sizeof row,
                    "| %s | %s | %d/%d | %d/%d | %.3f N (%.2fx) | %.3f N | %.3f m/s | %d (%d) | %d "
                    "| %s | %.0f / "
                    "%.0f kB/s | %.0f / %.0f kB/s |\n",
                    fs::path(scenario).stem().c_str(), cond.name.c_str(), arrived, n_flights,
                    landed, n_flights, median(p99), ratio,
                    force_max.empty() ? 0.0 : *std::max_element(force_max.begin(), force_max.end()),
                    speed.empty() ? 0.0 : *std::max_element(speed.begin(), speed.end()),
                    agent_holds, uncaused_holds, planner_holds,
                    hold_ms.empty() ? "-"
                                    : (std::to_string(static_cast<int>(
                                           *std::max_element(hold_ms.begin(), hold_ms.end()))) +
                                       " ms")
                                          .c_str(),
                    traffic_samples ? 1e-3 * rx_agent_air : 0.0,
                    traffic_samples ? 1e-3 * rx_agent : 0.0,
                    traffic_samples ? 1e-3 * rx_planner_air / traffic_samples : 0.0,
                    traffic_samples ? 1e-3 * rx_planner / traffic_samples : 0.0);
      table << row << std::flush;
      std::cout << row;
    }
  }
  return 0;
}
