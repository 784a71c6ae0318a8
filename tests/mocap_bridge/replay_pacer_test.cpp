// mocap::ReplayPacer: a recording's frames due at the run's time, at the recorded pace.
#include "coflow/mocap/replay_pacer.hpp"

#include <gtest/gtest.h>

namespace {

TEST(ReplayPacer, GivenRateOneThenFramesKeepTheirSpacingFromTheStart) {
  coflow::mocap::ReplayPacer p(1.0);
  EXPECT_FALSE(p.started());
  p.start(5'000'000'000);
  EXPECT_TRUE(p.started());
  EXPECT_EQ(p.due_ns(1'403'715'273'262'142'976), 5'000'000'000);  // the first frame: at once
  EXPECT_EQ(p.due_ns(1'403'715'273'272'142'976), 5'010'000'000);  // 10 ms later in the capture
}

TEST(ReplayPacer, GivenRateTwoThenTheCaptureRunsTwiceAsFast) {
  coflow::mocap::ReplayPacer p(2.0);
  p.start(0);
  EXPECT_EQ(p.due_ns(1'000'000'000), 0);
  EXPECT_EQ(p.due_ns(3'000'000'000), 1'000'000'000);
}

}  // namespace
