#pragma once
// PeriodicThread: runs a list of control::Task in order, once per period, on its own thread. It
// sleeps to absolute deadlines epoch + k·period (clock_nanosleep on CLOCK_MONOTONIC, TIMER_ABSTIME)
// so lateness never accumulates, and steps each task with a control::Release: the release index and
// its scheduled and actual (the step's start) times in s since the epoch, an epoch shared by every
// thread of a run. A release that overruns past later deadlines skips them (they are
// counted as missed) and resumes at the next future deadline rather than catching up in a burst.
// The loop allocates nothing and blocks only in the sleep; tasks must not throw (the runtime, like
// the simulator, has no exceptions inside a run).
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "workcell/control/task.hpp"
#include "workcell/runtime/atomic_words.hpp"
#include "workcell/runtime/statistics.hpp"

namespace workcell::runtime {

enum class OverrunAction {
  warn,       // record an event
  safe_stop,  // record an event, call the controller's safe-stop callback, stop releasing the tasks
};

// A task overruns a release when its step takes longer than the period. `threshold` overruns of one
// task within its last `window` releases trigger the action; its window then starts afresh.
struct OverrunPolicy {
  std::uint32_t threshold = 3;  // 1..window
  std::uint32_t window = 16;    // releases, 1..64
  OverrunAction action = OverrunAction::warn;
};

struct OverrunEvent {
  std::uint32_t task = 0;    // index in the thread's task list
  std::int64_t release = 0;  // the release it happened at
  std::int64_t time_ns = 0;  // from the epoch: the end of the step that triggered it
  std::uint32_t overruns_in_window = 0;
  OverrunAction action = OverrunAction::warn;
};

struct ThreadOptions {
  std::string name = "periodic";
  std::chrono::nanoseconds period{28'800'000};  // the robot's sample
  std::optional<int> fifo_priority;             // SCHED_FIFO 1..99; nullopt: the default policy
  std::vector<int> cpus;                        // CPU affinity; empty: any CPU
  OverrunPolicy overrun;
  HistogramLayout histogram;
};

enum class ThreadState { not_started, running, stopped, safe_stopped };

struct TaskSnapshot {
  std::string name;
  std::uint64_t cycles = 0;           // releases it was stepped in
  std::uint64_t overruns = 0;         // steps longer than the period
  std::uint64_t missed_releases = 0;  // releases of its thread skipped after an overrun (counted
                                      // when the thread resumes)
  SeriesSnapshot latency;             // its step's start − the scheduled release time
  SeriesSnapshot execution;           // its step's duration
};

struct ThreadSnapshot {
  std::string name;
  std::int64_t period_ns = 0;
  std::optional<int> fifo_priority;
  bool priority_applied = false;
  std::vector<int> cpus;
  bool affinity_applied = false;
  std::vector<std::string> not_applied;
  OverrunPolicy overrun;
  ThreadState state = ThreadState::not_started;
  std::uint64_t releases = 0;         // executed
  std::uint64_t missed_releases = 0;  // skipped
  std::int64_t last_release = -1;     // index of the last executed release
  SeriesSnapshot wake_latency;        // wake-up − scheduled release time
  SeriesSnapshot cycle_time;          // the whole task list's execution
  std::vector<TaskSnapshot> tasks;
  std::uint64_t events_total = 0;
  std::vector<OverrunEvent> events;  // the first PeriodicThread::kMaxEvents
};

class PeriodicThread {
 public:
  using SafeStop = std::function<void(const OverrunEvent&)>;
  static constexpr std::size_t kMaxEvents = 32;

  // Throws std::invalid_argument for a non-positive period, an invalid policy, or safe_stop
  // without a callback. The tasks must outlive the thread.
  PeriodicThread(ThreadOptions options, std::vector<std::reference_wrapper<control::Task>> tasks,
                 SafeStop safe_stop = {});
  ~PeriodicThread();  // stops and joins
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  // Starts the thread: release k is due at epoch_ns + k·period (CLOCK_MONOTONIC). Returns once the
  // thread has applied its settings (or recorded why not).
  void start(std::int64_t epoch_ns);
  // Any thread, including a task or a safe-stop callback: no further release starts.
  void request_stop();
  void join();

  const ThreadOptions& options() const { return options_; }
  ThreadState state() const { return state_.load(std::memory_order_acquire); }
  // Settings that could not be applied, one line each; final once start() returned.
  const std::vector<std::string>& not_applied() const { return not_applied_; }
  // Any thread, any time: a consistent copy of the statistics.
  ThreadSnapshot snapshot() const;

 private:
  struct TaskRecord {
    TaskRecord(control::Task& t, const HistogramLayout& layout) : task(&t), latency(layout), execution(layout) {}
    control::Task* task;
    std::atomic<std::uint64_t> cycles{0};
    std::atomic<std::uint64_t> overruns{0};
    std::atomic<std::uint64_t> missed_releases{0};
    Series latency;
    Series execution;
    std::uint64_t overrun_history = 0;  // bit i: overran i releases ago; the loop's own
  };

  void run();
  void apply_settings();
  // Runs release `index` due at `scheduled`, the `missed` before it skipped; returns the next
  // release index, or nullopt after a safe stop.
  std::optional<std::int64_t> release(std::int64_t index, std::uint64_t missed, std::int64_t scheduled);
  void record_event(const OverrunEvent& event);

  ThreadOptions options_;
  SafeStop safe_stop_;
  std::int64_t period_ns_;
  std::uint64_t window_mask_;
  std::vector<std::unique_ptr<TaskRecord>> tasks_;

  // The loop's scratch, sized at construction.
  std::vector<std::int64_t> step_times_;  // start of each step, then the end of the last
  std::vector<OverrunEvent> pending_events_;

  std::int64_t epoch_ns_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> configured_{false};
  std::atomic<ThreadState> state_{ThreadState::not_started};
  std::vector<std::string> not_applied_;  // written by the thread before `configured_`
  bool priority_applied_ = false;
  bool affinity_applied_ = false;

  // Shared statistics, updated in batches under `sequence_`.
  StatsSequence sequence_;
  std::atomic<std::uint64_t> releases_{0};
  std::atomic<std::uint64_t> missed_releases_{0};
  std::atomic<std::int64_t> last_release_{-1};
  Series wake_latency_;
  Series cycle_time_;
  std::atomic<std::uint64_t> events_total_{0};
  std::array<AtomicWords<OverrunEvent>, kMaxEvents> events_;
};

const char* to_string(OverrunAction action);
const char* to_string(ThreadState state);

}  // namespace workcell::runtime
