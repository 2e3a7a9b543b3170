// The periodic path does not allocate (docs/style.md, "Errors"): every release of the cycle and
// feedback tasks, and of the vision task except the one that takes a part's first frame, runs
// without touching the heap. This binary replaces the global operator new/delete to count the
// allocations made while a thread-local flag is set around each Task::step.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "fake_ports.hpp"
#include "support/allocation_counter.hpp"
#include "support/paths.hpp"
#include "workcell/control/controller.hpp"
#include "workcell/robot/model.hpp"
#include "workcell/sim/executive.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell;

namespace {

using test::Counting;

void* volatile g_sink = nullptr;  // keeps the probe's allocation from being optimised away

TEST(AllocationCounter, SeesAllocations) {
  std::int64_t n = 0;
  {
    Counting c;
    void* p = ::operator new(24);
    g_sink = p;
    std::vector<double> v(100);
    g_sink = v.data();
    n = c.count();
    ::operator delete(p);
  }
  EXPECT_GE(n, 2);
  {
    Counting c;
    std::array<double, 100> a{};
    a[3] = 1.0;
    g_sink = &a;
    EXPECT_EQ(c.count(), 0);
  }
  g_sink = nullptr;
}

// Allocations per release of one task.
struct TaskStats {
  std::int64_t releases = 0;
  std::int64_t allocating = 0;  // releases that allocated (excepted ones not counted)
  std::int64_t allocations = 0;
  std::int64_t first_allocating = -1;  // its release index
  std::int64_t excepted = 0;           // vision: releases that took a first frame
  std::int64_t excepted_allocations = 0;

  void record(std::int64_t release, std::int64_t n, bool except) {
    ++releases;
    if (except) {
      ++excepted;
      excepted_allocations += n;
      return;
    }
    if (n == 0) return;
    ++allocating;
    allocations += n;
    if (first_allocating < 0) first_allocating = release;
  }
};

std::string describe(const TaskStats& s) {
  return std::to_string(s.allocating) + " of " + std::to_string(s.releases) + " releases allocated (" +
         std::to_string(s.allocations) + " allocations, the first in release " + std::to_string(s.first_allocating) +
         ")";
}

const robot::RobotModel& thesis_puma() {
  static const robot::RobotModel m = robot::load_robot(robot::resolve_robot("puma560-thesis"));
  return m;
}

// (a) The controller on fakes, stepped by hand through a whole cycle.
TEST(PeriodicPath, NoAllocationWithFakePorts) {
  constexpr double kTauS = 0.0288;
  constexpr double kDt = kTauS / 4;     // the vision task follows the belt on a finer step
  constexpr double kBeltSpeed = 0.125;  // m/s: 9 counts of 0.1 mm per tick

  control::ControllerConfig config;
  config.cycle.home = Vec3(0.21, 0.42, -0.05);
  config.cycle.belt.window = 4;
  control::FeedbackConfig f;
  f.gains = {0.6, 0.4, 0.0};
  f.limits.max_output = 0.02;
  f.max_step = 1e-3;
  f.sample_period = kTauS;
  config.feedback = f;
  config.counter_model = thesis_puma();
  config.feedback_model = thesis_puma();

  test_support::RecordingPort port;
  port.sent.reserve(1 << 16);  // the fake records what it is sent: no reallocation inside the steps
  test_support::SetBelt belt;
  test_support::ScriptedCamera camera;
  test_support::SetBoard board;
  robot::Joints q0;
  q0 << 0.3, -0.7, 3.0, 0.2, -0.6, 0.5;
  board.preset_at(thesis_puma(), q0);
  auto& a = camera.analysis;
  a.found = true;
  a.position = Vec3(-0.74, 0.50, -0.20);
  a.identity = plant::PartName::of("scripted");
  a.frames = 3;
  a.processing = {0.0293, 0.0293, 0.0293};
  a.matching = 0.015;

  control::Controller controller(config, {port, belt, camera, &board});
  const auto tasks = controller.tasks();
  ASSERT_EQ(tasks.size(), 3u);
  std::vector<std::int64_t> period_ticks, releases(tasks.size(), 0);
  for (const auto& s : tasks) period_ticks.push_back(std::max<std::int64_t>(1, std::llround(s.period / kDt)));
  std::vector<TaskStats> stats(tasks.size());

  constexpr std::int64_t kDetectTick = 20;
  int feedback_active = 0;
  std::vector<control::CyclePhase> phases{control::CyclePhase::idle};
  std::int64_t done_tick = -1;
  for (std::int64_t i = 0; i < 20000 && (done_tick < 0 || i < done_tick + 40); ++i) {
    const double t = static_cast<double>(i) * kDt;
    belt.count = 9 * i;
    camera.belt = kBeltSpeed * t;
    camera.event.reset();
    if (i == kDetectTick) {
      camera.event = plant::CameraPort::DetectorEvent{t, camera.belt};
      a.belt_counts = belt.count;  // the first frame is taken now
    }
    for (std::size_t j = 0; j < tasks.size(); ++j) {
      if (i % period_ticks[j] != 0) continue;
      const control::Release r{releases[j]++, t, t};
      const int frames_before = camera.first_frames;
      std::int64_t n = 0;
      {
        Counting c;
        tasks[j].task->step(r);
        n = c.count();
      }
      // The release that takes a part's first frame runs its analysis (CameraPort::take_first_frame,
      // the FrameAnalysis with its per-frame times): once per part, not periodic, so excepted.
      stats[j].record(r.index, n, j == 0 && camera.first_frames != frames_before);
    }
    if (controller.cycle().phase() != phases.back()) phases.push_back(controller.cycle().phase());
    if (const auto o = controller.feedback()->output().latest(); o && o->value.active && i % 4 == 0) ++feedback_active;
    if (done_tick < 0 && controller.cycle().phase() == control::CyclePhase::done) done_tick = i;
  }

  // The whole cycle was run, with the loop closed during synchronisation.
  EXPECT_EQ(phases, (std::vector<control::CyclePhase>{control::CyclePhase::idle, control::CyclePhase::acquire,
                                                      control::CyclePhase::analyse, control::CyclePhase::intercept,
                                                      control::CyclePhase::synchronise, control::CyclePhase::ret,
                                                      control::CyclePhase::done}));
  EXPECT_FALSE(controller.cycle().events().fault);
  EXPECT_GT(feedback_active, 50);
  EXPECT_EQ(camera.first_frames, 1);
  EXPECT_EQ(controller.vision()->frames(), 3);

  EXPECT_GT(stats[1].releases, 300);
  EXPECT_EQ(stats[1].allocating, 0) << "cycle: " << describe(stats[1]);
  EXPECT_EQ(stats[2].allocating, 0) << "feedback: " << describe(stats[2]);
  EXPECT_EQ(stats[0].allocating, 0) << "vision: " << describe(stats[0]);
  EXPECT_EQ(stats[0].excepted, 1);
  // The counter does see the excepted release's allocation (the analysis's vector).
  EXPECT_GT(stats[0].excepted_allocations, 0);
}

// Counts each release's allocations of the controller's tasks.
class AllocationObserver final : public sim::ExecutiveObserver {
 public:
  explicit AllocationObserver(const control::Controller& c) : controller_(c) {}
  void before(const control::Task&, const control::Release&) override {
    frames_before_ = controller_.vision()->frames();
    counting_.emplace();
  }
  void after(const control::Task& task, const control::Release& release) override {
    const std::int64_t n = counting_->count();
    counting_.reset();
    if (&task == controller_.vision()) {
      // The first frame's release: the part's analysis, once per part (excepted).
      vision.record(release.index, n, frames_before_ == 0 && controller_.vision()->frames() > 0);
    } else if (&task == &controller_.cycle()) {
      cycle.record(release.index, n, false);
    } else if (&task == controller_.feedback()) {
      feedback.record(release.index, n, false);
    } else {
      other.record(release.index, n, false);
    }
  }
  TaskStats vision, cycle, feedback, other;

 private:
  const control::Controller& controller_;
  int frames_before_ = 0;
  std::optional<Counting> counting_;
};

// (b) The shipped feedback scenario on the simulated plant: the run is the simulator's own
// (Simulation's sense → executive tick → settle, what Simulation::step does), with the observer on
// the executive.
TEST(PeriodicPath, NoAllocationInTheFeedbackScenario) {
  const auto scenario = sim::load_scenario(workcell::test::source_dir() + "/scenarios/thesis-cell-feedback.toml");
  sim::Simulation run(scenario);
  AllocationObserver observer(run.controller());
  sim::SteppedExecutive executive(run.fine_step());
  executive.add(run.tasks());
  executive.set_observer(&observer);
  for (std::int64_t i = 0;; ++i) {
    run.sense(i);
    executive.tick(i);
    if (!run.settle(i)) break;
  }
  const auto result = run.finish();
  ASSERT_EQ(result.summary.status, "ok") << result.summary.reason;

  // The same run as sim::simulate's.
  const auto reference = sim::simulate(scenario);
  EXPECT_EQ(result.trace.rows.size(), reference.trace.rows.size());
  ASSERT_TRUE(result.summary.cycle_time && reference.summary.cycle_time);
  EXPECT_EQ(*result.summary.cycle_time, *reference.summary.cycle_time);
  ASSERT_TRUE(result.summary.sync_error && reference.summary.sync_error);
  EXPECT_EQ(result.summary.sync_error->rms, reference.summary.sync_error->rms);

  EXPECT_GT(observer.cycle.releases, 300);
  EXPECT_GT(observer.feedback.releases, 300);
  EXPECT_EQ(observer.other.releases, 0);
  EXPECT_EQ(observer.cycle.allocating, 0) << "cycle: " << describe(observer.cycle);
  EXPECT_EQ(observer.feedback.allocating, 0) << "feedback: " << describe(observer.feedback);
  EXPECT_EQ(observer.vision.allocating, 0) << "vision: " << describe(observer.vision);
  EXPECT_EQ(observer.vision.excepted, 1);
  EXPECT_GT(observer.vision.excepted_allocations, 0);
}

}  // namespace
