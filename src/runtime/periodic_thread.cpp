#include "workcell/runtime/periodic_thread.hpp"

#include <fmt/format.h>
#include <pthread.h>

#include <bit>
#include <stdexcept>

#include "workcell/runtime/clock.hpp"
#include "workcell/runtime/realtime.hpp"

namespace workcell::runtime {

namespace {

void validate(const ThreadOptions& o, bool has_safe_stop) {
  if (o.period.count() <= 0)
    throw std::invalid_argument(fmt::format("thread '{}': the period must be positive", o.name));
  const auto& p = o.overrun;
  if (p.window < 1 || p.window > 64 || p.threshold < 1 || p.threshold > p.window)
    throw std::invalid_argument(
        fmt::format("thread '{}': the overrun policy needs 1 <= threshold <= window <= 64 (threshold {}, window {})",
                    o.name, p.threshold, p.window));
  if (p.action == OverrunAction::safe_stop && !has_safe_stop)
    throw std::invalid_argument(
        fmt::format("thread '{}': the safe_stop overrun policy needs a safe-stop callback", o.name));
}

// The first k with epoch + k·period ≥ t.
std::int64_t first_release_at_or_after(std::int64_t epoch_ns, std::int64_t period_ns, std::int64_t t_ns) {
  return (t_ns - epoch_ns + period_ns - 1) / period_ns;
}

}  // namespace

const char* to_string(OverrunAction action) { return action == OverrunAction::warn ? "warn" : "safe_stop"; }

const char* to_string(ThreadState state) {
  switch (state) {
    case ThreadState::not_started: return "not_started";
    case ThreadState::running: return "running";
    case ThreadState::stopped: return "stopped";
    case ThreadState::safe_stopped: return "safe_stopped";
  }
  return "unknown";
}

PeriodicThread::PeriodicThread(ThreadOptions options, std::vector<std::reference_wrapper<control::Task>> tasks,
                               SafeStop safe_stop)
    : options_(std::move(options)),
      safe_stop_(std::move(safe_stop)),
      period_ns_(options_.period.count()),
      window_mask_(options_.overrun.window >= 64 ? ~std::uint64_t{0}
                                                 : (std::uint64_t{1} << options_.overrun.window) - 1),
      wake_latency_(options_.histogram),
      cycle_time_(options_.histogram) {
  validate(options_, static_cast<bool>(safe_stop_));
  for (control::Task& t : tasks) tasks_.push_back(std::make_unique<TaskRecord>(t, options_.histogram));
  step_times_.resize(tasks_.size() + 1);
  pending_events_.reserve(tasks_.size());
}

PeriodicThread::~PeriodicThread() {
  request_stop();
  join();
}

void PeriodicThread::start(std::int64_t epoch_ns) {
  if (thread_.joinable() || state() != ThreadState::not_started)
    throw std::logic_error(fmt::format("thread '{}' was already started", options_.name));
  epoch_ns_ = epoch_ns;
  state_.store(ThreadState::running, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
  configured_.wait(false, std::memory_order_acquire);
}

void PeriodicThread::request_stop() { stop_.store(true, std::memory_order_release); }

void PeriodicThread::join() {
  if (thread_.joinable()) thread_.join();
}

void PeriodicThread::apply_settings() {
  // Linux limits thread names to 15 characters; the name only helps top -H and debuggers.
  pthread_setname_np(pthread_self(), options_.name.substr(0, 15).c_str());
  const std::string prefix = fmt::format("thread '{}': ", options_.name);
  if (options_.fifo_priority) {
    const auto note = set_fifo_priority(*options_.fifo_priority);
    priority_applied_ = !note;
    if (note) not_applied_.push_back(prefix + *note);
  }
  if (!options_.cpus.empty()) {
    const auto note = set_affinity(options_.cpus);
    affinity_applied_ = !note;
    if (note) not_applied_.push_back(prefix + *note);
  }
}

void PeriodicThread::run() {
  apply_settings();
  configured_.store(true, std::memory_order_release);
  configured_.notify_all();

  std::optional<std::int64_t> next = 0;
  std::int64_t previous = -1;
  while (next && !stop_.load(std::memory_order_acquire)) {
    const std::int64_t index = *next;
    const std::int64_t scheduled = epoch_ns_ + index * period_ns_;
    sleep_until_ns(scheduled);
    if (stop_.load(std::memory_order_acquire)) break;
    // Counted when the thread resumes: releases + missed = the last release's index + 1.
    next = release(index, static_cast<std::uint64_t>(index - previous - 1), scheduled);
    previous = index;
  }
  state_.store(next ? ThreadState::stopped : ThreadState::safe_stopped, std::memory_order_release);
}

std::optional<std::int64_t> PeriodicThread::release(std::int64_t index, std::uint64_t missed, std::int64_t scheduled) {
  // Time the steps first and publish the statistics after, so readers never wait for a step.
  pending_events_.clear();  // keeps its capacity: no allocation below
  bool safe_stop = false;
  std::size_t stepped = 0;
  step_times_[0] = monotonic_ns();
  while (stepped < tasks_.size() && !safe_stop) {
    TaskRecord& r = *tasks_[stepped];
    r.task->step(
        control::Release{index, seconds_since(epoch_ns_, scheduled), seconds_since(epoch_ns_, step_times_[stepped])});
    step_times_[stepped + 1] = monotonic_ns();
    const bool overran = step_times_[stepped + 1] - step_times_[stepped] > period_ns_;
    r.overrun_history = ((r.overrun_history << 1) | (overran ? 1 : 0)) & window_mask_;
    const auto in_window = static_cast<std::uint32_t>(std::popcount(r.overrun_history));
    if (overran && in_window >= options_.overrun.threshold) {
      r.overrun_history = 0;
      const OverrunEvent event{static_cast<std::uint32_t>(stepped), index, step_times_[stepped + 1] - epoch_ns_,
                               in_window, options_.overrun.action};
      pending_events_.push_back(event);
      if (event.action == OverrunAction::safe_stop) {
        safe_stop_(event);  // first, before any bookkeeping: the robot must stop now
        safe_stop = true;
      }
    }
    ++stepped;
  }
  const std::int64_t done = step_times_[stepped];

  sequence_.begin();
  for (std::size_t i = 0; i < stepped; ++i) {
    TaskRecord& r = *tasks_[i];
    const std::int64_t execution = step_times_[i + 1] - step_times_[i];
    bump(r.cycles, std::uint64_t{1});
    if (execution > period_ns_) bump(r.overruns, std::uint64_t{1});
    r.latency.add(step_times_[i] - scheduled);
    r.execution.add(execution);
  }
  for (const OverrunEvent& e : pending_events_) record_event(e);
  bump(releases_, std::uint64_t{1});
  if (missed > 0) {
    bump(missed_releases_, missed);
    for (auto& r : tasks_) bump(r->missed_releases, missed);
  }
  last_release_.store(index, std::memory_order_release);
  wake_latency_.add(step_times_[0] - scheduled);
  cycle_time_.add(done - step_times_[0]);
  sequence_.end();

  if (safe_stop) return std::nullopt;
  // Skip the releases whose deadline passed while we ran: resume at the next future one.
  return std::max(index + 1, first_release_at_or_after(epoch_ns_, period_ns_, done));
}

void PeriodicThread::record_event(const OverrunEvent& event) {
  const std::uint64_t n = events_total_.load(std::memory_order_relaxed);
  if (n < kMaxEvents) events_[n].store(event);
  bump(events_total_, std::uint64_t{1});
}

ThreadSnapshot PeriodicThread::snapshot() const {
  ThreadSnapshot s;
  s.name = options_.name;
  s.period_ns = period_ns_;
  s.fifo_priority = options_.fifo_priority;
  s.cpus = options_.cpus;
  s.overrun = options_.overrun;
  if (configured_.load(std::memory_order_acquire)) {
    s.priority_applied = priority_applied_;
    s.affinity_applied = affinity_applied_;
    s.not_applied = not_applied_;
  }
  // Before the statistics: a thread seen stopped has published its last release.
  s.state = state();
  s.tasks.resize(tasks_.size());
  for (std::size_t i = 0; i < tasks_.size(); ++i) s.tasks[i].name = std::string(tasks_[i]->task->name());
  sequence_.read([&] {
    s.releases = releases_.load(std::memory_order_acquire);
    s.missed_releases = missed_releases_.load(std::memory_order_acquire);
    s.last_release = last_release_.load(std::memory_order_acquire);
    wake_latency_.copy_to(s.wake_latency);
    cycle_time_.copy_to(s.cycle_time);
    for (std::size_t i = 0; i < tasks_.size(); ++i) {
      const TaskRecord& r = *tasks_[i];
      TaskSnapshot& t = s.tasks[i];
      t.cycles = r.cycles.load(std::memory_order_acquire);
      t.overruns = r.overruns.load(std::memory_order_acquire);
      t.missed_releases = r.missed_releases.load(std::memory_order_acquire);
      r.latency.copy_to(t.latency);
      r.execution.copy_to(t.execution);
    }
    s.events_total = events_total_.load(std::memory_order_acquire);
    s.events.resize(std::min<std::uint64_t>(s.events_total, kMaxEvents));
    for (std::size_t i = 0; i < s.events.size(); ++i) events_[i].load(s.events[i]);
  });
  return s;
}

}  // namespace workcell::runtime
