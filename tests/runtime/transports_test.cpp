#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "workcell/runtime/bounded_queue.hpp"
#include "workcell/runtime/latest_value.hpp"
#include "workcell/runtime/overwriting_ring.hpp"

using namespace workcell;
using control::Stamped;

namespace {

// A payload large enough to tear (nine words) whose checksum tells a torn copy.
struct Payload {
  std::uint64_t n = 0;
  double samples[6] = {};
  std::uint64_t checksum = 0;
};

std::uint64_t checksum_of(const Payload& p) {
  std::uint64_t h = p.n * 0x9e3779b97f4a7c15ULL;
  for (double s : p.samples) h = (h ^ static_cast<std::uint64_t>(s)) * 0x100000001b3ULL;
  return h;
}

Stamped<Payload> make(std::uint64_t n) {
  Payload p;
  p.n = n;
  for (int i = 0; i < 6; ++i) p.samples[i] = static_cast<double>(n * 7 + static_cast<std::uint64_t>(i));
  p.checksum = checksum_of(p);
  return {p, static_cast<double>(n) * 1e-3, n};
}

bool intact(const Stamped<Payload>& s) { return s.value.checksum == checksum_of(s.value) && s.value.n == s.sequence; }

Stamped<int> stamped(int v, std::uint64_t sequence) { return {v, 0.0, sequence}; }

// read_next gives first, first + 10, … last in turn, and then nothing; returns the last sequence.
template <class Transport>
std::uint64_t expect_in_order(Transport& t, int first, int last) {
  Stamped<int> out;
  std::uint64_t seen = 0;
  for (int expected = first; expected <= last; expected += 10) {
    EXPECT_TRUE(t.read_next(out, seen));
    EXPECT_EQ(out.value, expected);
    seen = out.sequence;
  }
  EXPECT_FALSE(t.read_next(out, seen));
  return seen;
}

constexpr std::uint64_t kStressValues = 1'000'000;

}  // namespace

TEST(LatestValue, HoldsTheNewestValue) {
  runtime::LatestValue<int> t;
  Stamped<int> out;
  EXPECT_FALSE(t.read_latest(out));
  EXPECT_FALSE(t.read_next(out, 0));
  t.write(stamped(10, 1));
  t.write(stamped(20, 2));
  ASSERT_TRUE(t.read_latest(out));
  EXPECT_EQ(out.value, 20);
  EXPECT_EQ(out.sequence, 2u);
  EXPECT_TRUE(t.read_next(out, 1));
  EXPECT_FALSE(t.read_next(out, 2));  // nothing newer than what the reader saw
  t.write(stamped(30, 3));            // the writer alternates copies: the third write reuses the first
  ASSERT_TRUE(t.read_next(out, 2));
  EXPECT_EQ(out.value, 30);
}

TEST(LatestValue, BehindAChannelAndReader) {
  control::Channel<int> channel;
  channel.use(std::make_unique<runtime::LatestValue<int>>());
  control::Reader<int> reader(channel);
  EXPECT_FALSE(reader.fresh());
  channel.publish(1, 0.1);
  channel.publish(2, 0.2);
  const auto fresh = reader.fresh();
  ASSERT_TRUE(fresh);
  EXPECT_EQ(fresh->value, 2);  // a latest-value transport gives the newest
  EXPECT_DOUBLE_EQ(fresh->time, 0.2);
  EXPECT_FALSE(reader.fresh());
}

TEST(BoundedQueue, RefusesWritesWhenFullAndKeepsOrder) {
  runtime::BoundedQueue<int, 4> q;
  Stamped<int> out;
  EXPECT_FALSE(q.read_latest(out));
  for (int i = 1; i <= 6; ++i) q.write(stamped(i * 10, static_cast<std::uint64_t>(i)));
  EXPECT_EQ(q.dropped_newest(), 2u);  // 5 and 6 did not fit
  ASSERT_TRUE(q.read_latest(out));
  EXPECT_EQ(out.value, 60);  // the newest written, even though the ring refused it
  std::uint64_t seen = expect_in_order(q, 10, 40);
  q.write(stamped(70, 7));  // room again, across the wrap
  ASSERT_TRUE(q.read_next(out, seen));
  EXPECT_EQ(out.value, 70);
}

TEST(BoundedQueue, SkipsValuesTheReaderAlreadySaw) {
  runtime::BoundedQueue<int, 8> q;
  for (int i = 1; i <= 3; ++i) q.write(stamped(i, static_cast<std::uint64_t>(i)));
  Stamped<int> out;
  ASSERT_TRUE(q.read_next(out, 2));
  EXPECT_EQ(out.sequence, 3u);
  EXPECT_FALSE(q.read_next(out, 0));  // 1 and 2 were consumed on the way
}

TEST(BoundedQueue, BehindAChannelDeliversEveryValue) {
  control::Channel<int> channel;
  channel.use(std::make_unique<runtime::BoundedQueue<int, 8>>());
  control::Reader<int> reader(channel);
  for (int i = 1; i <= 3; ++i) channel.publish(i, 0.0);
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(reader.fresh()->value, i);
  EXPECT_FALSE(reader.fresh());
  EXPECT_EQ(reader.latest()->value, 3);
}

TEST(OverwritingRing, DropsTheOldestWhenFull) {
  runtime::OverwritingRing<int, 4> r;
  Stamped<int> out;
  EXPECT_FALSE(r.read_next(out, 0));
  for (int i = 1; i <= 6; ++i) r.write(stamped(i * 10, static_cast<std::uint64_t>(i)));
  EXPECT_EQ(r.dropped_oldest(), 2u);  // 10 and 20 made room
  ASSERT_TRUE(r.read_latest(out));
  EXPECT_EQ(out.value, 60);
  expect_in_order(r, 30, 60);
  EXPECT_EQ(r.dropped_oldest(), 2u);
}

TEST(LatestValueStress, ReadersNeverSeeATornValue) {
  runtime::LatestValue<Payload> t;
  std::atomic<bool> failed{false};
  auto reader = [&] {
    std::uint64_t last = 0;
    Stamped<Payload> out;
    while (last < kStressValues) {  // ends when the last value is seen: bounded by count, not time
      if (!t.read_latest(out)) continue;
      if (!intact(out) || out.sequence < last) {
        if (!failed.exchange(true))
          ADD_FAILURE() << "after " << last << ": sequence " << out.sequence << ", n " << out.value.n << ", checksum "
                        << (out.value.checksum == checksum_of(out.value) ? "ok" : "bad");
      }
      last = out.sequence;
    }
  };
  std::thread r1(reader), r2(reader);
  for (std::uint64_t n = 1; n <= kStressValues; ++n) t.write(make(n));
  r1.join();
  r2.join();
  EXPECT_FALSE(failed);
}

// The consumer of a SPSC transport against a producer writing kStressValues: every value arrives
// intact and in order, or is counted dropped.
template <class Transport, class Dropped>
void stress_spsc(Transport& t, Dropped dropped) {
  std::atomic<bool> done{false};
  std::uint64_t delivered = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  bool all_intact = true;
  std::thread consumer([&] {
    Stamped<Payload> out;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);  // before the read: nothing after it is missed
      if (t.read_next(out, last)) {
        ordered = ordered && out.sequence > last;
        all_intact = all_intact && intact(out);
        last = out.sequence;
        ++delivered;
      } else if (finished) {
        return;
      }
    }
  });
  for (std::uint64_t n = 1; n <= kStressValues; ++n) t.write(make(n));
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_TRUE(ordered);
  EXPECT_TRUE(all_intact);
  EXPECT_EQ(delivered + dropped(), kStressValues);
  EXPECT_GT(delivered, 0u);
}

TEST(BoundedQueueStress, EveryValueArrivesInOrderOrIsCountedDropped) {
  auto q = std::make_unique<runtime::BoundedQueue<Payload, 64>>();
  stress_spsc(*q, [&] { return q->dropped_newest(); });
}

TEST(OverwritingRingStress, EveryValueArrivesInOrderOrIsCountedDropped) {
  auto r = std::make_unique<runtime::OverwritingRing<Payload, 64>>();
  stress_spsc(*r, [&] { return r->dropped_oldest(); });
}
