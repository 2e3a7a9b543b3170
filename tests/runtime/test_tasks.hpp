#pragma once
// Fake tasks for the executive tests. Assertions are on counts, never on wall-clock values; the
// waits are bounded by a generous guard so a broken executive fails instead of hanging.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "workcell/control/task.hpp"

namespace workcell::runtime::testing {

// Records every release it was given.
class RecordingTask : public control::Task {
 public:
  explicit RecordingTask(std::string name, std::vector<std::string>* order = nullptr, std::mutex* order_mutex = nullptr)
      : name_(std::move(name)), order_(order), order_mutex_(order_mutex) {}
  std::string_view name() const override { return name_; }
  void step(const control::Release& r) override {
    {
      std::lock_guard lock(mutex_);
      releases_.push_back(r);
    }
    if (order_) {
      std::lock_guard lock(*order_mutex_);
      order_->push_back(name_);
    }
    before_count(calls_.load());
    calls_.fetch_add(1);
  }
  std::uint64_t calls() const { return calls_.load(); }
  std::vector<control::Release> releases() const {
    std::lock_guard lock(mutex_);
    return releases_;
  }

 protected:
  // Called with the number of earlier calls, before this one is counted.
  virtual void before_count(std::uint64_t) {}

 private:
  std::string name_;
  std::vector<std::string>* order_;
  std::mutex* order_mutex_;
  mutable std::mutex mutex_;
  std::vector<control::Release> releases_;
  std::atomic<std::uint64_t> calls_{0};
};

// Sleeps `stall` in its calls [first, first + count): a step longer than the period.
class StallingTask final : public RecordingTask {
 public:
  StallingTask(std::string name, std::uint64_t first, std::uint64_t count, std::chrono::nanoseconds stall)
      : RecordingTask(std::move(name)), first_(first), count_(count), stall_(stall) {}

 private:
  void before_count(std::uint64_t call) override {
    if (call >= first_ && call < first_ + count_) std::this_thread::sleep_for(stall_);
  }
  std::uint64_t first_, count_;
  std::chrono::nanoseconds stall_;
};

inline bool eventually(const std::function<bool()>& condition) {
  const auto guard = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > guard) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace workcell::runtime::testing
