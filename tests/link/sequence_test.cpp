#include <gtest/gtest.h>

#include <cstdint>

#include "workcell/link/sequence.hpp"

using namespace workcell::link;
using V = SequenceVerdict;

TEST(SequenceFilter, AcceptsTheFirstThenOnlyNewer) {
  SequenceFilter filter;
  EXPECT_FALSE(filter.started());
  EXPECT_EQ(filter.check(1000), V::accepted);
  EXPECT_EQ(filter.check(1001), V::accepted);
  EXPECT_EQ(filter.check(1005), V::accepted);  // a gap: 1002…1004 lost or still on their way
  EXPECT_EQ(filter.newest(), 1005u);
}

TEST(SequenceFilter, TellsDuplicatesReorderedAndLatePackets) {
  SequenceFilter filter;
  for (std::uint32_t s : {10u, 11u, 13u}) ASSERT_EQ(filter.check(s), V::accepted);
  EXPECT_EQ(filter.check(13), V::duplicate);     // the newest again
  EXPECT_EQ(filter.check(11), V::duplicate);     // an older one seen before: replayed
  EXPECT_EQ(filter.check(12), V::out_of_order);  // overtaken by 13
  EXPECT_EQ(filter.check(12), V::duplicate);     // and its copy
  EXPECT_EQ(filter.newest(), 13u);

  for (std::uint32_t s = 14; s <= 13 + SequenceFilter::kWindow; ++s) ASSERT_EQ(filter.check(s), V::accepted);
  const std::uint32_t newest = 13 + SequenceFilter::kWindow;
  EXPECT_EQ(filter.check(newest - (SequenceFilter::kWindow - 1)), V::duplicate);  // the window's oldest
  EXPECT_EQ(filter.check(newest - SequenceFilter::kWindow), V::late);             // past it
  EXPECT_EQ(filter.check(10), V::late);
  EXPECT_EQ(filter.newest(), newest);
}

TEST(SequenceFilter, AJumpClearsTheWindow) {
  SequenceFilter filter;
  for (std::uint32_t s = 1; s <= 10; ++s) ASSERT_EQ(filter.check(s), V::accepted);
  EXPECT_EQ(filter.check(110), V::accepted);
  EXPECT_EQ(filter.check(109), V::out_of_order);  // never seen, though 10 was
  EXPECT_EQ(filter.check(10), V::late);
}

TEST(SequenceFilter, WrapsAroundTwoToTheThirtyTwo) {
  SequenceFilter filter;
  EXPECT_EQ(filter.check(0xFFFF'FFFE), V::accepted);
  EXPECT_EQ(filter.check(0xFFFF'FFFF), V::accepted);
  EXPECT_EQ(filter.check(2), V::accepted);  // 1 skipped (senders also skip 0)
  EXPECT_EQ(filter.check(1), V::out_of_order);
  EXPECT_EQ(filter.check(0xFFFF'FFFF), V::duplicate);
  EXPECT_EQ(filter.check(0xFFFF'FFFD), V::out_of_order);
  EXPECT_EQ(filter.check(0xFFFF'FFF0), V::out_of_order);
  EXPECT_EQ(filter.check(0xFFFF'FFC0), V::late);  // 66 before 2
  EXPECT_EQ(filter.newest(), 2u);
}

TEST(SequenceFilter, HalfTheSequenceSpaceAwayIsLateEitherWay) {
  SequenceFilter filter;
  ASSERT_EQ(filter.check(5), V::accepted);
  EXPECT_EQ(filter.check(5 + 0x8000'0000u), V::late);
  EXPECT_EQ(filter.check(4 + 0x8000'0000u), V::accepted);  // 2³¹ − 1 ahead
  EXPECT_EQ(filter.check(5), V::late);                     // now 2³¹ − 1 behind
}

TEST(SequenceFilter, ResetAcceptsAnySequenceNext) {
  SequenceFilter filter;
  ASSERT_EQ(filter.check(5000), V::accepted);
  EXPECT_EQ(filter.check(1), V::late);
  filter.reset();
  EXPECT_EQ(filter.check(1), V::accepted);
  EXPECT_EQ(filter.check(2), V::accepted);
  EXPECT_EQ(filter.check(1), V::duplicate);
}

TEST(LinkCounters, CountEachFateOnceInReceived) {
  LinkCounters c;
  c.count(V::accepted);
  c.count(V::accepted);
  c.count(V::duplicate);
  c.count(V::out_of_order);
  c.count(V::late);
  c.count(DecodeStatus::bad_checksum);
  c.count(DecodeStatus::wrong_version);
  c.count(DecodeStatus::out_of_range);
  c.count(DecodeStatus::too_short);
  c.count_foreign();
  EXPECT_EQ(c, (LinkCounters{.received = 10,
                             .accepted = 2,
                             .foreign = 1,
                             .malformed = 2,
                             .bad_checksum = 1,
                             .wrong_version = 1,
                             .duplicate = 1,
                             .out_of_order = 1,
                             .late = 1}));
  EXPECT_EQ(c.rejected(), 8u);
}
