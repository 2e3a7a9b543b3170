#include "workcell/runtime/runtime.hpp"

#include <stdexcept>

#include "workcell/runtime/clock.hpp"
#include "workcell/runtime/realtime.hpp"

namespace workcell::runtime {

Runtime::Runtime(RunOptions options, SafeStop safe_stop) : options_(options), safe_stop_(std::move(safe_stop)) {}

Runtime::~Runtime() { stop(); }

PeriodicThread& Runtime::add(ThreadOptions options, std::vector<std::reference_wrapper<control::Task>> tasks) {
  if (epoch_ns_ != 0) throw std::logic_error("runtime: threads are added before start()");
  PeriodicThread::SafeStop trip_run;
  if (safe_stop_) trip_run = [this, name = options.name](const OverrunEvent& e) { trip(name, e); };
  threads_.push_back(std::make_unique<PeriodicThread>(std::move(options), std::move(tasks), std::move(trip_run)));
  return *threads_.back();
}

void Runtime::start() {
  if (epoch_ns_ != 0) throw std::logic_error("runtime: already started");
  if (options_.lock_memory) {
    const auto note = lock_memory();
    memory_locked_ = !note;
    if (note) memory_note_ = "process: " + *note;
  }
  epoch_ns_ = monotonic_ns() + options_.start_delay.count();
  for (auto& t : threads_) t->start(epoch_ns_);
}

void Runtime::stop() {
  for (auto& t : threads_) t->request_stop();
  for (auto& t : threads_) t->join();
}

void Runtime::trip(const std::string& thread, const OverrunEvent& event) {
  if (!tripped_.exchange(true)) safe_stop_(thread, event);
  for (auto& t : threads_) t->request_stop();
}

std::vector<std::string> Runtime::not_applied() const {
  std::vector<std::string> notes;
  if (!memory_note_.empty()) notes.push_back(memory_note_);
  for (const auto& t : threads_) notes.insert(notes.end(), t->not_applied().begin(), t->not_applied().end());
  return notes;
}

RunSnapshot Runtime::snapshot() const {
  RunSnapshot s;
  s.lock_memory = options_.lock_memory;
  s.memory_locked = memory_locked_;
  s.not_applied = not_applied();
  for (const auto& t : threads_) s.threads.push_back(t->snapshot());
  return s;
}

namespace {

double ms(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }

nlohmann::ordered_json to_json(const TaskSnapshot& t) {
  nlohmann::ordered_json j;
  j["name"] = t.name;
  j["cycles"] = t.cycles;
  j["overruns"] = t.overruns;
  j["missed_releases"] = t.missed_releases;
  j["latency"] = to_json(t.latency);
  j["execution"] = to_json(t.execution);
  return j;
}

nlohmann::ordered_json to_json(const ThreadSnapshot& t) {
  nlohmann::ordered_json j;
  j["name"] = t.name;
  j["period_ms"] = ms(t.period_ns);
  j["state"] = to_string(t.state);
  j["fifo_priority"] = t.fifo_priority ? nlohmann::ordered_json(*t.fifo_priority) : nlohmann::ordered_json(nullptr);
  j["priority_applied"] = t.priority_applied;
  j["cpus"] = t.cpus;
  j["affinity_applied"] = t.affinity_applied;
  j["not_applied"] = t.not_applied;
  j["releases"] = t.releases;
  j["missed_releases"] = t.missed_releases;
  j["last_release"] = t.last_release;
  j["wake_latency"] = to_json(t.wake_latency);
  j["cycle_time"] = to_json(t.cycle_time);
  j["overrun_policy"] = {
      {"action", to_string(t.overrun.action)}, {"threshold", t.overrun.threshold}, {"window", t.overrun.window}};
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const auto& e : t.events)
    events.push_back({{"task", t.tasks.at(e.task).name},
                      {"release", e.release},
                      {"time_s", static_cast<double>(e.time_ns) / 1e9},
                      {"overruns_in_window", e.overruns_in_window},
                      {"action", to_string(e.action)}});
  j["events_total"] = t.events_total;
  j["events"] = std::move(events);
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  for (const auto& task : t.tasks) tasks.push_back(to_json(task));
  j["tasks"] = std::move(tasks);
  return j;
}

}  // namespace

nlohmann::ordered_json to_json(const RunSnapshot& run) {
  nlohmann::ordered_json j;
  j["format"] = "workcell-runtime-1";
  j["lock_memory"] = run.lock_memory;
  j["memory_locked"] = run.memory_locked;
  j["not_applied"] = run.not_applied;
  nlohmann::ordered_json threads = nlohmann::ordered_json::array();
  for (const auto& t : run.threads) threads.push_back(to_json(t));
  j["threads"] = std::move(threads);
  return j;
}

}  // namespace workcell::runtime
