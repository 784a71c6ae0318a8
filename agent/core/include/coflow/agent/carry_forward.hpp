#pragma once
// Wall clock: an input as of the cycle's instant. On the wall clock every input is some time old
// when a cycle uses it (a pose its latency, a peer's target or the leader's setpoint the time since
// it came), and two agents that cycle a fraction of a millisecond apart saw the same moving
// quantity one period apart or not, at random: at 0.8 m/s, 4 mm of a peer's target that the
// formation's distance term turned into a jolt of the velocity reference, which the stiff grasp
// felt (docs/results.md, "Wall clock"). Each is carried to the cycle's instant (the onboard
// state's, or now on a timer cycle) along its velocity, by an age in which no two computers' clocks
// are mixed. Pure: the process passes the stamps and its own receipt and cycle times.
#include <Eigen/Core>
#include <cstdint>

#include "coflow/agent/controller.hpp"

namespace coflow::agent {

// `position_m` as of `age_s` later, moving at `velocity_mps`; the age counts up to
// `max_age_s` (the input's timeout: beyond it the input is stale anyway). A NaN or negative
// age, or a NaN velocity, carries nothing.
Eigen::Vector3d carry_forward(const Eigen::Vector3d& position_m,
                              const Eigen::Vector3d& velocity_mps, double age_s, double max_age_s);

// How far an input is carried while it is still fresh [s]: its timeout counts from its
// receipt (`heard_ns`), its age from its settled receipt (`settled_ns`, up to
// ArrivalClock::kMaxLate_ns earlier), so the bound is the timeout plus that difference.
// Bounded by the timeout alone, an input that fell silent stood still for up to 20 ms before
// its failsafe took over, and then the setpoint jumped onto the braking curve: 1.7 N on the
// payload, one agent cut off over a link with 20 ms of jitter.
double fresh_carry_s(double timeout_s, std::int64_t heard_ns, std::int64_t settled_ns);

// The same for a pose, whose age also counts its latency as its bridge stamped it
// (exposure to publication, clamped to [0, timeout_s]: a bridge's clock cannot stretch it).
double pose_carry_s(double latency_s, double timeout_s, std::int64_t heard_ns,
                    std::int64_t settled_ns);

// A pose's age now [s]: its latency as its bridge stamped it (exposure to publication, the
// bridge's clock) plus the time since it came (`heard_ns` to `now_ns`, ours).
double pose_age_s(std::uint64_t exposure_ns, std::uint64_t published_ns, std::int64_t heard_ns,
                  std::int64_t now_ns);

// The onboard state as of `age_s` later (at most `max_age_s`): the attitude turned by its
// body rates, the joints moved at theirs, the position along the velocity. For a cycle
// whose state did not come (a timer cycle; the onboard stream late): without it the
// attitude law acts on an attitude that has already moved on, as if its sensors had
// stopped. The velocities stay: their change is what the controller is working out.
void carry_state(ControlState& state, double age_s, double max_age_s);

// Wall clock: when a sample would have come had its delivery been as fast as the stream's
// fastest lately. Each sample's (receipt - stamp) is the two computers' clock offset plus
// that delivery's latency; its minimum over the window is the offset plus the fastest
// latency, so a sample that took longer (a slow delivery, a receiving thread woken late) is
// that much older than the time since it came. The agent carries its inputs to its onboard
// state's settled receipt, an instant the same for every agent cycling on one estimate
// (each agent's own wake-up falls 0.1-0.5 ms apart from the others': docs/results.md,
// "Wall clock", finding 4). The stamp is the sender's clock and the receipt ours: only
// their difference and its minimum are used, never one clock for the other.
class ArrivalClock {
 public:
  // The receipt as of the fastest delivery: at most `heard_ns`, and at most kMaxLate_ns
  // before it. The window is two blocks of kBlock samples (the minimum over the last kBlock
  // to 2 kBlock). A sample without a stamp (0) is as it came.
  std::int64_t settle(std::uint64_t stamp_ns, std::int64_t heard_ns);

  static constexpr int kBlock = 200;  // 1 s of a 200 Hz stream: a minimum every 1-2 s
  // Delivery jitter and a receiving thread woken late are milliseconds. Stamps that fall
  // further behind than this are not the sender's time any more (an estimator that froze,
  // a simulated world catching up, a sender's clock stepped): settling back further would
  // carry every input from an instant that is not this cycle's.
  static constexpr std::int64_t kMaxLate_ns = 20'000'000;

 private:
  std::int64_t current_min_ns_{0}, previous_min_ns_{0};
  int in_block_{0};
  bool have_previous_{false};
};

// The interval each cycle steps the core by: how far the onboard estimator's clock (the
// clock the vehicle moves on: the simulator's, or the flight controller's) moved since the
// previous cycle, as its last sample's stamp plus our time since that sample came. It
// times the formation's descent and the plate's roll-shift rate; the formation target
// itself rides on the centroid setpoint and does not sum these intervals (formation.hpp).
class EstimatorClock {
 public:
  // `first_dt_s` the first time; after that within [0, max_dt_s] (a stall, or an estimator
  // that restarted its clock, is a bounded step; never backwards). An estimate less than
  // max_dt_s behind the furthest one so far steps by 0 and keeps that mark, so that the
  // steps add up to the estimator's time however the cycles fall between samples.
  double step(std::uint64_t sample_ns, std::int64_t heard_ns, std::int64_t now_ns,
              double first_dt_s, double max_dt_s);

 private:
  std::int64_t last_ns_{-1};
};

}  // namespace coflow::agent
