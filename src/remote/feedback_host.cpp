#include "workcell/remote/feedback_host.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <memory>
#include <optional>

#include "workcell/control/controller.hpp"
#include "workcell/dds/channel_transport.hpp"
#include "workcell/runtime/realtime.hpp"

namespace workcell::remote {

FeedbackTopics feedback_topics(const std::string& session) {
  // DDS topic names take letters, digits, '_' and '/'.
  std::string name = "workcell/" + session + "/";
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '/') c = '_';
  return {name + "cycle_status", name + "joint_counters", name + "feedback"};
}

namespace {

using Clock = std::chrono::steady_clock;

std::chrono::nanoseconds ns(double seconds) { return std::chrono::nanoseconds(std::llround(seconds * 1e9)); }

// The encoder board as the link thread read it at this release.
class CountersBoard final : public plant::JointEncoderBoard {
 public:
  explicit CountersBoard(const control::CounterSample& sample) : sample_(sample) {}
  void set(const control::CounterSample& sample) { sample_ = sample; }
  std::array<std::uint16_t, 6> registers() const override { return sample_.registers; }
  std::array<double, 6> preset_angles() const override { return sample_.preset_angles; }

 private:
  control::CounterSample sample_;
};

}  // namespace

FeedbackHostReport run_feedback_host(const sim::Scenario& s, const FeedbackHostOptions& o,
                                     const std::atomic<bool>* stop) {
  if (!s.controller.feedback)
    throw config::Error(
        {{s.source, 0, "feedback.enabled", "the placement runs a feedback task; the scenario has none"}});
  FeedbackHostReport report;

  const double tau_s = s.controller.timing.sample_period;
  const double period = s.controller.feedback->sample_period;
  const auto topics = feedback_topics(o.session);
  dds::Participant participant(o.dds_domain);
  auto status_reader = std::make_unique<dds::ChannelTransport<control::CycleStatus>>(
      participant, topics.status, dds::status_qos(ns(tau_s)), dds::End::reader);
  auto& status_in = *status_reader;
  control::Channel<control::CycleStatus> status;
  status.use(std::move(status_reader));
  dds::ChannelTransport<control::CounterSample> counters(participant, topics.counters, dds::counters_qos(ns(period)),
                                                         dds::End::reader);
  auto results = std::make_unique<dds::ChannelTransport<control::FeedbackSample>>(
      participant, topics.results, dds::feedback_qos(ns(period)), dds::End::writer);
  // Once Cyclone's threads exist: they keep the ordinary scheduling.
  if (o.fifo_priority)
    if (auto why = runtime::set_fifo_priority(*o.fifo_priority)) report.not_applied.push_back(*why);
  if (!o.cpus.empty())
    if (auto why = runtime::set_affinity(o.cpus)) report.not_applied.push_back(*why);

  std::optional<CountersBoard> board;
  std::optional<control::FeedbackTask> task;
  runtime::Series execution(runtime::HistogramLayout{});
  std::uint64_t last = 0;
  bool joined = false;
  auto quiet_since = Clock::now();
  // The status of the sample the counters were read at: published just before them, but on
  // another topic, so it may come just after.
  auto status_of = [&](double t) {
    auto fresh = [&] {
      const auto latest = status.latest();
      return latest && latest->time >= t - 1e-9;
    };
    if (fresh()) return;
    ++report.status_waits;
    const auto until = Clock::now() + ns(tau_s);
    control::Stamped<control::CycleStatus> drained;
    while (!fresh()) {
      while (status_in.read_next(drained, 0)) {
      }  // so that wait() waits for a new one
      if (fresh()) return;
      const auto left = until - Clock::now();
      if (left <= Clock::duration::zero() || !status_in.wait(left)) {
        ++report.stale_status;
        return;
      }
    }
  };

  while (!(stop && stop->load(std::memory_order_relaxed))) {
    if (joined && counters.matched() == 0) {
      report.end = "the link thread's counters ended";
      break;
    }
    if (Clock::now() - quiet_since > o.join_timeout) {
      report.end = joined ? "no joint counters for the join timeout" : "the link thread did not appear";
      break;
    }
    if (!counters.wait(std::chrono::milliseconds(50))) continue;
    control::Stamped<control::CounterSample> sample;
    while (counters.read_next(sample, last)) {
      last = sample.sequence;
      joined = true;
      quiet_since = Clock::now();
      if (!task) {
        board.emplace(sample.value);
        task.emplace(control::make_feedback_task(s.controller, *board, status));
        task->output().use(std::move(results));
      }
      board->set(sample.value);
      status_of(sample.time);
      const auto start = Clock::now();
      task->step({sample.value.release, sample.time, sample.time});
      execution.add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count());
      ++report.releases;
    }
  }
  if (report.end.empty()) report.end = "stopped";
  execution.copy_to(report.execution);
  return report;
}

}  // namespace workcell::remote
