#include "workcell/line/object_queue.hpp"

#include <gtest/gtest.h>

namespace workcell::line {
namespace {

TEST(EncoderCounter, CountsTheTravelAcrossTheWrap) {
  const EncoderCounter counter(16, 1e-4);
  EXPECT_EQ(counter.reading(65536 + 7), 7u);
  EXPECT_EQ(counter.counts_between(65530, 4), 10);   // forward over the wrap
  EXPECT_EQ(counter.counts_between(4, 65530), -10);  // and backwards
  EXPECT_EQ(counter.counts_between(100, 32867), 32767);
  EXPECT_EQ(counter.counts_between(100, 32868), -32768);  // half a wrap or more reads backwards
}

TEST(ObjectQueue, AnEntryFollowsTheEncoderAcrossTheCounterWrap) {
  const EncoderCounter counter(16, 1e-4);
  ObjectQueue queue(counter);
  const std::int64_t capture = 65536 - 3000;  // 300 mm before the counter wraps
  queue.add({1, "rectangle", 0.05, 0.03, 0.0, counter.reading(capture)});
  const auto& entry = queue.entries().front();
  EXPECT_NEAR(queue.position(entry, counter.reading(capture + 2000)), 0.25, 1e-12);
  EXPECT_NEAR(queue.position(entry, counter.reading(capture + 12000)), 1.25, 1e-12);  // the reading has wrapped
  EXPECT_LT(counter.reading(capture + 12000), counter.reading(capture));
}

TEST(ObjectQueue, TwoPartsInTheCameraWindowAtOnceKeepTheirOwnPositions) {
  const EncoderCounter counter(32, 1e-4);
  ObjectQueue queue(counter);
  queue.add({1, "a", 0.01, 0.0, 0.0, counter.reading(1000)});
  queue.add({2, "b", 0.01, 0.04, 0.5, counter.reading(1300)});  // 30 mm behind the first
  ASSERT_EQ(queue.entries().size(), 2u);
  const auto now = counter.reading(5000);
  EXPECT_NEAR(queue.position(*queue.find(1), now), 0.41, 1e-12);
  EXPECT_NEAR(queue.position(*queue.find(2), now), 0.38, 1e-12);
}

TEST(ObjectQueue, AnEntryLeavesOnceWithItsOutcomeAndReason) {
  const EncoderCounter counter(24, 1e-4);
  ObjectQueue queue(counter);
  queue.add({1, "a", 0.0, 0.0, 0.0, 0});
  queue.add({2, "b", 0.0, 0.0, 0.0, 500});
  queue.add({3, "gear", 0.0, 0.0, 0.0, 900});
  const auto rejected = queue.remove(3, Outcome::rejected, "unknown", 1.0, 900);
  const auto served = queue.remove(1, Outcome::served, "robot 1", 12.0, 9000);
  EXPECT_FALSE(queue.remove(1, Outcome::missed, "again", 13.0, 9100));  // already gone
  ASSERT_EQ(queue.entries().size(), 1u);
  EXPECT_EQ(queue.entries().front().id, 2);
  EXPECT_EQ(queue.find(1), nullptr);
  ASSERT_TRUE(rejected && served);
  EXPECT_EQ(served->entry.id, 1);
  EXPECT_EQ(served->outcome, Outcome::served);
  EXPECT_EQ(served->reason, "robot 1");
  EXPECT_NEAR(served->position, 0.9, 1e-12);
  EXPECT_STREQ(to_string(rejected->outcome), "rejected");
}

}  // namespace
}  // namespace workcell::line
