#include "workcell/runtime/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace workcell::runtime {

Series::Series(const HistogramLayout& layout)
    : bin_ns_(layout.bin_ns),
      bin_count_(layout.bins),
      bins_(std::make_unique<std::atomic<std::uint64_t>[]>(layout.bins)) {
  if (bin_ns_ <= 0 || bin_count_ == 0)
    throw std::invalid_argument("histogram: bin width and bin count must be positive");
}

void Series::add(std::int64_t ns) {
  bump(count_, std::uint64_t{1});
  if (ns < min_.load(std::memory_order_relaxed)) min_.store(ns, std::memory_order_release);
  if (ns > max_.load(std::memory_order_relaxed)) max_.store(ns, std::memory_order_release);
  bump(sum_, ns);
  const std::int64_t bin = std::max<std::int64_t>(ns, 0) / bin_ns_;
  if (static_cast<std::uint64_t>(bin) < bin_count_)
    bump(bins_[static_cast<std::size_t>(bin)], std::uint64_t{1});
  else
    bump(overflow_, std::uint64_t{1});
}

void Series::copy_to(SeriesSnapshot& out) const {
  out.count = count_.load(std::memory_order_acquire);
  out.min_ns = out.count == 0 ? 0 : min_.load(std::memory_order_acquire);
  out.max_ns = out.count == 0 ? 0 : max_.load(std::memory_order_acquire);
  out.sum_ns = sum_.load(std::memory_order_acquire);
  out.bin_ns = bin_ns_;
  out.bins.resize(bin_count_);
  for (std::size_t i = 0; i < bin_count_; ++i) out.bins[i] = bins_[i].load(std::memory_order_acquire);
  out.overflow = overflow_.load(std::memory_order_acquire);
}

std::int64_t SeriesSnapshot::percentile_ns(double q) const {
  if (count == 0) return 0;
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    seen += bins[i];
    if (seen >= rank) return std::min(static_cast<std::int64_t>(i + 1) * bin_ns, max_ns);
  }
  return max_ns;
}

namespace {
// µs with three decimals (ns resolution): no binary noise in the file.
double us(double ns) { return std::round(ns) / 1e3; }
double us(std::int64_t ns) { return us(static_cast<double>(ns)); }
}  // namespace

nlohmann::ordered_json to_json(const SeriesSnapshot& s) {
  nlohmann::ordered_json j;
  j["count"] = s.count;
  j["min_us"] = us(s.min_ns);
  j["mean_us"] = us(s.mean_ns());
  j["p50_us"] = us(s.percentile_ns(0.50));
  j["p99_us"] = us(s.percentile_ns(0.99));
  j["max_us"] = us(s.max_ns);
  nlohmann::ordered_json bins = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.bins.size(); ++i)
    if (s.bins[i] != 0) bins.push_back({us(static_cast<std::int64_t>(i) * s.bin_ns), s.bins[i]});
  j["histogram"] = {{"bin_us", us(s.bin_ns)},
                    {"bins", std::move(bins)},
                    {"overflow_from_us", us(static_cast<std::int64_t>(s.bins.size()) * s.bin_ns)},
                    {"overflow", s.overflow}};
  return j;
}

}  // namespace workcell::runtime
