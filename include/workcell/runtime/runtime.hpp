#pragma once
// Runtime: the threads of one real-time run of the controller. It owns the PeriodicThreads, gives
// them a common epoch (so release times of different threads line up and `now` means the same in
// every task), locks the process's memory if asked, gathers what could not be applied, and turns
// the statistics into runtime.json (docs/runtime.md).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "workcell/runtime/periodic_thread.hpp"

namespace workcell::runtime {

struct RunOptions {
  bool lock_memory = false;                          // mlockall(MCL_CURRENT | MCL_FUTURE) at start
  std::chrono::nanoseconds start_delay{20'000'000};  // epoch = start() + this: every thread is up by release 0
};

struct RunSnapshot {
  bool lock_memory = false;  // requested
  bool memory_locked = false;
  std::vector<std::string> not_applied;  // every setting not applied, process and threads
  std::vector<ThreadSnapshot> threads;
};

class Runtime {
 public:
  // Called once, from the thread whose task triggered it, when a thread with the safe_stop policy
  // trips; every thread then stops releasing its tasks. It must be quick and must not block.
  using SafeStop = std::function<void(const std::string& thread, const OverrunEvent&)>;

  explicit Runtime(RunOptions options = {}, SafeStop safe_stop = {});
  ~Runtime();  // stops and joins

  // Before start(). Throws like PeriodicThread's constructor.
  PeriodicThread& add(ThreadOptions options, std::vector<std::reference_wrapper<control::Task>> tasks);
  void start();
  void stop();  // asks every thread to stop, then joins them

  std::int64_t epoch_ns() const { return epoch_ns_; }
  // Final once start() returned; each line says which setting and why.
  std::vector<std::string> not_applied() const;
  RunSnapshot snapshot() const;

 private:
  void trip(const std::string& thread, const OverrunEvent& event);

  RunOptions options_;
  SafeStop safe_stop_;
  std::vector<std::unique_ptr<PeriodicThread>> threads_;
  std::int64_t epoch_ns_ = 0;
  bool memory_locked_ = false;
  std::string memory_note_;
  std::atomic<bool> tripped_{false};
};

// runtime.json: see docs/runtime.md.
nlohmann::ordered_json to_json(const RunSnapshot& run);

}  // namespace workcell::runtime
