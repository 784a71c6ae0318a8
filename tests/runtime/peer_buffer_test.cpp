// runtime::PeerBuffer: a peer's sample of exactly tick k-1 (lockstep) and the newest fresh
// one (wall clock), whatever order the samples arrive in.
#include "coflow/runtime/peer_buffer.hpp"

#include <gtest/gtest.h>

namespace {

using Buffer = coflow::runtime::PeerBuffer<int, 4>;
using Put = Buffer::Put;

TEST(PeerBuffer, GivenNoSampleThenNothingIsThere) {
  const Buffer b(3);
  EXPECT_EQ(b.at_step(0, 0), nullptr);
  EXPECT_EQ(b.newest(1), nullptr);
  EXPECT_EQ(b.newest_step(2), -1);
  EXPECT_EQ(b.heard_ns(2), -1);
  EXPECT_EQ(b.newest_fresh(0, 100, 1000), nullptr);
}

TEST(PeerBuffer, GivenAFasterPeerThenTickKStillSeesItsStateOfKMinus1) {
  Buffer b(2);
  ASSERT_EQ(b.put(1, 6, 60, 10), Put::kStored);
  ASSERT_EQ(b.put(1, 7, 70, 11), Put::kStored);  // the peer answered k = 7 already
  ASSERT_NE(b.at_step(1, 6), nullptr);
  EXPECT_EQ(*b.at_step(1, 6), 60);  // tick 7 uses exactly 6
  EXPECT_EQ(*b.at_step(1, 7), 70);
  EXPECT_EQ(b.at_step(1, 5), nullptr);  // not kept: two ticks only
  EXPECT_EQ(*b.newest(1), 70);
  EXPECT_EQ(b.newest_step(1), 7);
}

TEST(PeerBuffer, GivenASampleOlderThanItsSlotThenItIsNotKeptButProvesThePeerAlive) {
  Buffer b(2);
  b.put(0, 8, 80, 100);
  EXPECT_EQ(b.put(0, 6, 60, 200), Put::kStale);  // same parity as 8: would replace a newer tick
  EXPECT_EQ(*b.at_step(0, 8), 80);
  EXPECT_EQ(b.at_step(0, 6), nullptr);
  EXPECT_EQ(b.heard_ns(0), 200);
  EXPECT_EQ(b.put(0, 7, 70, 300), Put::kStored);  // the other slot is free for 7
  EXPECT_EQ(*b.newest(0), 80);                    // 7 is not newer than 8
}

TEST(PeerBuffer, GivenAStalePeerThenTheWallClockViewDropsIt) {
  Buffer b(2);
  b.put(0, 3, 30, 1000);
  EXPECT_EQ(*b.newest_fresh(0, 1500, 500), 30);  // exactly at the limit: fresh
  EXPECT_EQ(b.newest_fresh(0, 1501, 500), nullptr);
}

TEST(PeerBuffer, GivenAnIndexOutsideTheTeamThenItIsRefused) {
  Buffer b(2);
  EXPECT_EQ(b.put(2, 0, 1, 0), Put::kOutOfRange);
  EXPECT_EQ(b.put(-1, 0, 1, 0), Put::kOutOfRange);
  EXPECT_EQ(b.newest(2), nullptr);
  // A team larger than the capacity is bounded by it: nothing is written past the array.
  Buffer big(64);
  EXPECT_EQ(big.peers(), 4);
  EXPECT_EQ(big.put(4, 0, 1, 0), Put::kOutOfRange);
}

// GIVEN a peer at step 1500 WHEN its samples come from step 0 again (it was started again and
// counts anew) THEN they are its newest, not stale; a reordered sample a few ticks late is
// still stale.
TEST(PeerBuffer, GivenAPeerStartedAgainThenItsNewStepsAreTaken) {
  Buffer b(2);
  b.put(0, 1500, 15, 1000);
  EXPECT_EQ(b.put(0, 1490, 14, 1001), Put::kStale);
  EXPECT_EQ(b.restarts(0), 0);
  EXPECT_EQ(b.put(0, 0, 1, 2000), Put::kStored);
  EXPECT_EQ(b.restarts(0), 1);
  EXPECT_EQ(b.newest_step(0), 0);
  EXPECT_EQ(*b.newest(0), 1);
  EXPECT_EQ(b.at_step(0, 1500), nullptr);
  EXPECT_EQ(b.put(0, 1, 2, 2005), Put::kStored);
  EXPECT_EQ(*b.newest(0), 2);
}

}  // namespace
