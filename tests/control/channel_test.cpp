#include "workcell/control/channel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

using namespace workcell;

namespace {

using control::Channel;
using control::Reader;
using control::Stamped;

struct Payload {
  int a = 0;
  double b = 0.0;
  std::array<int, 4> values{};
};

TEST(Channel, LatestIsEmptyBeforeAnyPublish) {
  Channel<Payload> ch;
  EXPECT_FALSE(ch.latest().has_value());
  Reader<Payload> r(ch);
  EXPECT_FALSE(r.latest().has_value());
  EXPECT_FALSE(r.fresh().has_value());
  Stamped<Payload> out;
  EXPECT_FALSE(ch.next(out, 0));
}

TEST(Channel, ReadersGetCopies) {
  Channel<Payload> ch;
  ch.publish(Payload{1, 2.5, {1, 2, 3, 4}}, 0.5);
  auto got = ch.latest();
  ASSERT_TRUE(got);
  got->value.a = 99;
  got->value.values[2] = -7;
  got->time = 123.0;
  const auto again = ch.latest();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->value.a, 1);
  EXPECT_EQ(again->value.values[2], 3);
  EXPECT_EQ(again->time, 0.5);

  // A reader's value is a copy too.
  Reader<Payload> r(ch);
  auto fresh = r.fresh();
  ASSERT_TRUE(fresh);
  fresh->value.b = -1.0;
  EXPECT_EQ(ch.latest()->value.b, 2.5);
  // Publishing afterwards does not change the copy already read.
  ch.publish(Payload{2, 3.5, {}}, 1.0);
  EXPECT_EQ(again->value.a, 1);
}

TEST(Channel, SequenceAndTimeStampEveryValue) {
  Channel<int> ch;
  for (int i = 0; i < 5; ++i) {
    ch.publish(10 * i, 0.1 * i);
    const auto s = ch.latest();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->sequence, static_cast<std::uint64_t>(i + 1));  // 1 for the first value
    EXPECT_EQ(s->value, 10 * i);
    EXPECT_DOUBLE_EQ(s->time, 0.1 * i);
  }
}

// The reader's next fresh value is `value`, number `sequence`, and then there is none.
void expect_fresh_once(Reader<int>& r, int value, std::uint64_t sequence) {
  const auto f = r.fresh();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->value, value);
  EXPECT_EQ(f->sequence, sequence);
  EXPECT_FALSE(r.fresh());
}

TEST(Channel, FreshReturnsEachNewValueOnce) {
  Channel<int> ch;
  Reader<int> r(ch);
  ch.publish(7, 1.0);
  expect_fresh_once(r, 7, 1u);
  EXPECT_FALSE(r.fresh());  // seen
  // latest() still gives it, any number of times.
  ASSERT_TRUE(r.latest());
  EXPECT_EQ(r.latest()->value, 7);

  ch.publish(8, 2.0);
  expect_fresh_once(r, 8, 2u);

  // The latest-value slot keeps only the newest: two publishes between reads give the second,
  // and its sequence tells the reader one was missed.
  ch.publish(9, 3.0);
  ch.publish(10, 4.0);
  expect_fresh_once(r, 10, 4u);
}

TEST(Channel, ReadersAreIndependent) {
  Channel<int> ch;
  Reader<int> a(ch), b(ch);
  ch.publish(1, 0.0);
  EXPECT_TRUE(a.fresh());
  EXPECT_FALSE(a.fresh());
  ASSERT_TRUE(b.fresh());  // b has not seen it yet
  EXPECT_FALSE(b.fresh());
  // A reader made after the publish still sees the value as fresh.
  Reader<int> c(ch);
  EXPECT_TRUE(c.fresh());
}

// A transport that records every write and serves them as a queue.
template <class T>
class RecordingTransport final : public control::Transport<T> {
 public:
  explicit RecordingTransport(std::vector<Stamped<T>>& log) : log_(log) {}
  void write(const Stamped<T>& value) override { log_.push_back(value); }
  bool read_latest(Stamped<T>& out) const override {
    if (log_.empty()) return false;
    out = log_.back();
    return true;
  }
  bool read_next(Stamped<T>& out, std::uint64_t after) override {
    for (const auto& v : log_)
      if (v.sequence > after) {
        out = v;
        return true;
      }
    return false;
  }

 private:
  std::vector<Stamped<T>>& log_;
};

TEST(Channel, UsesTheGivenTransport) {
  std::vector<Stamped<int>> log;
  Channel<int> ch;
  ch.use(std::make_unique<RecordingTransport<int>>(log));
  EXPECT_FALSE(ch.latest());
  ch.publish(3, 0.25);
  ch.publish(4, 0.5);
  ch.publish(5, 0.75);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].value, 3);
  EXPECT_EQ(log[0].sequence, 1u);
  EXPECT_DOUBLE_EQ(log[0].time, 0.25);
  EXPECT_EQ(log[2].value, 5);
  EXPECT_EQ(log[2].sequence, 3u);
  ASSERT_TRUE(ch.latest());
  EXPECT_EQ(ch.latest()->value, 5);

  // The reader follows the transport's semantics: this one is a queue, so every value comes in
  // order (the default slot would give only the newest).
  Reader<int> r(ch);
  std::vector<int> seen;
  while (const auto f = r.fresh()) seen.push_back(f->value);
  EXPECT_EQ(seen, (std::vector<int>{3, 4, 5}));
}

}  // namespace
