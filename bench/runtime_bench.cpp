// The real-time runtime's costs: each lock-free transport's write and read against a
// std::mutex-protected slot doing the same job in the same process (alone, and with a writer and a
// reader on two threads), and the wake-up latency of a periodic thread at 4 ms over about 2 s, with
// the default scheduling and with SCHED_FIFO, CPU affinity and locked memory where permitted.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <sys/mman.h>

#include <cstdint>
#include <mutex>

#include "workcell/runtime/bounded_queue.hpp"
#include "workcell/runtime/clock.hpp"
#include "workcell/runtime/latest_value.hpp"
#include "workcell/runtime/overwriting_ring.hpp"
#include "workcell/runtime/runtime.hpp"

namespace {

using namespace workcell;
using control::Stamped;

// About the size of what the feedback task publishes: seven words.
struct Sample {
  double values[6] = {};
  std::uint64_t checksum = 0;
};

// The peer: one slot behind a mutex.
class MutexSlot final : public control::Transport<Sample> {
 public:
  void write(const Stamped<Sample>& value) override {
    std::lock_guard lock(mutex_);
    slot_ = value;
  }
  bool read_latest(Stamped<Sample>& out) const override {
    std::lock_guard lock(mutex_);
    if (slot_.sequence == 0) return false;
    out = slot_;
    return true;
  }
  bool read_next(Stamped<Sample>& out, std::uint64_t after) override {
    std::lock_guard lock(mutex_);
    if (slot_.sequence <= after) return false;
    out = slot_;
    return true;
  }

 private:
  mutable std::mutex mutex_;
  Stamped<Sample> slot_;
};

using Latest = runtime::LatestValue<Sample>;
using Queue = runtime::BoundedQueue<Sample, 64>;
using Ring = runtime::OverwritingRing<Sample, 64>;

Stamped<Sample> sample(std::uint64_t sequence) {
  Stamped<Sample> s;
  s.value.values[0] = static_cast<double>(sequence);
  s.value.checksum = sequence;
  s.sequence = sequence;
  return s;
}

// The writer's cost alone; a full ring's steady state (every write drops the oldest). The queue's
// write is in WriteThenReadNext: alone it would fill and measure refusals.
template <class T>
void Write(benchmark::State& state) {
  T t;
  std::uint64_t sequence = 0;
  for (auto _ : state) t.write(sample(++sequence));
  benchmark::DoNotOptimize(t);
}

template <class T>
void ReadLatest(benchmark::State& state) {
  T t;
  t.write(sample(1));
  Stamped<Sample> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.read_latest(out));
    benchmark::DoNotOptimize(out);
  }
}

// One value through: what a producer and its consumer pay together per value.
template <class T>
void WriteThenReadNext(benchmark::State& state) {
  T t;
  std::uint64_t sequence = 0;
  Stamped<Sample> out;
  for (auto _ : state) {
    t.write(sample(++sequence));
    benchmark::DoNotOptimize(t.read_next(out, sequence - 1));
    benchmark::DoNotOptimize(out);
  }
}

// Thread 0 writes, thread 1 reads the next value, at the same time on one transport: the time is
// per operation of each thread.
template <class T>
void Contended(benchmark::State& state) {
  static T* shared = nullptr;
  if (state.thread_index() == 0) shared = new T;
  std::uint64_t sequence = 0;
  std::uint64_t seen = 0;
  Stamped<Sample> out;
  for (auto _ : state) {  // the loop's start is a barrier: `shared` is set
    if (state.thread_index() == 0) {
      shared->write(sample(++sequence));
    } else if (shared->read_next(out, seen)) {
      seen = out.sequence;
    }
  }
  // the loop's end is a barrier too: both threads are done with `shared`
  if (state.thread_index() == 0) {
    delete shared;
    shared = nullptr;
  }
}

}  // namespace

BENCHMARK_TEMPLATE(Write, Latest);
BENCHMARK_TEMPLATE(Write, Ring);
BENCHMARK_TEMPLATE(Write, MutexSlot);
BENCHMARK_TEMPLATE(ReadLatest, Latest);
BENCHMARK_TEMPLATE(ReadLatest, Queue);
BENCHMARK_TEMPLATE(ReadLatest, MutexSlot);
BENCHMARK_TEMPLATE(WriteThenReadNext, Latest);
BENCHMARK_TEMPLATE(WriteThenReadNext, Queue);
BENCHMARK_TEMPLATE(WriteThenReadNext, Ring);
BENCHMARK_TEMPLATE(WriteThenReadNext, MutexSlot);
BENCHMARK_TEMPLATE(Contended, Latest)->Threads(2)->UseRealTime();
BENCHMARK_TEMPLATE(Contended, Queue)->Threads(2)->UseRealTime();
BENCHMARK_TEMPLATE(Contended, Ring)->Threads(2)->UseRealTime();
BENCHMARK_TEMPLATE(Contended, MutexSlot)->Threads(2)->UseRealTime();

namespace {

// What a periodic task of the controller does in a release, without the arithmetic: read a channel.
class ReadingTask final : public control::Task {
 public:
  std::string_view name() const override { return "reader"; }
  void step(const control::Release&) override {
    Stamped<Sample> out;
    benchmark::DoNotOptimize(channel.read_latest(out));
  }
  Latest channel;
};

// ~2 s at 4 ms: 500 releases of one thread; the wake-up latency (actual − scheduled) as counters.
// `realtime`: SCHED_FIFO 80 on CPU 1 with the process's memory locked, each where permitted (what
// was not is printed once and put in the label).
void PeriodicWakeLatency(benchmark::State& state, bool realtime) {
  using namespace std::chrono_literals;
  runtime::RunOptions run_options;
  run_options.lock_memory = realtime;
  runtime::ThreadOptions o;
  o.name = "bench";
  o.period = 4ms;
  if (realtime) {
    o.fifo_priority = 80;
    o.cpus = {1};
  }
  runtime::RunSnapshot snapshot;
  for (auto _ : state) {
    ReadingTask task;
    runtime::Runtime run(run_options);
    run.add(o, {task});
    run.start();
    runtime::sleep_until_ns(run.epoch_ns() + 500 * o.period.count());
    run.stop();
    snapshot = run.snapshot();
  }
  const auto& t = snapshot.threads.at(0);
  const auto& latency = t.wake_latency;
  state.counters["releases"] = static_cast<double>(t.releases);
  state.counters["missed"] = static_cast<double>(t.missed_releases);
  state.counters["p50_us"] = static_cast<double>(latency.percentile_ns(0.50)) / 1e3;
  state.counters["p99_us"] = static_cast<double>(latency.percentile_ns(0.99)) / 1e3;
  state.counters["max_us"] = static_cast<double>(latency.max_ns) / 1e3;
  state.counters["mean_us"] = latency.mean_ns() / 1e3;
  for (const auto& note : snapshot.not_applied) fmt::print(stderr, "{}\n", note);
  state.SetLabel(snapshot.not_applied.empty() ? (realtime ? "all applied" : "default scheduling")
                                              : fmt::format("{} not applied", snapshot.not_applied.size()));
  if (realtime && snapshot.memory_locked) munlockall();  // the following benchmarks run unlocked
}

}  // namespace

BENCHMARK_CAPTURE(PeriodicWakeLatency, default_scheduling, false)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PeriodicWakeLatency, realtime, true)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
