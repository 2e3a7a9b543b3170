#pragma once
// The loop of a task host (task_host.hpp) and the helpers the link thread's end shares with it.
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

#include "workcell/dds/channel_transport.hpp"
#include "workcell/remote/task_host.hpp"
#include "workcell/runtime/realtime.hpp"

namespace workcell::remote::detail {

using Clock = std::chrono::steady_clock;

inline std::chrono::nanoseconds ns(double seconds) { return std::chrono::nanoseconds(std::llround(seconds * 1e9)); }

// The rule of a lost task elsewhere, as of a lost link: no answer at all for `after` requests in a
// row and for at least `min` (a host without a real-time kernel stalls for tens of milliseconds
// now and then).
class Silence {
 public:
  Silence(int after, Clock::duration min) : after_(after), min_(min) {}
  void answered() {
    missed_ = 0;
    last_ = Clock::now();
  }
  void missed() { ++missed_; }
  bool lost() const { return missed_ >= after_ && Clock::now() - last_ >= min_; }
  int after() const { return after_; }

 private:
  int after_;
  Clock::duration min_;
  int missed_ = 0;
  Clock::time_point last_ = Clock::now();
};

// The host thread's scheduling, once Cyclone's threads exist: they keep the ordinary one.
inline void apply_scheduling(const HostOptions& o, HostReport& report) {
  if (o.fifo_priority)
    if (auto why = runtime::set_fifo_priority(*o.fifo_priority)) report.not_applied.push_back(*why);
  if (!o.cpus.empty())
    if (auto why = runtime::set_affinity(o.cpus)) report.not_applied.push_back(*why);
}

// Releases the task on each sample of `input`, in order: ready(sample) (untimed: waits for what
// else the release needs), then step(sample), timed; until the link thread's writer has gone and
// its samples are processed, `stop` is set, or no sample arrives within the join timeout.
template <class T, class Ready, class Step>
void serve(dds::ChannelTransport<T>& input, const char* what, const HostOptions& o, const std::atomic<bool>* stop,
           HostReport& report, Ready ready, Step step) {
  runtime::Series execution(runtime::HistogramLayout{});
  std::uint64_t last = 0;
  bool joined = false;
  auto quiet_since = Clock::now();
  while (!(stop && stop->load(std::memory_order_relaxed))) {
    // What has arrived first, also after the writer has gone: its last samples are in.
    if (!input.wait(std::chrono::milliseconds(50))) {
      if (joined && input.matched() == 0) {
        report.end = std::string("the link thread's ") + what + " ended";
        break;
      }
      if (Clock::now() - quiet_since > o.join_timeout) {
        report.end = joined ? std::string("no ") + what + " for the join timeout" : "the link thread did not appear";
        break;
      }
      continue;
    }
    control::Stamped<T> sample;
    while (input.read_next(sample, last)) {
      last = sample.sequence;
      joined = true;
      quiet_since = Clock::now();
      ready(sample);
      const auto start = Clock::now();
      step(sample);
      execution.add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count());
      ++report.releases;
    }
  }
  if (report.end.empty()) report.end = "stopped";
  execution.copy_to(report.execution);
}

}  // namespace workcell::remote::detail
