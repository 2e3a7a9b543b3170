#pragma once
// The simulator's executive: deterministic, one thread, on the plant's fine step. At each tick it
// releases the due tasks in the order they were added (the data flow: producers before consumers),
// with release records whose actual time is the scheduled one (simulated time does not jitter).
#include <cstdint>
#include <span>
#include <vector>

#include "workcell/control/task.hpp"

namespace workcell::sim {

// Told of every release, just before and just after the task's step (tests: allocation counting,
// tracing). Called on the periodic path: an observer must not allocate or throw.
class ExecutiveObserver {
 public:
  virtual ~ExecutiveObserver() = default;
  virtual void before(const control::Task& task, const control::Release& release) = 0;
  virtual void after(const control::Task& task, const control::Release& release) = 0;
};

class SteppedExecutive {
 public:
  explicit SteppedExecutive(double tick) : tick_(tick) {}
  // `period` 0 (or below one tick): every tick; else every llround(period / tick) ticks.
  void add(control::Task& task, double period);
  void add(std::span<const control::TaskSlot> slots);
  void tick(std::int64_t tick);
  double tick_length() const { return tick_; }
  // nullptr (the default): no observer. The observer must outlive the executive's ticks.
  void set_observer(ExecutiveObserver* observer) { observer_ = observer; }

 private:
  struct Entry {
    control::Task* task;
    std::int64_t period_ticks;
    std::int64_t releases;
  };
  double tick_;
  std::vector<Entry> entries_;
  ExecutiveObserver* observer_ = nullptr;
};

}  // namespace workcell::sim
