#include "workcell/runtime/periodic_thread.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <cerrno>

#include "test_tasks.hpp"
#include "workcell/runtime/clock.hpp"
#include "workcell/runtime/realtime.hpp"

using namespace workcell;
using namespace workcell::runtime;
using namespace std::chrono_literals;
using runtime::testing::eventually;
using runtime::testing::RecordingTask;
using runtime::testing::StallingTask;

namespace {

ThreadOptions options(std::chrono::nanoseconds period) {
  ThreadOptions o;
  o.name = "test";
  o.period = period;
  return o;
}

// Every release index is either executed or counted missed, and each task saw the same ones.
void expect_consistent(const ThreadSnapshot& s) {
  EXPECT_EQ(static_cast<std::int64_t>(s.releases + s.missed_releases), s.last_release + 1);
  std::uint64_t histogram = 0;
  for (auto b : s.wake_latency.bins) histogram += b;
  EXPECT_EQ(histogram + s.wake_latency.overflow, s.releases);
  EXPECT_EQ(s.cycle_time.count, s.releases);
}

}  // namespace

TEST(PeriodicThread, ReleasesTasksInOrderWithTheirReleaseRecords) {
  std::vector<std::string> order;
  std::mutex order_mutex;
  RecordingTask producer("producer", &order, &order_mutex), consumer("consumer", &order, &order_mutex);
  PeriodicThread thread(options(1ms), {producer, consumer});
  thread.start(monotonic_ns());
  ASSERT_TRUE(eventually([&] { return consumer.calls() >= 20; }));
  thread.request_stop();
  thread.join();
  EXPECT_EQ(thread.state(), ThreadState::stopped);

  const auto s = thread.snapshot();
  expect_consistent(s);
  ASSERT_EQ(s.tasks.size(), 2u);
  EXPECT_EQ(s.tasks[0].name, "producer");
  EXPECT_EQ(s.tasks[0].cycles, producer.calls());
  EXPECT_EQ(s.tasks[1].cycles, consumer.calls());
  EXPECT_EQ(s.releases, consumer.calls());
  EXPECT_EQ(s.tasks[0].missed_releases, s.missed_releases);
  EXPECT_TRUE(s.not_applied.empty());  // nothing was asked for

  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i % 2 == 0 ? "producer" : "consumer");
  const auto releases = producer.releases();
  std::int64_t previous = -1;
  for (const auto& r : releases) {
    EXPECT_GT(r.index, previous);
    EXPECT_NEAR(r.scheduled, static_cast<double>(r.index) * 1e-3, 1e-12);  // epoch + k·period, not accumulated
    EXPECT_GE(r.actual, r.scheduled);
    previous = r.index;
  }
  EXPECT_EQ(releases.front().index, 0);
  EXPECT_EQ(releases.back().index, s.last_release);
}

TEST(PeriodicThread, AnOverrunSkipsToTheNextFutureDeadlineAndCountsTheMissedReleases) {
  // Calls 3..6 sleep 6 ms, three periods: each ends past the next two deadlines.
  StallingTask stalled("stalled", 3, 4, 6ms);
  auto o = options(2ms);
  o.overrun = {3, 8, OverrunAction::warn};
  PeriodicThread thread(o, {stalled});
  thread.start(monotonic_ns());
  ASSERT_TRUE(eventually([&] { return stalled.calls() >= 12; }));
  thread.request_stop();
  thread.join();

  const auto s = thread.snapshot();
  expect_consistent(s);
  const auto& t = s.tasks[0];
  EXPECT_EQ(t.cycles, stalled.calls());
  EXPECT_GE(t.overruns, 4u);
  EXPECT_GE(t.missed_releases, 2u * 4u);
  EXPECT_EQ(t.missed_releases, s.missed_releases);

  // warn: an event, and the thread went on releasing.
  ASSERT_GE(s.events_total, 1u);
  EXPECT_EQ(s.events[0].task, 0u);
  EXPECT_EQ(s.events[0].action, OverrunAction::warn);
  EXPECT_GE(s.events[0].overruns_in_window, 3u);
  EXPECT_EQ(s.state, ThreadState::stopped);
  EXPECT_GT(stalled.calls(), 7u);

  // Releases resumed on the period's grid after each skip.
  for (const auto& r : stalled.releases()) EXPECT_NEAR(r.scheduled, static_cast<double>(r.index) * 2e-3, 1e-12);
}

TEST(PeriodicThread, SafeStopCallsTheControllerAndStopsReleasingTheTaskSet) {
  StallingTask stalled("stalled", 3, 100, 6ms);
  RecordingTask after("after");
  std::atomic<int> safe_stops{0};
  OverrunEvent seen;
  auto o = options(2ms);
  o.overrun = {3, 8, OverrunAction::safe_stop};
  PeriodicThread thread(o, {stalled, after}, [&](const OverrunEvent& e) {
    seen = e;
    ++safe_stops;
  });
  thread.start(monotonic_ns());
  ASSERT_TRUE(eventually([&] { return thread.state() == ThreadState::safe_stopped; }));
  thread.join();

  EXPECT_EQ(safe_stops.load(), 1);
  EXPECT_EQ(seen.action, OverrunAction::safe_stop);
  EXPECT_GE(seen.overruns_in_window, 3u);
  // Three stalls (calls 3, 4, 5) are enough; an unlucky preemption can only make it sooner.
  EXPECT_LE(stalled.calls(), 6u);
  // The task after the one that tripped was not stepped in that release, nor after.
  EXPECT_EQ(after.calls() + 1, stalled.calls());

  const auto s = thread.snapshot();
  EXPECT_EQ(s.state, ThreadState::safe_stopped);
  EXPECT_EQ(s.tasks[0].cycles, stalled.calls());
  EXPECT_EQ(s.tasks[1].cycles, after.calls());
  EXPECT_EQ(s.events_total, 1u);
  EXPECT_EQ(s.events[0].release, seen.release);
  EXPECT_EQ(s.last_release, seen.release);
  expect_consistent(s);
}

TEST(PeriodicThread, SettingsThatCannotBeAppliedAreReportedOnceAndTheThreadStillRuns) {
  RecordingTask task("task");
  auto o = options(1ms);
  o.fifo_priority = 1000;      // outside 1..99 on every system: refused with or without privileges
  o.cpus = {CPU_SETSIZE + 1};  // not a CPU
  PeriodicThread thread(o, {task});
  thread.start(monotonic_ns());
  ASSERT_EQ(thread.not_applied().size(), 2u);
  EXPECT_EQ(thread.not_applied()[0].rfind("thread 'test': not applied: SCHED_FIFO priority 1000 (EINVAL", 0), 0u);
  EXPECT_NE(thread.not_applied()[1].find("not applied: CPU affinity"), std::string::npos);
  ASSERT_TRUE(eventually([&] { return task.calls() >= 5; }));
  thread.request_stop();
  thread.join();
  const auto s = thread.snapshot();
  EXPECT_FALSE(s.priority_applied);
  EXPECT_FALSE(s.affinity_applied);
  EXPECT_EQ(s.not_applied.size(), 2u);  // recorded at start, not per release
}

TEST(PeriodicThread, AValidPriorityIsAppliedOrReported) {
  // With CAP_SYS_NICE or an rtprio limit it is applied; on a CI runner without, it is one note.
  RecordingTask task("task");
  auto o = options(1ms);
  o.fifo_priority = 10;
  o.cpus = {0};
  PeriodicThread thread(o, {task});
  thread.start(monotonic_ns());
  ASSERT_TRUE(eventually([&] { return task.calls() >= 3; }));
  thread.request_stop();
  thread.join();
  const auto s = thread.snapshot();
  EXPECT_EQ(s.not_applied.size(), (s.priority_applied ? 0u : 1u) + (s.affinity_applied ? 0u : 1u));
}

TEST(PeriodicThread, RejectsInvalidOptions) {
  RecordingTask task("task");
  EXPECT_THROW(PeriodicThread(options(0ns), {task}), std::invalid_argument);
  auto o = options(1ms);
  o.overrun = {5, 4, OverrunAction::warn};
  EXPECT_THROW(PeriodicThread(o, {task}), std::invalid_argument);
  o.overrun = {1, 65, OverrunAction::warn};
  EXPECT_THROW(PeriodicThread(o, {task}), std::invalid_argument);
  o.overrun = {3, 16, OverrunAction::safe_stop};
  EXPECT_THROW(PeriodicThread(o, {task}), std::invalid_argument);  // safe_stop needs a callback
}

TEST(RealTimeSettings, MessagesSayWhatIsMissing) {
  EXPECT_EQ(fifo_not_applied(80, EPERM),
            "not applied: SCHED_FIFO priority 80 (EPERM: needs CAP_SYS_NICE or an rtprio limit of at least 80 "
            "(ulimit -r))");
  EXPECT_EQ(lock_memory_not_applied(EPERM),
            "not applied: mlockall(MCL_CURRENT|MCL_FUTURE) (EPERM: needs CAP_IPC_LOCK)");
  EXPECT_NE(lock_memory_not_applied(ENOMEM).find("ulimit -l"), std::string::npos);
  const int cpus[] = {2, 3};
  EXPECT_EQ(affinity_not_applied(cpus, EINVAL).rfind("not applied: CPU affinity {2,3} (EINVAL", 0), 0u);
}
