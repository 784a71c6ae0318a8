#pragma once
// One `coflow launch` flight across a NetTeam's computers, with the links impaired as a
// plan says (a loss and delay per computer, a cut of one computer for a while once the
// team cruises), and what came of it: the outcome, the internal force's distribution, the
// holds and how soon they came after a cut, each input's longest silence, and each
// computer's traffic while cruising. The Wi-Fi system test and the benchmark fly these.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coflow/netem/net_team.hpp"

namespace coflow::netem {

struct LinkPlan {
  LinkImpairment impairment;
  bool flight_controller_too{false};  // its flight-controller side's traffic too
  std::vector<std::string> exempt;    // never traffic to or from these addresses
};

struct CutPlan {
  int computer{0};           // 1-based
  double after_cruise_s{2};  // once the planner says "cruising", this much later
  double for_s{1};           // then restored
};

struct FlightPlan {
  std::string scenario;  // file
  std::string clock{"wall"};
  std::map<int, LinkPlan> links;  // computer -> its impairment (the rest clean)
  std::optional<CutPlan> cut;
  double traffic_from_cruise_s{1.0};  // the traffic window opens this long after cruising
  double traffic_window_s{5.0};       // and lasts this long (shorter if the flight ends)
  double timeout_s{300.0};
  // A packet capture of the onboard network (tshark on the bridge) into this file, for the
  // traffic by topic (tests/bench/traffic_by_topic.py); "" = none.
  std::filesystem::path capture;
};

struct AgentOutcome {
  std::string final_mode;
  int holds{0};                         // entries into hold
  int lands{0};                         // entries into land
  double hold_after_cut_ms{-1};         // first hold after the cut began (-1: none)
  double nominal_after_restore_ms{-1};  // back to nominal after the cut ended (-1: not)
  nlohmann::json input_gaps;            // the agent summary's
  // Every silence of an input that passed its time-out ("no hold without a cause").
  std::uint64_t silences_over_timeout{0};
};

struct FlightOutcome {
  int exit_code{-1};
  bool reached{false};
  double arrival_time_s{-1};
  double internal_force_p50_n{0}, internal_force_p99_n{0}, internal_force_max_n{0};
  double max_speed_mps{0};  // the payload's (summary)
  double min_clearance_m{0};
  double final_altitude_m{0};  // the payload's last recorded z
  int planner_holds{0};
  std::vector<AgentOutcome> agents;  // agent i at i-1
  // Bytes per second over the traffic window, per computer (1-based), IP level.
  std::map<int, LinkBytes> rate;
  double window_s{0};
  double window_from_epoch_s{0}, window_to_epoch_s{0};  // the window in CLOCK_REALTIME
  nlohmann::json summary;
  std::string failure;  // why the flight could not be flown or judged ("" when it was)
  std::string log_tail;
};

// Flies `plan` on `team` (whose team file `team_file` names its computers) into `out`.
FlightOutcome fly(NetTeam& team, const std::filesystem::path& team_file, const FlightPlan& plan,
                  const std::filesystem::path& out);

// The values of a column of truth.csv, appended to `values`; false when the file or column
// is missing.
bool truth_column(const std::filesystem::path& truth_csv, const std::string& column,
                  std::vector<double>& values);

nlohmann::json outcome_json(const FlightOutcome& o);

}  // namespace coflow::netem
