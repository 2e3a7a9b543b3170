#include "workcell/sim/realtime.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <thread>

namespace workcell::sim {

namespace {

// The plant's halves of a fine step, around the controller's releases. The simulated plant is the
// clock of the world it simulates: it keeps its own tick count (a missed release delays the cell,
// it never skips a step of it), and the controller's tasks are released on its time.
class PlantSense final : public control::Task {
 public:
  explicit PlantSense(Simulation& sim) : sim_(sim) {}
  std::string_view name() const override { return "plant-sense"; }
  void step(const control::Release&) override { sim_.sense(++tick_); }
  std::int64_t tick() const { return tick_; }

 private:
  Simulation& sim_;
  std::int64_t tick_ = -1;
};

// A controller task released every `every` plant ticks, at the plant's time.
class OnPlantClock final : public control::Task {
 public:
  OnPlantClock(control::Task& inner, std::int64_t every, const PlantSense& clock, double dt)
      : inner_(inner), every_(every), clock_(clock), dt_(dt) {}
  std::string_view name() const override { return inner_.name(); }
  void step(const control::Release&) override {
    const std::int64_t tick = clock_.tick();
    if (tick % every_ != 0) return;
    const double now = static_cast<double>(tick) * dt_;
    inner_.step({tick / every_, now, now});
  }

 private:
  control::Task& inner_;
  std::int64_t every_;
  const PlantSense& clock_;
  double dt_;
};

class PlantSettle final : public control::Task {
 public:
  PlantSettle(Simulation& sim, const PlantSense& clock, std::atomic<bool>& over)
      : sim_(sim), clock_(clock), over_(over) {}
  std::string_view name() const override { return "plant-settle"; }
  void step(const control::Release&) override {
    if (over_.load(std::memory_order_relaxed)) return;
    if (!sim_.settle(clock_.tick())) over_.store(true, std::memory_order_release);
  }

 private:
  Simulation& sim_;
  const PlantSense& clock_;
  std::atomic<bool>& over_;
};

}  // namespace

RealtimeRun run_realtime(const Scenario& scenario, const RealtimeOptions& options) {
  Simulation sim(scenario);
  std::atomic<bool> over{false};
  PlantSense sense(sim);
  PlantSettle settle(sim, sense, over);
  std::vector<std::unique_ptr<OnPlantClock>> controller_tasks;
  std::vector<std::reference_wrapper<control::Task>> tasks{sense};
  const double dt = sim.fine_step();
  for (const auto& slot : sim.tasks()) {
    const auto every = std::max<std::int64_t>(1, std::llround(slot.period / dt));
    controller_tasks.push_back(std::make_unique<OnPlantClock>(*slot.task, every, sense, dt));
    tasks.emplace_back(*controller_tasks.back());
  }
  tasks.emplace_back(settle);

  runtime::Runtime rt({options.lock_memory});
  runtime::ThreadOptions thread;
  thread.name = "cell";
  thread.period = std::chrono::nanoseconds(std::llround(dt * 1e9));
  thread.fifo_priority = options.fifo_priority;
  thread.cpus = options.cpus;
  thread.overrun = options.overrun;
  auto& cell = rt.add(thread, tasks);
  rt.start();
  // The run ends by itself (the cycle is over, or max_time); the thread may also stop on overruns.
  while (!over.load(std::memory_order_acquire) && cell.state() == runtime::ThreadState::running)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  rt.stop();
  return {sim.finish(), rt.snapshot()};
}

}  // namespace workcell::sim
