#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "workcell/runtime/statistics.hpp"

using namespace workcell::runtime;

TEST(Series, SummaryAndPercentilesFromTheHistogram) {
  Series s(HistogramLayout{1000, 200});
  for (int i = 0; i < 100; ++i) s.add(i * 1000 + 500);  // one value in each of the bins 0..99
  SeriesSnapshot out;
  s.copy_to(out);
  EXPECT_EQ(out.count, 100u);
  EXPECT_EQ(out.min_ns, 500);
  EXPECT_EQ(out.max_ns, 99'500);
  EXPECT_DOUBLE_EQ(out.mean_ns(), 50'000.0);
  EXPECT_EQ(out.percentile_ns(0.50), 50'000);  // the 50th value is in bin 49: [49, 50) µs
  EXPECT_EQ(out.percentile_ns(0.99), 99'000);
  EXPECT_EQ(out.percentile_ns(1.0), 99'500);  // the last bin's edge is capped at the max
  EXPECT_EQ(out.overflow, 0u);
}

TEST(Series, OverflowAndNegativeValues) {
  Series s(HistogramLayout{1000, 10});
  s.add(-5);  // clocks are monotonic, but a bin is never indexed below 0
  for (int i = 0; i < 9; ++i) s.add(20'000);
  SeriesSnapshot out;
  s.copy_to(out);
  EXPECT_EQ(out.bins[0], 1u);
  EXPECT_EQ(out.overflow, 9u);
  EXPECT_EQ(out.min_ns, -5);
  EXPECT_EQ(out.percentile_ns(0.99), 20'000);  // in the overflow bin: the max bounds it
  const auto j = to_json(out);
  EXPECT_EQ(j["count"], 10u);
  EXPECT_EQ(j["histogram"]["overflow"], 9u);
  EXPECT_DOUBLE_EQ(j["histogram"]["overflow_from_us"].get<double>(), 10.0);
  ASSERT_EQ(j["histogram"]["bins"].size(), 1u);  // only non-empty bins are listed
}

TEST(Series, EmptyIsAllZero) {
  Series s(HistogramLayout{});
  SeriesSnapshot out;
  s.copy_to(out);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(out.min_ns, 0);
  EXPECT_EQ(out.max_ns, 0);
  EXPECT_EQ(out.percentile_ns(0.99), 0);
  EXPECT_THROW(Series(HistogramLayout{0, 10}), std::invalid_argument);
}

TEST(StatsSequence, ReadersSeeWholeBatches) {
  // The writer keeps a == b and the series' count equal to both; a reader copying between two
  // halves of a batch would see them differ.
  StatsSequence sequence;
  std::atomic<std::uint64_t> a{0}, b{0};
  Series series(HistogramLayout{1000, 16});
  constexpr std::uint64_t kBatches = 200'000;
  std::thread writer([&] {
    for (std::uint64_t i = 0; i < kBatches; ++i) {
      sequence.begin();
      bump(a, std::uint64_t{1});
      series.add(static_cast<std::int64_t>(i % 20) * 1000);
      bump(b, std::uint64_t{1});
      sequence.end();
    }
  });
  bool consistent = true;
  std::uint64_t seen = 0;
  SeriesSnapshot snap;
  while (seen < kBatches) {
    std::uint64_t ra = 0, rb = 0;
    sequence.read([&] {
      ra = a.load(std::memory_order_acquire);
      series.copy_to(snap);
      rb = b.load(std::memory_order_acquire);
    });
    consistent = consistent && ra == rb && snap.count == ra;
    seen = ra;
  }
  writer.join();
  EXPECT_TRUE(consistent);
}
