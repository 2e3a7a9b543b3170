#include "workcell/remote/feedback_host.hpp"

#include <memory>
#include <optional>

#include "host_loop.hpp"
#include "workcell/control/controller.hpp"

namespace workcell::remote {

namespace {

using detail::Clock;
using detail::ns;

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

FeedbackHostReport run_feedback_host(const sim::Scenario& s, const HostOptions& o, const std::atomic<bool>* stop) {
  if (!s.controller.feedback)
    throw config::Error(
        {{s.source, 0, "feedback.enabled", "the placement runs a feedback task; the scenario has none"}});
  FeedbackHostReport report;

  const double tau_s = s.controller.timing.sample_period;
  const double period = s.controller.feedback->sample_period;
  const auto topics = session_topics(o.session);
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
  detail::apply_scheduling(o, report);

  std::optional<CountersBoard> board;
  std::optional<control::FeedbackTask> task;
  // The status of the sample the counters were read at: published just before them, but on
  // another topic, so it may come just after.
  auto status_of = [&](const control::Stamped<control::CounterSample>& sample) {
    auto fresh = [&] {
      const auto latest = status.latest();
      return latest && latest->time >= sample.time - 1e-9;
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
  detail::serve(counters, "joint counters", o, stop, report, status_of,
                [&](const control::Stamped<control::CounterSample>& sample) {
                  if (!task) {
                    board.emplace(sample.value);
                    task.emplace(control::make_feedback_task(s.controller, *board, status));
                    task->output().use(std::move(results));
                  }
                  board->set(sample.value);
                  task->step({sample.value.release, sample.time, sample.time});
                });
  return report;
}

}  // namespace workcell::remote
