#pragma once
// Timing statistics an executive keeps while it runs: each quantity (wake-up latency, execution
// time) is a Series of integer nanoseconds with count, min, max, sum and a fixed-bin histogram;
// percentiles come from the histogram. Everything is allocated at construction, so recording
// allocates nothing.
//
// One thread records (the executive), others may read at any time: every field is a single-writer
// atomic (plain moves on x86), and the writer brackets each batch of updates with a StatsSequence
// so a reader can copy a consistent snapshot and retry if a batch was in progress.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace workcell::runtime {

// 1 µs bins up to 5 ms by default, then one overflow bin. Min, max and mean stay exact.
struct HistogramLayout {
  std::int64_t bin_ns = 1000;
  std::size_t bins = 5000;
};

// A copy of a Series, readable at leisure.
struct SeriesSnapshot {
  std::uint64_t count = 0;
  std::int64_t min_ns = 0;  // 0 when count is 0
  std::int64_t max_ns = 0;
  std::int64_t sum_ns = 0;
  std::int64_t bin_ns = 0;
  std::vector<std::uint64_t> bins;  // bins[i]: values in [i·bin_ns, (i+1)·bin_ns); negatives in bin 0
  std::uint64_t overflow = 0;       // values ≥ bins.size()·bin_ns

  double mean_ns() const { return count == 0 ? 0.0 : static_cast<double>(sum_ns) / static_cast<double>(count); }
  // The q-quantile (0 < q ≤ 1) to the histogram's resolution: the upper edge of the bin holding it,
  // at most the max. When it lies in the overflow bin, the max (an upper bound).
  std::int64_t percentile_ns(double q) const;
};

// Writer-side accumulation. Single writer; update only between StatsSequence::begin and end.
class Series {
 public:
  explicit Series(const HistogramLayout& layout);
  void add(std::int64_t ns);
  // Reader side; `out.bins` is sized on the first call and reused after.
  void copy_to(SeriesSnapshot& out) const;

 private:
  std::int64_t bin_ns_;
  std::size_t bin_count_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> min_{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> max_{std::numeric_limits<std::int64_t>::min()};
  std::atomic<std::int64_t> sum_{0};
  std::unique_ptr<std::atomic<std::uint64_t>[]> bins_;
  std::atomic<std::uint64_t> overflow_{0};
};

// The seqlock a writer holds around a batch of statistics updates.
class StatsSequence {
 public:
  void begin() { count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
  void end() { count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  // Reader: `copy` (acquire loads of the fields) until it ran while no batch was in progress.
  template <class Copy>
  void read(Copy&& copy) const;

 private:
  std::atomic<std::uint64_t> count_{0};  // odd: a batch is in progress
};

// Single-writer increment of a shared counter: release, so a reader that sees the new value also
// sees the batch's odd sequence count.
template <class T>
void bump(std::atomic<T>& counter, T by = 1) {
  counter.store(counter.load(std::memory_order_relaxed) + by, std::memory_order_release);
}

// {count, min_us, mean_us, p50_us, p99_us, max_us, histogram: {bin_us, bins: [[lower_us, count]...]
// (non-empty bins only), overflow_from_us, overflow}}.
nlohmann::ordered_json to_json(const SeriesSnapshot& s);

template <class Copy>
void StatsSequence::read(Copy&& copy) const {
  for (;;) {
    const std::uint64_t before = count_.load(std::memory_order_acquire);
    if ((before & 1) == 0) {
      copy();
      if (count_.load(std::memory_order_relaxed) == before) return;
    }
    std::this_thread::yield();  // readers are not real-time: let a preempted writer finish
  }
}

}  // namespace workcell::runtime
