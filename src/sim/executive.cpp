#include "workcell/sim/executive.hpp"

#include <algorithm>
#include <cmath>

namespace workcell::sim {

void SteppedExecutive::add(control::Task& task, double period) {
  entries_.push_back({&task, std::max<std::int64_t>(1, std::llround(period / tick_)), 0});
}

void SteppedExecutive::add(std::span<const control::TaskSlot> slots) {
  for (const auto& s : slots) add(*s.task, s.period);
}

void SteppedExecutive::tick(std::int64_t tick) {
  const double now = static_cast<double>(tick) * tick_;
  for (auto& e : entries_) {
    if (tick % e.period_ticks != 0) continue;
    const control::Release release{e.releases++, now, now};
    if (observer_) observer_->before(*e.task, release);
    e.task->step(release);
    if (observer_) observer_->after(*e.task, release);
  }
}

}  // namespace workcell::sim
