// The link emulator's model: seeded, the loss and delay it is set to, bounded, and ordered
// or not as asked.
#include "coflow/netem/impairment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using coflow::netem::ImpairmentModel;
using coflow::netem::LinkImpairment;

constexpr std::int64_t kGap_ns = 1'000'000;  // a packet every millisecond

std::vector<std::int64_t> run(const LinkImpairment& p, int packets) {
  ImpairmentModel m(p);
  std::vector<std::int64_t> out;
  for (int i = 0; i < packets; ++i) {
    const auto r = m.admit(i * kGap_ns);
    out.push_back(r ? *r : -1);
  }
  return out;
}

TEST(Impairment, TheSameSeedGivesTheSameFatesAndAnotherSeedOthers) {
  LinkImpairment p;
  p.loss = 0.05;
  p.delay_ms = 20.0;
  p.jitter_ms = 10.0;
  p.seed = 7;
  EXPECT_EQ(run(p, 5000), run(p, 5000));
  LinkImpairment q = p;
  q.seed = 8;
  EXPECT_NE(run(p, 5000), run(q, 5000));
}

TEST(Impairment, IndependentLossIsTheFractionAskedFor) {
  LinkImpairment p;
  p.loss = 0.05;
  ImpairmentModel m(p);
  const int n = 200'000;
  for (int i = 0; i < n; ++i) m.admit(i * kGap_ns);
  const double loss = static_cast<double>(m.stats().dropped) / n;
  // Binomial: sd = sqrt(0.05 * 0.95 / 2e5) = 0.00049; 5 sd either side.
  EXPECT_NEAR(loss, 0.05, 0.0025);
}

TEST(Impairment, BurstyLossKeepsItsLongRunFractionAndComesInRuns) {
  LinkImpairment p;
  p.loss = 0.05;
  p.loss_burst = 4.0;
  const std::vector<std::int64_t> fates = run(p, 400'000);
  int lost = 0, runs = 0;
  for (std::size_t i = 0; i < fates.size(); ++i) {
    if (fates[i] >= 0) continue;
    ++lost;
    if (i == 0 || fates[i - 1] >= 0) ++runs;
  }
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(fates.size()), 0.05, 0.005);
  EXPECT_NEAR(static_cast<double>(lost) / runs, 4.0, 0.3);  // mean run length
}

TEST(Impairment, DelayStaysWithinItsJitterAndOvertakesOnlyWhenAllowed) {
  LinkImpairment p;
  p.delay_ms = 20.0;
  p.jitter_ms = 10.0;
  ImpairmentModel m(p);
  std::int64_t lo = INT64_MAX, hi = 0;
  for (int i = 0; i < 10'000; ++i) {
    const std::int64_t t = i * kGap_ns;
    const auto r = m.admit(t);
    ASSERT_TRUE(r.has_value());
    lo = std::min(lo, *r - t);
    hi = std::max(hi, *r - t);
  }
  EXPECT_GE(lo, 10'000'000);
  EXPECT_LE(hi, 30'000'000);
  EXPECT_LT(lo, 11'000'000);  // the whole range is used
  EXPECT_GT(hi, 29'000'000);
  // +-10 ms of jitter on packets 1 ms apart: many overtake.
  EXPECT_GT(m.stats().reordered, 1000u);

  p.reorder = false;
  const std::vector<std::int64_t> fifo = run(p, 10'000);
  for (std::size_t i = 1; i < fifo.size(); ++i) ASSERT_GE(fifo[i], fifo[i - 1]) << i;
}

TEST(Impairment, ACleanLinkLetsEveryPacketThroughAtOnce) {
  const std::vector<std::int64_t> fates = run(LinkImpairment{}, 1000);
  for (std::size_t i = 0; i < fates.size(); ++i)
    EXPECT_EQ(fates[i], static_cast<std::int64_t>(i) * kGap_ns);
}

TEST(Impairment, OutOfRangeSettingsAreNamed) {
  LinkImpairment p;
  p.loss = 1.0;
  EXPECT_STREQ(coflow::netem::validate(p), "loss");
  p.loss = std::nan("");
  EXPECT_STREQ(coflow::netem::validate(p), "loss");
  p.loss = 0.1;
  p.jitter_ms = -1.0;
  EXPECT_STREQ(coflow::netem::validate(p), "jitter_ms");
  p.jitter_ms = 1.0;
  EXPECT_EQ(coflow::netem::validate(p), nullptr);
}

}  // namespace
