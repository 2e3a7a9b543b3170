#pragma once
// LatestValue<T>: a one-writer, many-reader latest-value transport, lock-free.
//
// A seqlock with two copies (the "latch" form of Linux's seqcount): write k (from 0) goes into copy
// k mod 2 under that copy's sequence count (odd while writing, 2k + 2 when done), then the count
// of completed writes is published. A reader that sees n completed copies write n − 1 and checks
// its count was 2n before and after; it retries only if the writer finished write n and started
// n + 1 in that copy meanwhile. So the writer never waits for readers, readers never see a torn
// value, each reader sees sequences in order, and a writer preempted in the middle of a write (a
// low-priority task publishing to a high-priority one on the same CPU) does not make readers
// spin: they read the other copy.
#include <atomic>
#include <cstdint>

#include "workcell/control/channel.hpp"
#include "workcell/runtime/atomic_words.hpp"
#include "workcell/runtime/clock.hpp"

namespace workcell::runtime {

template <class T>
class LatestValue final : public control::Transport<T> {
 public:
  // One writer thread.
  void write(const control::Stamped<T>& value) override {
    const std::uint64_t k = completed_.load(std::memory_order_relaxed);
    Copy& copy = copies_[k & 1];
    copy.sequence.store(2 * k + 1, std::memory_order_relaxed);  // odd: being written
    copy.value.store(value);                                    // release: ordered after the odd count
    copy.sequence.store(2 * k + 2, std::memory_order_release);
    completed_.store(k + 1, std::memory_order_release);
  }
  // Any thread, any number of readers. `out` is overwritten by a failed attempt, but only returned
  // whole.
  bool read_latest(control::Stamped<T>& out) const override {
    for (;;) {
      const std::uint64_t n = completed_.load(std::memory_order_acquire);
      if (n == 0) return false;
      // Write n − 1 exactly: taking a newer one found in that copy could hand this reader an older
      // value on its next call (from the other copy, still holding write n).
      const Copy& copy = copies_[(n - 1) & 1];
      if (copy.sequence.load(std::memory_order_acquire) == 2 * n) {
        copy.value.load(out);  // acquire loads: the check below cannot move above them
        if (copy.sequence.load(std::memory_order_relaxed) == 2 * n) return true;
      }
      cpu_relax();  // the writer has moved on twice meanwhile: read its newer value
    }
  }
  // The newest value if it is newer than `after`.
  bool read_next(control::Stamped<T>& out, std::uint64_t after) override {
    control::Stamped<T> latest;
    if (!read_latest(latest) || latest.sequence <= after) return false;
    out = latest;
    return true;
  }

 private:
  struct alignas(kCacheLine) Copy {
    std::atomic<std::uint64_t> sequence{0};
    AtomicWords<control::Stamped<T>> value;
  };
  Copy copies_[2];
  alignas(kCacheLine) std::atomic<std::uint64_t> completed_{0};
};

}  // namespace workcell::runtime
