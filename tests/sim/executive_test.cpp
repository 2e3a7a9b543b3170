#include "workcell/sim/executive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace workcell;

namespace {

struct Event {
  std::string what;  // "step" or "before" / "after"
  std::string task;
  control::Release release;
};

class LoggingTask final : public control::Task {
 public:
  LoggingTask(std::string name, std::vector<Event>& log) : name_(std::move(name)), log_(log) {}
  std::string_view name() const override { return name_; }
  void step(const control::Release& r) override { log_.push_back({"step", name_, r}); }

 private:
  std::string name_;
  std::vector<Event>& log_;
};

std::vector<Event> of(const std::vector<Event>& log, const std::string& task) {
  std::vector<Event> out;
  for (const auto& e : log)
    if (e.task == task && e.what == "step") out.push_back(e);
  return out;
}

TEST(SteppedExecutive, ReleasesEveryPeriodInTicks) {
  std::vector<Event> log;
  LoggingTask every("every", log), four("four", log), rounded("rounded", log), tiny("tiny", log);
  sim::SteppedExecutive ex(0.001);
  ex.add(every, 0.0);       // 0: every tick
  ex.add(four, 0.004);      // 4 ticks
  ex.add(rounded, 0.0026);  // llround(2.6) = 3 ticks
  ex.add(tiny, 0.0003);     // below one tick: every tick
  for (std::int64_t t = 0; t < 12; ++t) ex.tick(t);
  EXPECT_EQ(of(log, "every").size(), 12u);
  EXPECT_EQ(of(log, "tiny").size(), 12u);
  const auto f = of(log, "four");
  ASSERT_EQ(f.size(), 3u);
  const auto r = of(log, "rounded");
  ASSERT_EQ(r.size(), 4u);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].release.index, static_cast<std::int64_t>(i));  // counts from 0, per task
    EXPECT_DOUBLE_EQ(f[i].release.scheduled, 0.004 * static_cast<double>(i));
    EXPECT_EQ(f[i].release.actual, f[i].release.scheduled);  // simulated time does not jitter
  }
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_EQ(r[i].release.index, static_cast<std::int64_t>(i));
    EXPECT_DOUBLE_EQ(r[i].release.scheduled, 0.003 * static_cast<double>(i));
  }
  const auto e = of(log, "every");
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_EQ(e[i].release.index, static_cast<std::int64_t>(i));
    EXPECT_DOUBLE_EQ(e[i].release.scheduled, 0.001 * static_cast<double>(i));
    EXPECT_EQ(e[i].release.actual, e[i].release.scheduled);
  }
}

TEST(SteppedExecutive, ReleaseTimeIsTickTimesTickLength) {
  std::vector<Event> log;
  LoggingTask a("a", log);
  sim::SteppedExecutive ex(0.0072);
  EXPECT_EQ(ex.tick_length(), 0.0072);
  ex.add(a, 0.0288);  // τs on a quarter-τs tick
  for (std::int64_t t = 0; t <= 400; ++t) ex.tick(t);
  const auto s = of(log, "a");
  ASSERT_EQ(s.size(), 101u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].release.index, static_cast<std::int64_t>(i));
    // tick·dt, computed from the tick (never accumulated)
    EXPECT_EQ(s[i].release.scheduled, static_cast<double>(4 * i) * 0.0072);
    EXPECT_EQ(s[i].release.actual, s[i].release.scheduled);
  }
}

TEST(SteppedExecutive, TasksOfATickInTheOrderAdded) {
  std::vector<Event> log;
  LoggingTask vision("vision", log), cycle("cycle", log), feedback("feedback", log);
  const control::TaskSlot slots[] = {{&vision, 0.0}, {&cycle, 0.002}, {&feedback, 0.004}};
  sim::SteppedExecutive ex(0.001);
  ex.add(slots);
  for (std::int64_t t = 0; t < 8; ++t) ex.tick(t);
  std::vector<std::string> order;
  for (const auto& e : log) order.push_back(e.task + "@" + std::to_string(std::llround(e.release.scheduled * 1e3)));
  EXPECT_EQ(order, (std::vector<std::string>{"vision@0", "cycle@0", "feedback@0", "vision@1", "vision@2", "cycle@2",
                                             "vision@3", "vision@4", "cycle@4", "feedback@4", "vision@5", "vision@6",
                                             "cycle@6", "vision@7"}));
}

class LoggingObserver final : public sim::ExecutiveObserver {
 public:
  explicit LoggingObserver(std::vector<Event>& log) : log_(log) {}
  void before(const control::Task& t, const control::Release& r) override {
    log_.push_back({"before", std::string(t.name()), r});
  }
  void after(const control::Task& t, const control::Release& r) override {
    log_.push_back({"after", std::string(t.name()), r});
  }

 private:
  std::vector<Event>& log_;
};

TEST(SteppedExecutive, ObserverIsToldAroundEachStep) {
  std::vector<Event> log;
  LoggingTask a("a", log), b("b", log);
  LoggingObserver observer(log);
  sim::SteppedExecutive ex(0.001);
  ex.add(a, 0.0);
  ex.add(b, 0.002);
  ex.tick(0);  // no observer yet
  ASSERT_EQ(log.size(), 2u);
  ex.set_observer(&observer);
  ex.tick(1);
  ex.tick(2);
  ex.set_observer(nullptr);
  ex.tick(3);
  std::vector<std::string> seen;
  for (const auto& e : log) seen.push_back(e.what + " " + e.task + " " + std::to_string(e.release.index));
  EXPECT_EQ(seen, (std::vector<std::string>{"step a 0", "step b 0",                                // tick 0
                                            "before a 1", "step a 1", "after a 1",                 // tick 1
                                            "before a 2", "step a 2", "after a 2",                 // tick 2
                                            "before b 1", "step b 1", "after b 1", "step a 3"}));  // tick 3
  // The observer sees the release the task gets.
  for (std::size_t i = 0; i + 2 < log.size(); ++i)
    if (log[i].what == "before") {
      EXPECT_EQ(log[i + 1].release.scheduled, log[i].release.scheduled);
      EXPECT_EQ(log[i + 2].release.actual, log[i].release.actual);
    }
}

}  // namespace
