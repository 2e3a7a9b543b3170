#pragma once
// OverwritingRing<T, N>: a single-producer, single-consumer ring of the N newest values,
// lock-free. The producer never waits and never refuses: when the ring is full it drops the
// oldest value (counted, dropped_oldest) to make room. The consumer may be copying that very
// value, so both move the read index with a compare-exchange and whoever moves it owns the value:
// a consumer that loses discards its copy (it may be torn; the slot words are atomics, so that is
// not a data race) and tries the next. Each value is thus either read once, in order, or counted
// dropped. read_latest (the newest value written) works from any thread; read_next is for the one
// consumer.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "workcell/control/channel.hpp"
#include "workcell/runtime/atomic_words.hpp"
#include "workcell/runtime/latest_value.hpp"

namespace workcell::runtime {

template <class T, std::size_t N>
class OverwritingRing final : public control::Transport<T> {
  static_assert(N >= 1);

 public:
  // The producer thread.
  void write(const control::Stamped<T>& value) override {
    latest_.write(value);
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    std::uint64_t head = head_.load(std::memory_order_acquire);
    // Full: take the oldest. If the exchange fails the consumer has just read it, and there is room.
    if (tail - head == N &&
        head_.compare_exchange_strong(head, head + 1, std::memory_order_acq_rel, std::memory_order_acquire))
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    slots_[tail % N].store(value);  // after the acquire above: never before the consumer let go
    tail_.store(tail + 1, std::memory_order_release);
  }
  bool read_latest(control::Stamped<T>& out) const override { return latest_.read_latest(out); }
  // The consumer thread: the oldest value still held that is newer than `after`.
  bool read_next(control::Stamped<T>& out, std::uint64_t after) override {
    std::uint64_t head = head_.load(std::memory_order_acquire);
    while (head != tail_.load(std::memory_order_acquire)) {
      control::Stamped<T> candidate;
      slots_[head % N].load(candidate);
      // On failure `head` is reloaded: the producer dropped this value while we copied it.
      if (!head_.compare_exchange_strong(head, head + 1, std::memory_order_acq_rel, std::memory_order_acquire))
        continue;
      ++head;
      if (candidate.sequence > after) {
        out = candidate;
        return true;
      }
    }
    return false;
  }

  // Values the producer overwrote before the consumer read them. Any thread.
  std::uint64_t dropped_oldest() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};  // next to read; moved by both
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};  // next to write; written by the producer
  std::atomic<std::uint64_t> dropped_{0};
  alignas(kCacheLine) std::array<AtomicWords<control::Stamped<T>>, N> slots_{};
  LatestValue<T> latest_;
};

}  // namespace workcell::runtime
