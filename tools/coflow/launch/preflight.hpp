#pragma once
// coflow launch's pre-flight (docs/deployment.md, section 5): nothing starts unless every
// computer passes every check. Versions (coflow and every binary it will run), the copies
// (content-addressed), the scenario checked there, a DDS discovery probe between all the
// computers, and clock offsets over the ssh round trip.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "launch/plan.hpp"

namespace coflow::tools {

class StopSource;

// A failure of one computer, said in one line.
struct PreflightError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The ssh and scp programs and how long a computer may take to answer.
struct Reach {
  std::string ssh_path, scp_path;
  double timeout_s{65.0};
  const StopSource* stop{nullptr};
};

Reach reach_of(const Team& team, const StopSource& stop);

// Versions, copies and `coflow check` there (what --install-units needs too); returns how
// many files were copied. Throws PreflightError.
int check_and_copy(const std::vector<ComputerPlan>& plans, const Reach& r);

// The whole pre-flight, its progress on stderr after `me`; the clock offsets per computer
// ({"offset_ms", "round_trip_ms"}) for the summary. Throws PreflightError.
nlohmann::json preflight(std::vector<ComputerPlan>& plans, const Team& team, const Reach& r,
                         const std::string& partition, const std::string& me);

}  // namespace coflow::tools
