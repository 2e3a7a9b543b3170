#pragma once
// BoundedQueue<T, N>: a single-producer, single-consumer ring of N values, lock-free. Nothing is
// lost silently: when the ring is full a write is refused and counted (dropped_newest), so the
// consumer sees every value it was given in order. read_latest (the newest value written, even
// one the full ring refused) works from any thread; read_next pops and is for the one consumer.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "workcell/control/channel.hpp"
#include "workcell/runtime/atomic_words.hpp"
#include "workcell/runtime/latest_value.hpp"

namespace workcell::runtime {

template <class T, std::size_t N>
class BoundedQueue final : public control::Transport<T> {
  static_assert(N >= 1);

 public:
  // The producer thread.
  void write(const control::Stamped<T>& value) override {
    latest_.write(value);
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    // acquire: the consumer has finished copying the slot it freed before we reuse it
    if (tail - head_.load(std::memory_order_acquire) == N) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return;
    }
    slots_[tail % N] = value;
    tail_.store(tail + 1, std::memory_order_release);  // publishes the slot
  }
  bool read_latest(control::Stamped<T>& out) const override { return latest_.read_latest(out); }
  // The consumer thread: pops the oldest value newer than `after`.
  bool read_next(control::Stamped<T>& out, std::uint64_t after) override {
    std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    bool found = false;
    while (head != tail && !found) {
      const control::Stamped<T>& slot = slots_[head % N];
      if (slot.sequence > after) {
        out = slot;
        found = true;
      }
      ++head;
    }
    head_.store(head, std::memory_order_release);
    return found;
  }

  // Writes refused because the ring was full. Any thread.
  std::uint64_t dropped_newest() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};  // next to read; written by the consumer
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};  // next to write; written by the producer
  std::atomic<std::uint64_t> dropped_{0};
  alignas(kCacheLine) std::array<control::Stamped<T>, N> slots_{};
  LatestValue<T> latest_;
};

}  // namespace workcell::runtime
