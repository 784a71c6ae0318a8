#include "coflow/config/run_settings.hpp"

#include <cmath>

namespace coflow::config {

RunSettings load_run_settings(const Node& root) {
  const Node r = root.optional_child("run");
  r.reject_unknown({"control_rate_hz", "max_sim_time_s", "lockstep_timeout_s", "record_rate_hz",
                    "settle_time_s", "peer_loss_s"});
  RunSettings s;
  s.control_rate_hz = r.optional_double("control_rate_hz", s.control_rate_hz, 10.0, 2000.0);
  s.max_sim_time_s = r.optional_double("max_sim_time_s", s.max_sim_time_s, 0.1, 3600.0);
  s.lockstep_timeout_s = r.optional_double("lockstep_timeout_s", s.lockstep_timeout_s, 0.05, 600.0);
  s.record_rate_hz = r.optional_double("record_rate_hz", s.record_rate_hz, 1.0, 2000.0);
  s.settle_time_s = r.optional_double("settle_time_s", s.settle_time_s, 0.0, 60.0);
  s.peer_loss_s = r.optional_double("peer_loss_s", s.peer_loss_s, 0.05, 600.0);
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
