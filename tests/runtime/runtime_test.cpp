#include "workcell/runtime/runtime.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include "test_tasks.hpp"

using namespace workcell;
using namespace workcell::runtime;
using namespace std::chrono_literals;
using namespace runtime::testing;  // eventually, RecordingTask, StallingTask

namespace {

ThreadOptions options(std::string name, std::chrono::nanoseconds period) {
  ThreadOptions o;
  o.name = std::move(name);
  o.period = period;
  return o;
}

}  // namespace

TEST(Runtime, ThreadsShareOneEpoch) {
  RecordingTask fast_task("fast_task"), slow_task("slow_task");
  Runtime run;
  run.add(options("fast", 1ms), {fast_task});
  run.add(options("slow", 3ms), {slow_task});
  run.start();
  ASSERT_TRUE(eventually([&] { return fast_task.calls() >= 10 && slow_task.calls() >= 10; }));
  run.stop();

  // Both threads' release k is at k·period from the same epoch: release 0 at 0 in both.
  const auto fast = fast_task.releases(), slow = slow_task.releases();
  EXPECT_EQ(fast.front().index, 0);
  EXPECT_EQ(slow.front().index, 0);
  EXPECT_DOUBLE_EQ(fast.front().scheduled, 0.0);
  EXPECT_DOUBLE_EQ(slow.front().scheduled, 0.0);
  EXPECT_NEAR(slow.back().scheduled, static_cast<double>(slow.back().index) * 3e-3, 1e-12);
  EXPECT_GE(fast.front().actual, 0.0);
  EXPECT_GE(slow.front().actual, 0.0);

  const auto s = run.snapshot();
  ASSERT_EQ(s.threads.size(), 2u);
  EXPECT_EQ(s.threads[0].tasks[0].cycles, fast_task.calls());
  EXPECT_EQ(s.threads[1].tasks[0].cycles, slow_task.calls());
  EXPECT_TRUE(s.not_applied.empty());
  EXPECT_FALSE(s.lock_memory);
}

TEST(Runtime, JsonHasEveryThreadAndTask) {
  RecordingTask a("a"), b("b");
  Runtime run;
  auto o = options("control", 1ms);
  o.fifo_priority = 1000;  // refused everywhere: the note must reach the file
  run.add(o, {a, b});
  run.start();
  ASSERT_TRUE(eventually([&] { return b.calls() >= 5; }));
  run.stop();

  const auto j = to_json(run.snapshot());
  EXPECT_EQ(j["format"], "workcell-runtime-1");
  ASSERT_EQ(j["not_applied"].size(), 1u);
  EXPECT_NE(j["not_applied"][0].get<std::string>().find("SCHED_FIFO priority 1000"), std::string::npos);
  const auto& t = j["threads"][0];
  EXPECT_EQ(t["name"], "control");
  EXPECT_DOUBLE_EQ(t["period_ms"].get<double>(), 1.0);
  EXPECT_EQ(t["state"], "stopped");
  EXPECT_EQ(t["fifo_priority"], 1000);
  EXPECT_EQ(t["priority_applied"], false);
  EXPECT_EQ(t["overrun_policy"]["action"], "warn");
  ASSERT_EQ(t["tasks"].size(), 2u);
  EXPECT_EQ(t["tasks"][1]["name"], "b");
  EXPECT_EQ(t["tasks"][1]["cycles"], b.calls());
  EXPECT_EQ(t["wake_latency"]["count"], t["releases"]);
  std::uint64_t binned = t["tasks"][0]["execution"]["histogram"]["overflow"];
  for (const auto& bin : t["tasks"][0]["execution"]["histogram"]["bins"]) binned += bin[1].get<std::uint64_t>();
  EXPECT_EQ(binned, a.calls());
  for (const char* key : {"min_us", "mean_us", "p50_us", "p99_us", "max_us"})
    EXPECT_TRUE(t["tasks"][0]["latency"].contains(key)) << key;
}

TEST(Runtime, ASafeStopInOneThreadStopsThemAll) {
  StallingTask stalled("stalled", 2, 100, 6ms);
  RecordingTask other("other");
  std::atomic<int> calls{0};
  std::string tripped_thread;
  Runtime run({}, [&](const std::string& thread, const OverrunEvent&) {
    tripped_thread = thread;
    ++calls;
  });
  auto o = options("control", 2ms);
  o.overrun = {2, 4, OverrunAction::safe_stop};
  run.add(o, {stalled});
  run.add(options("monitor", 1ms), {other});
  run.start();
  ASSERT_TRUE(eventually([&] {
    const auto s = run.snapshot();
    return s.threads[0].state == ThreadState::safe_stopped && s.threads[1].state == ThreadState::stopped;
  }));
  run.stop();
  EXPECT_EQ(calls.load(), 1);
  EXPECT_EQ(tripped_thread, "control");
  const auto j = to_json(run.snapshot());
  EXPECT_EQ(j["threads"][0]["events"][0]["task"], "stalled");
  EXPECT_EQ(j["threads"][0]["events"][0]["action"], "safe_stop");
}

TEST(Runtime, RejectsSafeStopWithoutACallback) {
  RecordingTask task("task");
  Runtime run;
  auto o = options("control", 1ms);
  o.overrun.action = OverrunAction::safe_stop;
  EXPECT_THROW(run.add(o, {task}), std::invalid_argument);
}

// Sanitizers reserve terabytes of shadow memory that mlockall would try to lock.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
#define UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
#define UNDER_SANITIZER 1
#endif
#endif
#ifndef UNDER_SANITIZER
TEST(Runtime, LockingMemoryIsAppliedOrReported) {
  RecordingTask task("task");
  RunOptions ro;
  ro.lock_memory = true;
  Runtime run(ro);
  run.add(options("control", 1ms), {task});
  run.start();
  ASSERT_TRUE(eventually([&] { return task.calls() >= 3; }));
  run.stop();
  const auto s = run.snapshot();
  EXPECT_TRUE(s.lock_memory);
  if (s.memory_locked) {
    EXPECT_TRUE(s.not_applied.empty());
    munlockall();  // the rest of the test process need not stay locked
  } else {
    ASSERT_EQ(s.not_applied.size(), 1u);
    EXPECT_EQ(s.not_applied[0].rfind("process: not applied: mlockall", 0), 0u);
  }
}
#endif
