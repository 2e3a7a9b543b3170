#include "workcell/remote/remote_controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "host_loop.hpp"
#include "workcell/control/camera_sample.hpp"
#include "workcell/control/controller.hpp"
#include "workcell/dds/channel_transport.hpp"
#include "workcell/link/session.hpp"
#include "workcell/remote/cell_link.hpp"
#include "workcell/runtime/realtime.hpp"
#include "workcell/runtime/statistics.hpp"
#include "workcell/sim/recorder.hpp"

namespace workcell::remote {

namespace {

using detail::Clock;
using detail::ns;

link::RobotConfig connect(link::Session& session, std::chrono::milliseconds limit) {
  const auto until = Clock::now() + limit;
  auto next_hello = Clock::now();
  link::Packet packet;
  while (Clock::now() < until) {
    if (Clock::now() >= next_hello) {
      session.send(link::Hello{link::Role::controller});
      next_hello = Clock::now() + std::chrono::milliseconds(200);
    }
    if (session.receive(packet, std::chrono::milliseconds(20)) != link::ReceiveStatus::accepted) continue;
    if (const auto* config = std::get_if<link::RobotConfig>(&packet.message)) return *config;
  }
  throw std::runtime_error("the cell did not answer (no robot configuration) within the connect timeout");
}

// Until every endpoint has matched its peer; throws std::runtime_error after `limit`.
template <class Matched>
void await_match(const char* task, const dds::Participant& participant, std::chrono::milliseconds limit,
                 Matched matched) {
  const auto until = Clock::now() + limit;
  while (!matched()) {
    if (Clock::now() > until)
      throw std::runtime_error(
          fmt::format("the {} task's thread or process did not meet this one on DDS domain {} within {} ms", task,
                      participant.domain_id(), limit.count()));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// The link thread's end of a feedback task elsewhere (feedback_host.hpp): it publishes the cycle's
// status every sample and the counters at the task's releases, and reads the task's results.
class RemoteFeedback {
 public:
  RemoteFeedback(const dds::Participant& participant, const sim::Scenario& s, const SessionTopics& topics,
                 detail::Silence silence)
      : silence_(silence),
        participant_(participant),
        period_(s.controller.feedback->sample_period),
        record_wait_(ns(s.controller.timing.sample_period / 2)),
        status_(std::make_unique<dds::PublishedSlot<control::CycleStatus>>(
            participant, topics.status, dds::status_qos(ns(s.controller.timing.sample_period)))),
        results_(std::make_unique<dds::ChannelTransport<control::FeedbackSample>>(
            participant, topics.results, dds::feedback_qos(ns(period_)), dds::End::reader)),
        status_slot_(status_.get()),
        results_reader_(results_.get()) {
    auto counters = std::make_unique<dds::ChannelTransport<control::CounterSample>>(
        participant, topics.counters, dds::counters_qos(ns(period_)), dds::End::writer);
    counters_writer_ = counters.get();
    counters_.use(std::move(counters));
  }

  void join(std::chrono::milliseconds limit) const {
    await_match("feedback", participant_, limit, [&] {
      return status_slot_->writer().matched() > 0 && counters_writer_->matched() > 0 && results_reader_->matched() > 0;
    });
  }
  // Hands the channels to the controller, before its first release.
  void wire(control::Controller& controller) {
    controller.status_channel().use(std::move(status_));
    controller.feedback_input()->use(std::move(results_));
  }
  // The counters of a release of the feedback task, read now (at the cycle's release).
  void release(std::int64_t release, const plant::JointEncoderBoard& board, double t) {
    pending_ = {release, board.registers(), board.preset_angles()};
    pending_time_ = t;
  }
  // Once the command is on its way: publishes the cycle's status and the counters of a release
  // (in that order, as simulate releases the tasks), then, for the record, waits up to half a
  // robot period for the task's answer (its result of the release before), so that the trace holds what
  // simulate's does. The path task reads that result next period.
  void after_command() {
    status_slot_->publish();
    if (!pending_) return;
    const std::int64_t release = pending_->release;
    counters_.publish(*pending_, pending_time_);
    pending_.reset();
    ++report_.counters_sent;
    if (release < 1) return;
    const auto until = Clock::now() + record_wait_;
    control::Stamped<control::FeedbackSample> r;
    for (;;) {
      while (results_reader_->read_next(r, 0)) {
        ++report_.results;
        silence_.answered();  // late or not, it answers
        if (r.sequence >= static_cast<std::uint64_t>(release)) return;
      }
      const auto left = until - Clock::now();
      if (left <= Clock::duration::zero() || !results_reader_->wait(left)) break;
    }
    ++report_.late_results;
    silence_.missed();
  }
  // The task's thread or process is gone or stalled, and the path task would go on with a stale
  // correction.
  std::optional<std::string> lost() const {
    if (!silence_.lost()) return std::nullopt;
    return fmt::format("feedback lost: no result from the feedback task for {} releases", silence_.after());
  }
  const FeedbackLink& report() const { return report_; }

 private:
  detail::Silence silence_;
  const dds::Participant& participant_;
  double period_;
  // At most half a robot period, whatever the feedback task's: the next robot state must find the
  // thread free.
  std::chrono::nanoseconds record_wait_;
  std::unique_ptr<dds::PublishedSlot<control::CycleStatus>> status_;
  std::unique_ptr<dds::ChannelTransport<control::FeedbackSample>> results_;
  dds::PublishedSlot<control::CycleStatus>* status_slot_;
  dds::ChannelTransport<control::FeedbackSample>* results_reader_;
  const dds::ChannelTransport<control::CounterSample>* counters_writer_ = nullptr;
  control::Channel<control::CounterSample> counters_;
  std::optional<control::CounterSample> pending_;
  double pending_time_ = 0.0;
  FeedbackLink report_;
};

// The vision reports of a task elsewhere, as the cycle task reads them: the report in the newest
// progress message received. The task writes them where it runs, never here.
class ReportsFromHost final : public control::Transport<control::VisionReport> {
 public:
  ReportsFromHost(const dds::Participant& participant, const std::string& topic, const dds::ChannelQos& qos)
      : progress_(participant, topic, qos, dds::End::reader) {}
  void write(const control::Stamped<control::VisionReport>&) override {
    throw std::logic_error("the vision task elsewhere writes its reports where it runs");
  }
  bool read_latest(control::Stamped<control::VisionReport>& out) const override {
    drain();
    if (!newest_.report) return false;
    out = *newest_.report;
    return true;
  }
  bool read_next(control::Stamped<control::VisionReport>& out, std::uint64_t after) override {
    drain();
    if (!newest_.report || newest_.report->sequence <= after) return false;
    out = *newest_.report;
    return true;
  }
  // The camera sample the task has processed last, of what has arrived.
  std::uint64_t through_sample() const {
    drain();
    return newest_.through_sample;
  }
  bool wait(std::chrono::nanoseconds timeout) const { return progress_.wait(timeout); }
  std::uint32_t matched() const { return progress_.matched(); }

 private:
  // Reading is taking from the DDS reader's cache, also for the const reads of the record.
  void drain() const {
    control::Stamped<control::VisionProgress> p;
    while (progress_.read_next(p, 0))
      if (p.value.through_sample >= newest_.through_sample) newest_ = p.value;
  }
  mutable dds::ChannelTransport<control::VisionProgress> progress_;
  mutable control::VisionProgress newest_;
};

// The link thread's end of a vision task elsewhere (vision_host.hpp): it publishes the camera port
// at every sensor state. While a part is being imaged or analysed it waits for the task's answers
// where they matter, so that the cycle task and the record see what simulate's would: at each
// sample until the part's first frame is taken (the record notes the part's pose then), and before
// each release of the cycle task. In between, the samples flow without waiting.
class RemoteVision {
 public:
  RemoteVision(const dds::Participant& participant, const sim::Scenario& s, const SessionTopics& topics,
               detail::Silence silence)
      : silence_(silence),
        participant_(participant),
        answer_wait_(ns(s.controller.timing.sample_period / 4)),
        reports_(
            std::make_unique<ReportsFromHost>(participant, topics.vision, dds::vision_qos(ns(s.simulation.fine_step)))),
        reports_reader_(reports_.get()),
        samples_(participant, topics.camera, dds::camera_qos(ns(s.simulation.fine_step)), dds::End::writer) {}

  void join(std::chrono::milliseconds limit) const {
    await_match("vision", participant_, limit,
                [&] { return samples_.matched() > 0 && reports_reader_->matched() > 0; });
  }
  void wire(control::Controller& controller) { controller.vision_input()->use(std::move(reports_)); }

  // The camera port now, at a sensor state of time t. A new detection comes with the camera
  // station's analysis of its part, which arrived before it.
  void sample(double t, CellLink& cell) {
    control::CameraSample sample{cell.counts(), cell.resolution(), cell.detection(), std::nullopt};
    if (sample.detection) {
      sample.analysis = cell.take_first_frame();
      busy_ = true;
      imaging_ = false;
    }
    samples_.write({sample, t, ++sequence_});
    ++report_.samples_sent;
    if (busy_ && !imaging_) await();
  }
  // Before the cycle task's release.
  void before_cycle() {
    if (busy_) await();
  }
  std::optional<std::string> lost() const {
    if (!silence_.lost()) return std::nullopt;
    return fmt::format("vision lost: no answer from the vision task for {} camera samples", silence_.after());
  }
  const VisionLink& report() const { return report_; }

 private:
  // For the answer to the sample sent last.
  void await() {
    ++report_.awaited;
    const auto until = Clock::now() + answer_wait_;
    while (reports_reader_->through_sample() < sequence_) {
      const auto left = until - Clock::now();
      if (left <= Clock::duration::zero() || !reports_reader_->wait(left)) {
        ++report_.late;
        silence_.missed();
        return;
      }
    }
    silence_.answered();
    control::Stamped<control::VisionReport> r;
    if (!reports_reader_->read_latest(r)) return;
    using Stage = control::VisionReport::Stage;
    imaging_ = r.value.frames_taken > 0;
    if (r.value.stage == Stage::analysed || r.value.stage == Stage::refused) busy_ = false;
  }

  detail::Silence silence_;
  const dds::Participant& participant_;
  // A quarter of a robot period: the robot state that follows must find the thread free.
  std::chrono::nanoseconds answer_wait_;
  std::unique_ptr<ReportsFromHost> reports_;
  const ReportsFromHost* reports_reader_;
  dds::ChannelTransport<control::CameraSample> samples_;
  std::uint64_t sequence_ = 0;
  bool busy_ = false;     // a part is between its detection and its final report
  bool imaging_ = false;  // its first frame is taken
  VisionLink report_;
};

// The controller's tasks, released by the cell's packets in the order the simulator releases them;
// a task elsewhere is released by what is sent to it.
class Releases {
 public:
  Releases(const control::Controller& controller, double sample_period, RemoteVision* vision, RemoteFeedback* feedback,
           CellLink& cell)
      : remote_vision_(vision), remote_feedback_(feedback), cell_(cell) {
    for (const auto& slot : controller.tasks()) {
      if (slot.task->name() == "vision") vision_ = slot.task;
      if (slot.task->name() == "cycle") cycle_ = slot.task;
      if (slot.task->name() == "feedback") feedback_ = slot.task;
    }
    if (const auto& f = controller.config().feedback)
      feedback_every_ = std::max<std::int64_t>(1, std::llround(f->sample_period / sample_period));
  }
  void sensor(double t) {
    if (vision_) vision_->step({vision_index_++, t, t});
    if (remote_vision_) remote_vision_->sample(t, cell_);
  }
  void robot(double t) {
    if (remote_vision_) remote_vision_->before_cycle();
    cycle_->step({cycle_index_, t, t});
    if (cycle_index_ % feedback_every_ == 0) {
      const std::int64_t release = cycle_index_ / feedback_every_;
      if (feedback_) feedback_->step({release, t, t});
      if (remote_feedback_) remote_feedback_->release(release, cell_, t);
    }
    ++cycle_index_;
  }

 private:
  RemoteVision* remote_vision_;
  RemoteFeedback* remote_feedback_;
  CellLink& cell_;
  control::Task* vision_ = nullptr;
  control::Task* cycle_ = nullptr;
  control::Task* feedback_ = nullptr;
  std::int64_t feedback_every_ = 1;
  std::int64_t vision_index_ = 0, cycle_index_ = 0;
};

// Bad packets beside the commands, in turn: a replay of the last command, an older command sent
// again (reordered or late), a corrupted copy, a truncated one, one of another protocol version.
class Chaos {
 public:
  Chaos(link::UdpEndpoint& endpoint, link::LoopbackAddress cell, std::uint32_t budget)
      : endpoint_(endpoint), cell_(cell), budget_(budget) {}
  std::uint32_t sent() const { return sent_; }

  // After each command: its packet as it went (same stamp), and a burst of bad ones.
  void after(const link::RobotCommand& command, std::uint32_t sequence, std::uint32_t echo) {
    std::array<std::byte, link::kMaxPacketBytes> packet{};
    const auto n = link::encode(link::Stamp{sequence, 0, echo}, command, packet);
    if (n == 0) return;
    const auto bytes = std::span<std::byte>(packet).first(n);
    for (int i = 0; i < kPerCommand && sent_ < budget_; ++i) {
      std::array<std::byte, link::kMaxPacketBytes> bad{};
      std::copy(bytes.begin(), bytes.end(), bad.begin());
      std::size_t size = n;
      switch ((sent_ + static_cast<std::uint32_t>(i)) % 5) {
        case 0: break;  // replayed: a duplicate
        case 1:         // an older command again: out of order or late
          if (!older_) continue;
          std::copy(older_->begin(), older_->begin() + static_cast<std::ptrdiff_t>(older_size_), bad.begin());
          size = older_size_;
          break;
        case 2: bad[n / 2] ^= std::byte{0x10}; break;  // corrupted
        case 3: size = n - 3; break;                   // truncated
        case 4: bad[4] = std::byte{0x7f}; break;       // another version
      }
      endpoint_.send_to(cell_, std::span<const std::byte>(bad).first(size));
      ++sent_;
    }
    if (++commands_ % 4 == 0) {  // keep a command a few periods old for the reordered ones
      older_.emplace();
      std::copy(bytes.begin(), bytes.end(), older_->begin());
      older_size_ = n;
    }
  }

 private:
  static constexpr int kPerCommand = 17;  // 10,000 over a thesis cycle's 620 periods
  link::UdpEndpoint& endpoint_;
  link::LoopbackAddress cell_;
  std::uint32_t budget_;
  std::uint32_t sent_ = 0;
  std::uint64_t commands_ = 0;
  std::optional<std::array<std::byte, link::kMaxPacketBytes>> older_;
  std::size_t older_size_ = 0;
};

}  // namespace

RemoteRun run_against_cell(const sim::Scenario& s, const RemoteOptions& options) {
  if (auto issues = sim::validate(s); !issues.empty()) throw config::Error(std::move(issues));
  // Tasks elsewhere meet this thread before the cell is called: once the robot streams, every
  // period needs its command.
  std::optional<dds::Participant> participant;
  std::optional<RemoteVision> remote_vision;
  std::optional<RemoteFeedback> remote_feedback;
  if (const auto& e = options.elsewhere; e && (e->vision || (e->feedback && s.controller.feedback))) {
    participant.emplace(e->dds_domain);
    const auto topics = session_topics(e->session);
    const detail::Silence silence(options.link_loss_periods,
                                  std::chrono::duration_cast<Clock::duration>(options.link_loss_min));
    if (e->vision) remote_vision.emplace(*participant, s, topics, silence);
    if (e->feedback && s.controller.feedback) remote_feedback.emplace(*participant, s, topics, silence);
    if (remote_vision) remote_vision->join(e->join_timeout);
    if (remote_feedback) remote_feedback->join(e->join_timeout);
  }
  RemoteRun out;
  if (options.fifo_priority)
    if (auto why = runtime::set_fifo_priority(*options.fifo_priority)) out.not_applied.push_back(*why);
  if (!options.cpus.empty())
    if (auto why = runtime::set_affinity(options.cpus)) out.not_applied.push_back(*why);
  link::UdpEndpoint endpoint({0});
  link::Session session(endpoint, options.cell);
  CellLink cell(connect(session, options.connect_timeout));
  using control::Site;
  control::Controller controller(
      s.controller, cell.ports(),
      {remote_vision ? Site::elsewhere : Site::here, remote_feedback ? Site::elsewhere : Site::here});
  if (remote_vision) remote_vision->wire(controller);
  if (remote_feedback) remote_feedback->wire(controller);
  const double tau_s = s.controller.timing.sample_period;
  const auto substeps = std::max<std::int64_t>(1, std::llround(tau_s / s.simulation.fine_step));
  const auto& robot = s.plant.motion_controller;
  sim::Recorder recorder(s, controller, {}, robot.preparatory_delay + robot.sample_period,
                         tau_s / static_cast<double>(substeps));
  Releases releases(controller, tau_s, remote_vision ? &*remote_vision : nullptr,
                    remote_feedback ? &*remote_feedback : nullptr, cell);
  Chaos chaos(endpoint, options.cell, options.chaos_packets);

  runtime::Series state_to_command(runtime::HistogramLayout{});  // recorded and read on this thread
  // The last sensor state's time, not yet recorded (a plain pair: GCC misreads an optional here).
  bool has_pending_step = false;
  double pending_step_time = 0.0;
  std::optional<sim::PlantTruth> pending_truth;
  bool started = false, running = true;
  auto last_state = Clock::now();
  const auto loss = std::max(
      std::chrono::duration_cast<Clock::duration>(options.link_loss_min),
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.link_loss_periods * tau_s)));
  link::Packet packet;
  while (running) {
    const auto status = session.receive(packet, std::chrono::milliseconds(2));
    // Only when nothing is waiting: after a stall of this thread the states queued meanwhile are
    // still to be read, and the robot itself holds after its command timeout.
    if (started && status != link::ReceiveStatus::accepted && Clock::now() - last_state > loss) {
      out.link_lost = fmt::format("link lost: no robot state for {:.1f} ms",
                                  std::chrono::duration<double, std::milli>(loss).count());
      break;
    }
    if (status != link::ReceiveStatus::accepted) continue;
    const auto arrived = Clock::now();
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, link::CellTruth> || std::is_same_v<M, link::PartAnalysis>) {
            cell.update(m);
          } else if constexpr (std::is_same_v<M, link::SensorState>) {
            if (!started) return;
            if (has_pending_step && pending_truth)
              recorder.fine_step(pending_step_time, [&] { return *pending_truth; });
            cell.update(m);
            const double t = cell.seconds(m.sample_time_ns);
            releases.sensor(t);
            if (remote_vision && (out.link_lost = remote_vision->lost())) running = false;
            has_pending_step = true;
            pending_step_time = t;
            pending_truth = cell.truth();
          } else if constexpr (std::is_same_v<M, link::RobotState>) {
            if (!started) {
              started = true;
              cell.set_epoch(m.sample_time_ns);
            }
            last_state = arrived;
            cell.update(m);
            ++out.states;
            const double t = cell.seconds(m.sample_time_ns);
            releases.robot(t);
            link::RobotCommand command;
            command.state_sequence = packet.header.stamp.sequence;
            command.counts = cell.take_command();
            session.send(command);
            state_to_command.add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - arrived).count());
            chaos.after(command, session.last_sent(), packet.header.stamp.sequence);
            ++out.commands;
            if (remote_feedback) {
              remote_feedback->after_command();
              if ((out.link_lost = remote_feedback->lost())) running = false;
            }
            if (has_pending_step && pending_truth)
              recorder.fine_step(pending_step_time, [&] { return *pending_truth; });
            has_pending_step = false;
            const auto registers = cell.registers();
            if (pending_truth && !recorder.sample(t, *pending_truth, {}, &registers)) running = false;
          } else if constexpr (std::is_same_v<M, link::Bye>) {
            out.link_lost = "link lost: the cell said bye";
            running = false;
          }
        },
        packet.message);
  }
  session.send(link::Bye{link::Bye::Reason::shutdown});
  state_to_command.copy_to(out.state_to_command);
  out.counters = session.counters();
  out.chaos_packets = chaos.sent();
  out.resent_commands = cell.resent_commands();
  if (remote_feedback) out.feedback = remote_feedback->report();
  if (remote_vision) out.vision = remote_vision->report();
  const auto preset = cell.preset_angles();
  const bool counters = s.plant.arm.has_joints() && s.controller.counter_model && s.controller.counter_model->encoders;
  sim::PlantDetails details{cell.refusal_detail(), cell.fault_detail()};
  out.run = recorder.finish(details, counters ? std::optional(robot::Joints(preset.data())) : std::nullopt);
  if (out.link_lost && out.run.summary.status == "timeout") {
    out.run.summary.status = "aborted";
    out.run.summary.reason = *out.link_lost;
  }
  return out;
}

}  // namespace workcell::remote
