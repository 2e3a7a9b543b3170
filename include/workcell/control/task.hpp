#pragma once
// A periodic task of the cell controller (vision, path, feedback, supervisor...). An executive
// releases it every period: the simulator's stepped executive (sim/) or the real-time one
// (runtime/); placement on threads or processes is a separate configuration, so the same task runs
// in both. A task measures with the release's actual time, never by counting its own calls.
#include <cstdint>
#include <string_view>

namespace workcell::control {

struct Release {
  std::int64_t index = 0;  // 0 for the first release of this task
  double scheduled = 0.0;  // s, when the release was due
  double actual = 0.0;     // s, when the task really started (≥ scheduled)
};

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string_view name() const = 0;
  virtual void step(const Release& release) = 0;
};

// A task and the period it wants, as the controller hands its tasks to an executive (in data-flow
// order: producers before consumers).
struct TaskSlot {
  Task* task = nullptr;
  double period = 0.0;  // s; 0: as often as the executive steps (the vision task follows the belt)
};

}  // namespace workcell::control
