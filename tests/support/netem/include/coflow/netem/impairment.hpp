#pragma once
// What a lossy, jittery link does to each packet, drawn from a seeded generator: dropped,
// or let through after a delay. Pure: the caller passes each packet's arrival time and
// releases it when told (tests/support/netem/netem_main.cpp does, on a Linux NFQUEUE).
//
// Loss is independent per packet (`loss_burst` <= 1) or comes in bursts (a Gilbert model:
// a "bad" state that drops everything, entered so that the long-run loss is `loss`, left
// after `loss_burst` packets on average), as on Wi-Fi, where a fade or a collision takes
// several packets at once. Delay is `delay_ms` plus a uniform draw in +-`jitter_ms`,
// never below zero; with `reorder` a packet whose draw is shorter overtakes the ones
// before it, without it the link stays first in, first out.

#include <cstdint>
#include <optional>
#include <random>
#include <string>

namespace coflow::netem {

struct LinkImpairment {
  double loss{0.0};        // [0, 1] long-run fraction of packets dropped
  double loss_burst{1.0};  // [packets] mean length of a loss burst; <= 1: independent losses
  double delay_ms{0.0};    // [ms] one-way delay added to every packet let through
  double jitter_ms{0.0};   // [ms] +- uniform around delay_ms
  bool reorder{true};      // a shorter draw overtakes (false: first in, first out)
  std::uint64_t seed{1};
};

// nullptr when usable, else the name of the first bad field.
const char* validate(const LinkImpairment& p);
// "loss 5 %, delay 20 +- 10 ms, reordering, seed 7" for logs and tables.
std::string describe(const LinkImpairment& p);

struct ImpairmentStats {
  std::uint64_t packets{0};    // offered
  std::uint64_t dropped{0};    // by `loss`
  std::uint64_t delayed{0};    // let through with a delay > 0
  std::uint64_t reordered{0};  // released before a packet that came earlier
  std::int64_t max_delay_ns{0};
};

class ImpairmentModel {
 public:
  explicit ImpairmentModel(const LinkImpairment& p);
  // A packet arriving at `arrival_ns`: nullopt when dropped, else when to release it (at or
  // after arrival_ns).
  std::optional<std::int64_t> admit(std::int64_t arrival_ns);
  const ImpairmentStats& stats() const { return stats_; }

 private:
  bool lose();
  LinkImpairment p_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  bool bad_{false};
  double enter_bad_{0.0};  // per packet, good -> bad (Gilbert)
  double leave_bad_{1.0};  // per packet, bad -> good
  std::int64_t last_release_ns_{0};
  ImpairmentStats stats_;
};

}  // namespace coflow::netem
